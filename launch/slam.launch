<launch>
  <!-- The GMapping-style SLAM node (docs/slam.md) on the thesis' filtered scans (6.2).
       slam_gmapping's parameter names; values here are those the Hokuyo URG-04LX (5.2)
       needs, everything else keeps slam_gmapping's defaults. -->
  <arg name="scan" default="scan_filtered"/>
  <arg name="particles" default="30"/>
  <node pkg="active_object_search" type="slam_node" name="slam_node" output="screen">
    <remap from="scan" to="$(arg scan)"/>
    <param name="particles" value="$(arg particles)"/>
    <param name="maxRange" value="4.0"/>    <!-- 5.2: URG-04LX range -->
    <param name="maxUrange" value="3.9"/>   <!-- beams at full range only clear space -->
    <param name="base_frame" value="base_footprint"/>
    <param name="odom_frame" value="odom"/>
    <param name="map_frame" value="map"/>
  </node>
</launch>
