<?xml version="1.0"?>
<!-- So that roslaunch finds omninav's nodes (build/apps/omninav_node, omninav_sim_node) when
     this checkout is on ROS_PACKAGE_PATH: see README, "ROS". omninav builds with CMake, not
     catkin. -->
<package format="2">
  <name>omninav</name>
  <version>0.1.0</version>
  <description>3D-aware navigation mapping with an omnidirectional stereo camera and a 2D laser</description>
  <maintainer email="omninav@example.org">omninav</maintainer>
  <license>BSD</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>stereo_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_msgs</depend>
</package>
