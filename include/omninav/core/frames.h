#pragma once

// Units and frames used everywhere in omninav.
//
// - SI units: metres, seconds, radians. Angles are counter-clockwise positive.
// - Robot frame: x forward, y left, z up; the origin is on the floor under the
//   robot's rotation centre.
// - World frame: the odometry (or map) frame; z = 0 is the floor.
// - A 2D pose (x, y, theta) is the robot frame expressed in the world frame,
//   written `world_T_robot` in code: p_world = world_T_robot * p_robot.
// - A sensor mounting is (x, y, z, yaw) of the sensor frame in the robot frame.
//
// Names carry their frame and unit where it is not obvious: `range_m`,
// `world_T_robot`, `bearing_rad`.
