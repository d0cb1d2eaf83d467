<launch>
  <!-- move_base-compatible navigation server (docs/navigation.md). sim.launch includes
       this file with nav:=true; on a real robot with move_base, leave it out. -->
  <arg name="config" default="$(find active_object_search)/config/navigation.yaml"/>
  <arg name="map_topic" default="/map"/>
  <arg name="scan_topic" default="/scan"/>
  <arg name="scan_costmap_topic" default="/scan_costmap"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>
  <arg name="robot_base_frame" default="base_footprint"/>
  <arg name="max_vel_theta" default="0.5"/>
  <!-- trace: log each change of the controller's state with the pose (tracing a goal) -->
  <arg name="trace" default="$(optenv AOS_NAV_TRACE false)"/>
  <!-- debug_dir: when set, one npz per recovery start (map, obstacle layers, pose, goal) -->
  <arg name="debug_dir" default=""/>
  <!-- clear_camera_marks: the clear recovery also forgets the camera's near marks (for a
       /map that carries what the camera sees below the robot, the mapping node's) -->
  <arg name="clear_camera_marks" default="false"/>
  <node pkg="active_object_search" type="move_base_server" name="move_base" output="screen">
    <param name="config" value="$(arg config)"/>
    <param name="robot_base_frame" value="$(arg robot_base_frame)"/>
    <param name="max_vel_theta" value="$(arg max_vel_theta)"/>
    <param name="trace" value="$(arg trace)"/>
    <param name="debug_dir" value="$(arg debug_dir)"/>
    <param name="clear_camera_marks" value="$(arg clear_camera_marks)"/>
    <remap from="map" to="$(arg map_topic)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
    <remap from="scan_costmap" to="$(arg scan_costmap_topic)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
  </node>
</launch>
