# A long, plain corridor: two parallel walls and nothing else, so the LRF sees only
# parallel lines (translation along the corridor is not observable from it). Units: m, rad.
name: corridor
objects:
  - {type: box, center: [14.0, -1.0], size: [30.0, 0.1], z: [0.0, 2.5], yaw: 0.0, textured: true}  # south wall
  - {type: box, center: [14.0, 1.0], size: [30.0, 0.1], z: [0.0, 2.5], yaw: 0.0, textured: true}   # north wall
  - {type: box, center: [-1.0, 0.0], size: [0.1, 2.1], z: [0.0, 2.5], yaw: 0.0, textured: true}    # west end
  - {type: box, center: [29.0, 0.0], size: [0.1, 2.1], z: [0.0, 2.5], yaw: 0.0, textured: true}    # east end
robot:
  start: [0.0, 0.0, 0.0]
  goal: [27.0, 0.0]
  path: [[25.0, 0.0]]
