# The settings that recorded data/sample/ (see data/sample/README.md): the defaults, with
# stereo at 2.5 Hz so that the bundled log stays a few MB.
simulator:
  seed: 7
  stereo_rate_hz: 2.5
