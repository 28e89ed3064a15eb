<!-- omninav_node on a real robot: the robot's driver publishes /scan, /stereo/disparity,
     /odom and /tf_static (base_link -> laser, base_link -> stereo); omninav_node drives
     /cmd_vel. Usage: roslaunch launch/robot.launch sensors:=/path/to/sensors.yaml
     [config:=...] (topics and frames: the configuration's ros section). -->
<launch>
  <arg name="config" default="$(find omninav)/data/config/default.yaml"/>
  <arg name="sensors"/>
  <node pkg="omninav" type="omninav_node" name="omninav" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="sensors" value="$(arg sensors)"/>
  </node>
</launch>
