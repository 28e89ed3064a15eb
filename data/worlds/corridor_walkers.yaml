# A 3 m wide corridor with two side doors, each opening on an alcove, and three people: two
# cross the corridor from alcove to alcove, one walks along it towards the robot and back
# (issue 17). Units: m, rad, s.
name: corridor_walkers
objects:
  - {type: box, center: [3.2, -1.5], size: [8.4, 0.1], z: [0.0, 2.5], textured: true}    # south wall, west of door 1
  - {type: box, center: [11.5, -1.5], size: [5.8, 0.1], z: [0.0, 2.5], textured: true}   # south wall, between the doors
  - {type: box, center: [20.3, -1.5], size: [9.4, 0.1], z: [0.0, 2.5], textured: true}   # south wall, east of door 2
  - {type: box, center: [3.2, 1.5], size: [8.4, 0.1], z: [0.0, 2.5], textured: true}     # north wall, west of door 1
  - {type: box, center: [11.5, 1.5], size: [5.8, 0.1], z: [0.0, 2.5], textured: true}    # north wall, between the doors
  - {type: box, center: [20.3, 1.5], size: [9.4, 0.1], z: [0.0, 2.5], textured: true}    # north wall, east of door 2
  - {type: box, center: [-1.0, 0.0], size: [0.1, 3.1], z: [0.0, 2.5], textured: true}    # west end
  - {type: box, center: [25.0, 0.0], size: [0.1, 3.1], z: [0.0, 2.5], textured: true}    # east end
  # Alcoves behind the doors (x 7.4-8.6 and 14.4-15.6), 1.7 m deep on either side.
  - {type: box, center: [7.35, -2.35], size: [0.1, 1.7], z: [0.0, 2.5], textured: true}
  - {type: box, center: [8.65, -2.35], size: [0.1, 1.7], z: [0.0, 2.5], textured: true}
  - {type: box, center: [8.0, -3.25], size: [1.4, 0.1], z: [0.0, 2.5], textured: true}
  - {type: box, center: [7.35, 2.35], size: [0.1, 1.7], z: [0.0, 2.5], textured: true}
  - {type: box, center: [8.65, 2.35], size: [0.1, 1.7], z: [0.0, 2.5], textured: true}
  - {type: box, center: [8.0, 3.25], size: [1.4, 0.1], z: [0.0, 2.5], textured: true}
  - {type: box, center: [14.35, -2.35], size: [0.1, 1.7], z: [0.0, 2.5], textured: true}
  - {type: box, center: [15.65, -2.35], size: [0.1, 1.7], z: [0.0, 2.5], textured: true}
  - {type: box, center: [15.0, -3.25], size: [1.4, 0.1], z: [0.0, 2.5], textured: true}
  - {type: box, center: [14.35, 2.35], size: [0.1, 1.7], z: [0.0, 2.5], textured: true}
  - {type: box, center: [15.65, 2.35], size: [0.1, 1.7], z: [0.0, 2.5], textured: true}
  - {type: box, center: [15.0, 3.25], size: [1.4, 0.1], z: [0.0, 2.5], textured: true}
walkers:
  - {path: [[8.0, -2.6], [8.0, 2.6]], speed: 1.0, pause: 3.0, start: 2.0}    # crosses at door 1
  - {path: [[15.0, 2.6], [15.0, -2.6]], speed: 0.7, pause: 2.0, start: 6.0}  # crosses at door 2
  - {path: [[23.5, 0.8], [3.0, 0.8]], speed: 0.8, pause: 4.0}                # comes towards the robot
robot:
  start: [0.0, 0.0, 0.0]
  goal: [23.0, -0.3]
  path: [[22.0, -0.3]]
