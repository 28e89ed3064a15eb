<!-- The simulated closed loop: omninav_sim_node (the world, /clock) and omninav_node, with
     rviz. Usage: roslaunch launch/sim.launch [world:=...] [rviz:=false]; then a goal with
     rviz's "2D Nav Goal" (the map frame is where the robot started). -->
<launch>
  <arg name="world" default="$(find omninav)/data/worlds/lab.yaml"/>
  <arg name="config" default="$(find omninav)/data/config/default.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="rviz" default="true"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="omninav" type="omninav_sim_node" name="omninav_sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="config" value="$(arg config)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
  <node pkg="omninav" type="omninav_node" name="omninav" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find omninav)/launch/omninav.rviz"/>
</launch>
