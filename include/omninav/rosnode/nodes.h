#pragma once

// The ROS 1 nodes (README "ROS"). No ROS header here: the nodes' code is in src/rosnode/.

namespace omninav::rosnode {

// omninav_node: the robot side. Subscribes to the scan, disparity and odometry topics and to
// goals (geometry_msgs/PoseStamped, rviz's "2D Nav Goal"); publishes the free-space map and
// both layers (nav_msgs/OccupancyGrid), the obstacle voxels (sensor_msgs/PointCloud2), the
// two-arc path (nav_msgs/Path), cmd_vel (geometry_msgs/Twist), map -> odom on /tf and its
// pose (nav_msgs/Odometry), its status (std_msgs/String: idle, driving, reached,
// unreachable, sensors stale) and the stereo frames it dropped. Parameters: ~config (the
// YAML configuration, as the CLI's), ~sensors (sensors.yaml). Returns the exit code.
int RunNavigationNode(int argc, char** argv);

// omninav_sim_node: the simulator as a node. Publishes /clock, the simulated scan,
// disparity, odometry, odom -> base_link and the truth world -> base_link_truth on /tf, the
// mounts on /tf_static, and the truth clearance of the robot (omninav_sim/clearance);
// integrates cmd_vel. Parameters: ~world (world YAML), ~seed, ~config, ~sensors, ~rate
// (simulated seconds per wall second, default 1). omninav_sim/pause_scan (std_msgs/Bool)
// stops and restarts the scans (to test a node's watchdog).
int RunSimNode(int argc, char** argv);

}  // namespace omninav::rosnode
