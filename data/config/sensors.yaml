# The sensors that `omninav simulate` models by default (the paper's robot, Sec. II-A):
# a SICK LRF scanning at 0.35 m, 181 beams of 1 degree, and a 360x50 omnidirectional
# stereo panorama with a 40 px disparity range. Log v1 format, docs/formats.md.
robot:
  radius: 0.30          # m, circular footprint
  height: 1.10          # m, tallest part; obstacles entirely above it do not block the robot
lrf:
  pose: [0.20, 0.0, 0.35, 0.0]   # x, y, z (m) and yaw (rad) in the robot frame
  angle_min: -1.5707963267948966 # rad, bearing of beam 0, counter-clockwise positive
  angle_increment: 0.017453292519943295  # rad
  beams: 181
  range_max: 30.0                # m; a reading <= 0, >= range_max, NaN or inf is "no return"
  range_sigma: 0.01              # m, 1-sigma
stereo:
  pose: [0.0, 0.0, 1.00, 0.0]    # x, y, z of the reference (lower) viewpoint; yaw of column 0
  width: 360
  height: 50
  focal: 60.0                    # px
  v0: 24.5                       # px
  baseline: 0.25                 # m; the upper viewpoint is straight above the reference one
  disparity_scale: 256           # PNG value = round(disparity_px * disparity_scale); 0 = no match
  disparity_sigma: 0.3           # px, 1-sigma matching error
  min_disparity: 1.0             # px, the matcher's search range
  max_disparity: 40.0            # px
