<launch>
  <!-- The perception nodes of thesis 5.4 / 6.2-6.4 (docs/perception.md). Examples:
         roslaunch active_object_search perception.launch                 (sim backend)
         roslaunch active_object_search perception.launch backend:=cnn    (real CNNs;
           set cnn.yolo_cfg/yolo_weights/places_checkpoint in config/perception.yaml
           or pass a copy of that file as config:=...)
       doors:=false leaves the doorway detection out (the uninformed baseline, 7.3.1). -->
  <arg name="backend" default="sim"/>
  <arg name="config" default="$(find active_object_search)/config/perception.yaml"/>
  <arg name="sim_config" default="$(find active_object_search)/config/sim_detector.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="doors" default="true"/>
  <arg name="vision" default="true"/>

  <node pkg="active_object_search" type="scan_filter" name="scan_filter" output="screen">
    <param name="config" value="$(arg config)"/>
  </node>
  <node pkg="active_object_search" type="scan_costmap" name="scan_costmap" output="screen">
    <param name="config" value="$(arg config)"/>
  </node>
  <node if="$(arg doors)" pkg="active_object_search" type="door_detection"
        name="door_detection" output="screen">
    <param name="config" value="$(arg config)"/>
  </node>
  <node if="$(arg vision)" pkg="active_object_search" type="vision" name="vision"
        output="screen">
    <param name="config" value="$(arg config)"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="sim_config" value="$(arg sim_config)"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
</launch>
