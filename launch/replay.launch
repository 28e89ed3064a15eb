<!-- A bag replayed through omninav_node, on the bag's clock. Usage: roslaunch
     launch/replay.launch bag:=/path/to/log.bag sensors:=/path/to/sensors.yaml [rviz:=true]
     [rate:=2] (rosbag play's rate). Ends when the bag has been played. -->
<launch>
  <arg name="bag"/>
  <arg name="sensors"/>
  <arg name="config" default="$(find omninav)/data/config/default.yaml"/>
  <arg name="rviz" default="false"/>
  <arg name="rate" default="1"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="play" args="--clock -r $(arg rate) $(arg bag)" required="true"/>
  <node pkg="omninav" type="omninav_node" name="omninav" output="screen">
    <param name="config" value="$(arg config)"/>
    <param name="sensors" value="$(arg sensors)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find omninav)/launch/omninav.rviz"/>
</launch>
