# omninav log v1 sensors (docs/formats.md); SI units, radians
robot:
  radius: 0.29999999999999999
  height: 1.1000000000000001
lrf:
  pose: [0.20000000000000001, 0, 0.34999999999999998, 0]
  angle_min: -1.5707963267948966
  angle_increment: 0.017453292519943295
  beams: 181
  range_max: 30
  range_sigma: 0.01
stereo:
  pose: [0, 0, 1, 0]
  width: 360
  height: 50
  focal: 60
  v0: 24.5
  baseline: 0.25
  disparity_scale: 256
  disparity_sigma: 0.29999999999999999
  min_disparity: 1
  max_disparity: 40
