<launch>
  <!-- mapping_node (docs/mapping.md): SLAM and the semantic room maps on the filtered scans,
       the main camera cloud, the vision results and the doorway detections. Publishes the
       latched /map (navigation map), /mapping/slam_map, /mapping/doorways and map -> odom.
       Parameters: config/mapping.yaml (sections mapping, mapping_node, mapping_slam, map_switch, topology, room_attributes) and
       config/detection_ranges.yaml (~detection_ranges: per-class range of the negative
       evidence, package addition to Eq. 5.5). -->
  <arg name="scan" default="scan_filtered"/>
  <arg name="particles" default="10"/>
  <arg name="seed" default="0"/>
  <arg name="config" default="$(find active_object_search)/config/mapping.yaml"/>
  <arg name="detection_ranges" default="$(find active_object_search)/config/detection_ranges.yaml"/>
  <!-- save and restore (docs/mapping.md): a directory for ~save / ~load; when it holds a
       saved map, the node loads it at its first scan; autosave_period > 0 saves it there
       every that many seconds. The node is respawned when it dies (respawn="true", issue
       17): with map_dir set the new process goes on in the last saved map -->
  <arg name="map_dir" default=""/>
  <arg name="autosave_period" default="0"/>
  <node pkg="active_object_search" type="mapping_node" name="mapping_node" output="screen"
        respawn="true" respawn_delay="1">
    <rosparam file="$(arg config)" command="load"/>
    <rosparam file="$(arg detection_ranges)" command="load"/>
    <remap from="scan_filtered" to="$(arg scan)"/>
    <param name="particles" value="$(arg particles)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="base_frame" value="base_footprint"/>
    <param name="odom_frame" value="odom"/>
    <param name="map_frame" value="map"/>
    <param name="map_dir" type="str" value="$(arg map_dir)"/>
    <param name="autosave_period" type="double" value="$(arg autosave_period)"/>
  </node>
</launch>
