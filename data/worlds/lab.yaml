# The paper's laboratory (Figs. 10 and 11): a room with tables (tops seen by stereo, thin
# legs seen by the LRF), chairs, a blackout-curtain partition that stereo cannot match, a
# glass panel the LRF looks through, a dark chair that returns 30% of the LRF's beams, and
# a door into a long, plain corridor. Thin objects (walls, the 5 cm curtain) are aligned with the
# 5 cm grid, so that ground truth does not mark cells that are only half filled. Units: m, rad.
name: lab
objects:
  - {type: box, center: [3.000, -3.000], size: [8.100, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # room: south wall
  - {type: box, center: [3.000, 3.000], size: [8.100, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # north wall
  - {type: box, center: [-1.000, 0.000], size: [0.100, 6.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # west wall
  - {type: box, center: [7.000, -1.750], size: [0.100, 2.600], z: [0.00, 2.50], yaw: 0.000, textured: true}   # east wall, south of the door
  - {type: box, center: [7.000, 1.750], size: [0.100, 2.600], z: [0.00, 2.50], yaw: 0.000, textured: true}   # east wall, north of the door
  - {type: box, center: [2.000, 1.800], size: [1.200, 0.800], z: [0.68, 0.72], yaw: 0.000, textured: true}   # table A: top
  - {type: cylinder, center: [1.450, 1.450], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [1.450, 2.150], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [2.550, 1.450], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [2.550, 2.150], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: box, center: [2.000, 1.050], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair A: seat
  - {type: cylinder, center: [1.820, 0.870], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [1.820, 1.230], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [2.180, 0.870], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [2.180, 1.230], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [2.000, 0.860], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [4.500, -1.900], size: [1.200, 0.800], z: [0.68, 0.72], yaw: 0.000, textured: true}   # table B: top
  - {type: cylinder, center: [3.950, -2.250], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [3.950, -1.550], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [5.050, -2.250], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [5.050, -1.550], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: box, center: [4.500, -1.150], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair B: seat
  - {type: cylinder, center: [4.320, -1.330], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.320, -0.970], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.680, -1.330], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.680, -0.970], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [4.500, -0.960], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [5.025, 1.750], size: [0.050, 2.500], z: [0.00, 2.50], yaw: 0.000, textured: false}   # blackout curtain partition, floor to ceiling (textureless)
  - {type: box, center: [0.000, -2.700], size: [1.000, 0.500], z: [0.00, 1.20], yaw: 0.000, textured: true}   # cabinet
  - {type: box, center: [-0.700, 2.400], size: [0.500, 1.000], z: [0.00, 0.75], yaw: 0.000, textured: true}   # low cabinet
  - {type: cylinder, center: [3.000, -2.500], radius: 0.150, z: [0.00, 1.00], textured: true}   # waste bin
  - {type: box, center: [6.225, -2.450], size: [0.050, 1.000], z: [0.00, 2.00], yaw: 0.000, textured: true, lrf: false}   # glass partition panel (manifestation print and reflections: the stereo matches it, the LRF looks through it)
  - {type: box, center: [6.225, -1.925], size: [0.050, 0.050], z: [0.00, 2.00], yaw: 0.000, textured: true}   # its frame post
  - {type: box, center: [3.400, 2.600], size: [0.400, 0.400], z: [0.42, 0.46], yaw: 0.000, textured: true, lrf_return: 0.3}   # dark chair (black fabric: 30% of LRF beams return): seat
  - {type: cylinder, center: [3.225, 2.425], radius: 0.015, z: [0.00, 0.42], textured: true, lrf_return: 0.3}   # leg
  - {type: cylinder, center: [3.225, 2.775], radius: 0.015, z: [0.00, 0.42], textured: true, lrf_return: 0.3}   # leg
  - {type: cylinder, center: [3.575, 2.425], radius: 0.015, z: [0.00, 0.42], textured: true, lrf_return: 0.3}   # leg
  - {type: cylinder, center: [3.575, 2.775], radius: 0.015, z: [0.00, 0.42], textured: true, lrf_return: 0.3}   # leg
  - {type: box, center: [3.400, 2.780], size: [0.400, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true, lrf_return: 0.3}   # backrest
  - {type: box, center: [13.000, -1.000], size: [12.000, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # corridor: south wall
  - {type: box, center: [13.000, 1.000], size: [12.000, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # corridor: north wall
  - {type: box, center: [19.000, 0.000], size: [0.100, 2.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # corridor: end wall
robot:
  start: [0.0, 0.0, 0.0]
  look_around: true               # one turn on the spot first: the LRF sees all round the start
  goal: [17.5, 0.0]
  path: [[1.0, -0.9], [3.0, -0.5], [4.2, 0.0], [5.8, 0.0], [7.0, 0.0], [10.0, 0.0], [17.0, 0.0]]
