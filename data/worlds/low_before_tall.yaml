# The paper's Fig. 4: a low box (0.3 m, below the LRF's scan plane at 0.35 m) in front of a
# tall wall. The robot approaches until the box leaves the stereo field of view (closer
# than about 1.7 m), while the wall behind it stays in view. Units: m, rad.
name: low_before_tall
objects:
  - {type: box, center: [4.0, 0.0], size: [0.4, 1.0], z: [0.0, 0.30], yaw: 0.0, textured: true}   # low box
  - {type: box, center: [5.5, -0.5], size: [0.1, 5.0], z: [0.0, 2.0], yaw: 0.0, textured: true}   # tall wall
  - {type: box, center: [1.5, -3.0], size: [8.0, 0.1], z: [0.0, 2.0], yaw: 0.0, textured: true}   # side wall
  - {type: box, center: [1.5, 3.5], size: [8.0, 0.1], z: [0.0, 2.0], yaw: 0.0, textured: true}    # side wall
  - {type: box, center: [-2.5, 0.25], size: [0.1, 6.5], z: [0.0, 2.0], yaw: 0.0, textured: true}  # back wall
robot:
  start: [-1.5, 0.0, 0.0]
  goal: [4.5, 2.8]
  path: [[0.0, 0.0], [3.1, 0.0]]
