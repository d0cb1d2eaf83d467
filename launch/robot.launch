<launch>
  <!-- On a real Turtlebot 2-class robot (docs/real_robot.md). The robot's own drivers
       must provide (thesis 6.1): /scan (hokuyo_node), /odom and tf odom -> base_footprint
       (kobuki), the main RGB-D camera as /main_camera/rgb/image_raw and
       /main_camera/depth_registered/points (openni2, depth registered, 5 Hz), the upward
       door camera as /door_camera/depth/points, and the static tf of the sensor mounts
       (base_footprint -> base_link -> laser, main_camera_link, door_camera_link).
       Arguments:
         backend: cnn (YOLOv3 + Places CNN; weights as in docs/perception.md) or sim
         nav: external (the robot's own move_base, the default) or own (this package's
              move_base-compatible server, for robots without move_base)
         doors: false leaves doorway detection out (the uninformed baseline, 7.3.1)
         mapping: true (default) runs mapping_node (SLAM and the semantic room maps,
              docs/mapping.md); false only the SLAM node -->
  <arg name="backend" default="cnn"/>
  <arg name="nav" default="external"/>
  <arg name="doors" default="true"/>
  <arg name="mapping" default="true"/>
  <arg name="perception_config" default="$(find active_object_search)/config/perception.yaml"/>

  <param name="/use_sim_time" value="false"/>

  <include file="$(find active_object_search)/launch/perception.launch">
    <arg name="backend" value="$(arg backend)"/>
    <arg name="doors" value="$(arg doors)"/>
    <arg name="config" value="$(arg perception_config)"/>
  </include>

  <include if="$(arg mapping)" file="$(find active_object_search)/launch/mapping.launch"/>
  <include unless="$(arg mapping)" file="$(find active_object_search)/launch/slam.launch"/>

  <include if="$(eval nav == 'own')"
           file="$(find active_object_search)/launch/navigation.launch"/>
</launch>
