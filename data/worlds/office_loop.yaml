# An office floor (18 m x 18 m) with rooms along a ring corridor: the corridor, 2 m wide, runs
# round a core of two rooms (meeting room, open-plan desks), with three rooms to the south
# and two to the north, each behind a 1 m door. The robot drives once round the ring and back
# to its start, about 48 m, for loop closure. Tables show tops to the stereo and thin legs to
# the LRF; some surfaces are plain (textureless): a wall of the core, a whiteboard, cupboards,
# a column. Thin objects are aligned with the 5 cm grid. Units: m, rad.
name: office_loop
objects:
  # building: outer walls
  - {type: box, center: [8.000, -5.000], size: [18.100, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # outer south wall
  - {type: box, center: [8.000, 13.000], size: [18.100, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # outer north wall
  - {type: box, center: [-1.000, 4.000], size: [0.100, 17.900], z: [0.00, 2.50], yaw: 0.000, textured: true}   # outer west wall
  - {type: box, center: [17.000, 4.000], size: [0.100, 17.900], z: [0.00, 2.50], yaw: 0.000, textured: true}   # outer east wall
  # corridor ring, outer side: walls with doors into the south and north rooms
  - {type: box, center: [0.500, -1.000], size: [3.000, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # corridor south wall, doors at x 2-3, 7.5-8.5, 13-14
  - {type: box, center: [5.250, -1.000], size: [4.500, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  - {type: box, center: [10.750, -1.000], size: [4.500, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  - {type: box, center: [15.500, -1.000], size: [3.000, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  - {type: box, center: [1.250, 9.000], size: [4.500, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # corridor north wall, doors at x 3.5-4.5, 11.5-12.5
  - {type: box, center: [8.000, 9.000], size: [7.000, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  - {type: box, center: [14.750, 9.000], size: [4.500, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  # corridor ring, inner side: the core block x [1, 15], y [1, 7], two rooms
  - {type: box, center: [1.975, 1.000], size: [2.050, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # core south wall, doors at x 3-4, 11-12
  - {type: box, center: [7.500, 1.000], size: [7.000, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  - {type: box, center: [13.525, 1.000], size: [3.050, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  - {type: box, center: [3.475, 7.000], size: [5.050, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # core north wall, doors at x 6-7, 13-14
  - {type: box, center: [10.000, 7.000], size: [6.000, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true, texture: repetitive}   # continued: horizontal wooden slats (repetitive in the rendered images)
  - {type: box, center: [14.525, 7.000], size: [1.050, 0.100], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  - {type: box, center: [1.000, 4.000], size: [0.100, 5.900], z: [0.00, 2.50], yaw: 0.000, textured: true}   # core west wall
  - {type: box, center: [15.000, 4.000], size: [0.100, 5.900], z: [0.00, 2.50], yaw: 0.000, textured: false}   # core east wall: plain white paint (textureless)
  - {type: box, center: [8.000, 2.275], size: [0.100, 2.450], z: [0.00, 2.50], yaw: 0.000, textured: true}   # core partition, door at y 3.5-4.5
  - {type: box, center: [8.000, 5.725], size: [0.100, 2.450], z: [0.00, 2.50], yaw: 0.000, textured: true}   # continued
  # south rooms y [-5, -1]: partitions
  - {type: box, center: [5.000, -3.000], size: [0.100, 3.900], z: [0.00, 2.50], yaw: 0.000, textured: true}   # partition
  - {type: box, center: [11.000, -3.000], size: [0.100, 3.900], z: [0.00, 2.50], yaw: 0.000, textured: true}   # partition
  # north rooms y [9, 13]: partition
  - {type: box, center: [8.000, 11.000], size: [0.100, 3.900], z: [0.00, 2.50], yaw: 0.000, textured: true}   # partition
  # core west room: meeting room
  - {type: box, center: [4.500, 4.000], size: [2.400, 1.200], z: [0.68, 0.72], yaw: 0.000, textured: true}   # meeting table: top
  - {type: cylinder, center: [3.350, 3.450], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [3.350, 4.550], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [5.650, 3.450], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [5.650, 4.550], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: box, center: [3.900, 3.000], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [3.720, 2.820], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [3.720, 3.180], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.080, 2.820], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.080, 3.180], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [3.900, 2.810], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [5.100, 3.000], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [4.920, 2.820], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.920, 3.180], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [5.280, 2.820], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [5.280, 3.180], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [5.100, 2.810], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [3.900, 5.000], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [3.720, 4.820], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [3.720, 5.180], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.080, 4.820], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.080, 5.180], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [3.900, 5.190], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [5.100, 5.000], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [4.920, 4.820], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [4.920, 5.180], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [5.280, 4.820], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [5.280, 5.180], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [5.100, 5.190], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [1.075, 4.000], size: [0.050, 1.800], z: [0.90, 2.00], yaw: 0.000, textured: false}   # whiteboard on the west wall (textureless)
  - {type: cylinder, center: [7.500, 6.500], radius: 0.200, z: [0.00, 0.45], textured: true}   # plant pot
  - {type: cylinder, center: [7.500, 6.500], radius: 0.400, z: [0.45, 1.40], textured: true}   # plant, wider than its pot
  # core east room: open-plan desks
  - {type: box, center: [10.500, 3.400], size: [1.600, 0.800], z: [0.68, 0.72], yaw: 0.000, textured: true}   # desk: top
  - {type: cylinder, center: [9.750, 3.050], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [9.750, 3.750], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [11.250, 3.050], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [11.250, 3.750], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: box, center: [12.500, 3.400], size: [1.600, 0.800], z: [0.68, 0.72], yaw: 0.000, textured: true}   # desk: top
  - {type: cylinder, center: [11.750, 3.050], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [11.750, 3.750], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [13.250, 3.050], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [13.250, 3.750], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: box, center: [10.500, 4.200], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [10.320, 4.020], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [10.320, 4.380], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [10.680, 4.020], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [10.680, 4.380], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [10.500, 4.390], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [12.500, 4.200], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [12.320, 4.020], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [12.320, 4.380], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [12.680, 4.020], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [12.680, 4.380], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [12.500, 4.390], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [9.300, 6.650], size: [1.000, 0.500], z: [0.00, 0.80], yaw: 0.000, textured: true}   # low cabinet
  - {type: box, center: [9.000, 1.500], size: [0.600, 0.500], z: [0.00, 1.00], yaw: 0.000, textured: true}   # printer
  - {type: box, center: [14.500, 6.500], size: [0.800, 0.600], z: [0.00, 1.90], yaw: 0.000, textured: false}   # cupboard (plain, textureless)
  - {type: cylinder, center: [9.000, 4.000], radius: 0.150, z: [0.00, 0.35], textured: true}   # waste bin
  # corridor: a few things along the walls, clear of the centre line by 0.55 m
  - {type: cylinder, center: [5.500, -0.750], radius: 0.150, z: [0.00, 1.20], textured: true}   # water cooler
  - {type: box, center: [9.500, 8.750], size: [1.600, 0.400], z: [0.00, 0.45], yaw: 0.000, textured: true}   # bench
  - {type: box, center: [16.750, 3.500], size: [0.400, 0.600], z: [0.00, 0.50], yaw: 0.000, textured: true}   # cardboard box
  - {type: box, center: [16.750, 4.300], size: [0.400, 0.400], z: [0.00, 0.30], yaw: 0.000, textured: true}   # low cardboard box
  - {type: box, center: [-0.800, 5.000], size: [0.300, 0.800], z: [0.00, 1.00], yaw: 0.000, textured: false}   # fire hose cabinet (plain, textureless)
  - {type: cylinder, center: [6.500, 0.750], radius: 0.150, z: [0.00, 0.90], textured: true}   # umbrella stand
  # south-west room: office
  - {type: box, center: [1.000, -3.200], size: [1.600, 0.800], z: [0.68, 0.72], yaw: 0.000, textured: true}   # desk: top
  - {type: cylinder, center: [0.250, -3.550], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [0.250, -2.850], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [1.750, -3.550], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [1.750, -2.850], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: box, center: [1.000, -2.400], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [0.820, -2.580], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [0.820, -2.220], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [1.180, -2.580], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [1.180, -2.220], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [1.000, -2.210], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [-0.600, -2.500], size: [0.600, 1.600], z: [0.00, 1.20], yaw: 0.000, textured: true}   # shelf
  # south room: storage
  - {type: box, center: [6.000, -4.400], size: [1.000, 0.800], z: [0.00, 0.60], yaw: 0.000, textured: true}   # boxes
  - {type: box, center: [6.000, -4.400], size: [0.800, 0.600], z: [0.60, 1.00], yaw: 0.000, textured: true}   # boxes on top
  - {type: box, center: [7.600, -4.500], size: [0.600, 0.600], z: [0.00, 0.40], yaw: 0.000, textured: true}   # box
  - {type: box, center: [9.400, -4.500], size: [1.000, 0.600], z: [0.00, 1.80], yaw: 0.000, textured: true}   # shelf
  - {type: box, center: [10.600, -2.500], size: [0.600, 1.200], z: [0.00, 1.00], yaw: 0.000, textured: true}   # cabinet
  - {type: box, center: [8.600, -2.000], size: [0.300, 0.300], z: [0.00, 0.30], yaw: 0.000, textured: true}   # low box (below the robot's 1.1 m)
  # south-east room: lounge
  - {type: box, center: [14.000, -4.500], size: [2.000, 0.800], z: [0.00, 0.45], yaw: 0.000, textured: true}   # sofa: seat
  - {type: box, center: [14.000, -4.850], size: [2.000, 0.100], z: [0.45, 0.90], yaw: 0.000, textured: true}   # sofa: back
  - {type: box, center: [14.000, -3.000], size: [1.000, 0.600], z: [0.40, 0.44], yaw: 0.000, textured: true}   # coffee table: top
  - {type: cylinder, center: [13.550, -3.250], radius: 0.020, z: [0.00, 0.40], textured: true}   # leg
  - {type: cylinder, center: [13.550, -2.750], radius: 0.020, z: [0.00, 0.40], textured: true}   # leg
  - {type: cylinder, center: [14.450, -3.250], radius: 0.020, z: [0.00, 0.40], textured: true}   # leg
  - {type: cylinder, center: [14.450, -2.750], radius: 0.020, z: [0.00, 0.40], textured: true}   # leg
  - {type: cylinder, center: [16.300, -1.600], radius: 0.250, z: [0.00, 1.00], textured: false}   # round plain column (textureless)
  # north-west room: office
  - {type: box, center: [2.000, 11.000], size: [1.600, 0.800], z: [0.68, 0.72], yaw: 0.000, textured: true}   # desk: top
  - {type: cylinder, center: [1.250, 10.650], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [1.250, 11.350], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [2.750, 10.650], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [2.750, 11.350], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: box, center: [2.000, 10.200], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [1.820, 10.020], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [1.820, 10.380], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [2.180, 10.020], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [2.180, 10.380], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [2.000, 10.010], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [6.000, 11.000], size: [1.600, 0.800], z: [0.68, 0.72], yaw: 0.000, textured: true}   # desk: top
  - {type: cylinder, center: [5.250, 10.650], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [5.250, 11.350], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [6.750, 10.650], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: cylinder, center: [6.750, 11.350], radius: 0.020, z: [0.00, 0.68], textured: true}   # leg
  - {type: box, center: [6.000, 10.200], size: [0.420, 0.420], z: [0.42, 0.46], yaw: 0.000, textured: true}   # chair: seat
  - {type: cylinder, center: [5.820, 10.020], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [5.820, 10.380], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [6.180, 10.020], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: cylinder, center: [6.180, 10.380], radius: 0.015, z: [0.00, 0.42], textured: true}   # leg
  - {type: box, center: [6.000, 10.010], size: [0.420, 0.040], z: [0.46, 0.90], yaw: 0.000, textured: true}   # backrest
  - {type: box, center: [-0.600, 10.500], size: [0.600, 1.400], z: [0.00, 1.20], yaw: 0.000, textured: true}   # shelf
  # north-east room: kitchen
  - {type: cylinder, center: [12.000, 11.300], radius: 0.600, z: [0.72, 0.76], textured: true}   # round table: top
  - {type: cylinder, center: [12.000, 11.300], radius: 0.050, z: [0.00, 0.72], textured: true}   # its central leg
  - {type: box, center: [16.600, 11.000], size: [0.700, 3.000], z: [0.00, 0.90], yaw: 0.000, textured: true}   # counter
  - {type: box, center: [9.000, 12.600], size: [0.800, 0.700], z: [0.00, 1.80], yaw: 0.000, textured: false}   # fridge (plain, textureless)
robot:
  start: [2.0, 0.0, 0.0]
  look_around: true               # one turn on the spot first: the LRF sees all round the start
  goal: [16.0, 8.0]               # the far corner of the ring
  # Once round the ring anticlockwise (east, north, west, south) and back to the start.
  path: [[8.0, 0.0], [16.0, 0.0], [16.0, 8.0], [0.0, 8.0], [0.0, 0.0], [2.0, 0.0]]
