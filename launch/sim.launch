<launch>
  <!-- The simulated Turtlebot 2 (docs/simulator.md). Examples:
         roslaunch active_object_search sim.launch world:=home start:=1
         roslaunch active_object_search sim.launch world:=/path/to/house.yaml rate_factor:=4
         roslaunch active_object_search sim.launch gt_map:=true nav:=true
       world: a built-in name (home, lab, institute) or a world file path;
       start: a named start pose of the world; rate_factor: simulated seconds per wall
       second (0 = as fast as possible); gt_map: publish the ground-truth /map and
       map -> odom; gt_map_mode: slice (obstacles at the LIDAR's 0.15 m, default) or
       footprint (everything the robot's body would hit, table tops included); nav: also start the navigation (launch/navigation.launch);
       noise: false turns range, depth and odometry noise off;
       perception: also start scan filter, scan costmap, doorway detection and vision
       (sim backend, launch/perception.launch); slam: also start the SLAM node on the
       filtered scans (launch/slam.launch; use it instead of gt_map); mapping: the mapping
       node (SLAM and semantic room maps, launch/mapping.launch) instead of the SLAM node;
       doors: false leaves the doorway detection out of perception (uninformed baseline);
       vision: false leaves the vision node out of perception (nav_benchmark: the camera
       costmap without the detector's CPU load); faults: a fault scenario file
       (config/faults/*.yaml, docs/reliability.md): the simulator's topics, tf and /clock
       go out under /sim_raw and the fault_injector node relays them to their usual
       names with the scenario's faults (empty, the default: no injector). -->
  <!-- nav_debug_dir: when set, the navigation server dumps each recovery start there
       (default: the environment variable AOS_NAV_DEBUG_DIR, so nav_benchmark runs can
       be traced) -->
  <arg name="nav_debug_dir" default="$(optenv AOS_NAV_DEBUG_DIR)"/>
  <arg name="world" default="home"/>
  <arg name="start" default="1"/>
  <arg name="rate_factor" default="1.0"/>
  <arg name="gt_map" default="false"/>
  <arg name="gt_map_mode" default="slice"/>
  <arg name="nav" default="false"/>
  <arg name="noise" default="true"/>
  <arg name="perception" default="false"/>
  <arg name="slam" default="false"/>
  <arg name="mapping" default="false"/>
  <arg name="seed" default="0"/>
  <arg name="doors" default="true"/>
  <arg name="vision" default="true"/>
  <arg name="config" default="$(find active_object_search)/config/simulator.yaml"/>
  <arg name="faults" default=""/>
  <!-- map_dir, autosave_period: passed to mapping.launch (the map saved every
       autosave_period s into map_dir and loaded by a respawned mapping node) -->
  <arg name="map_dir" default=""/>
  <arg name="autosave_period" default="0"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="active_object_search" type="simulator" name="simulator" output="screen"
        required="true">
    <param name="world" value="$(arg world)"/>
    <param name="start" value="$(arg start)" type="str"/>
    <param name="rate_factor" value="$(arg rate_factor)"/>
    <param name="gt_map" value="$(arg gt_map)"/>
    <param name="gt_map_mode" value="$(arg gt_map_mode)"/>
    <param name="noise" value="$(arg noise)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="config" value="$(arg config)"/>
    <remap if="$(eval faults != '')" from="/clock" to="/sim_raw/clock"/>
    <remap if="$(eval faults != '')" from="/tf" to="/sim_raw/tf"/>
    <remap if="$(eval faults != '')" from="/scan" to="/sim_raw/scan"/>
    <remap if="$(eval faults != '')" from="/main_camera/rgb/image_raw" to="/sim_raw/main_camera/rgb/image_raw"/>
    <remap if="$(eval faults != '')" from="/main_camera/depth_registered/points" to="/sim_raw/main_camera/depth_registered/points"/>
    <remap if="$(eval faults != '')" from="/main_camera/rgb/camera_info" to="/sim_raw/main_camera/rgb/camera_info"/>
    <remap if="$(eval faults != '')" from="/door_camera/depth/points" to="/sim_raw/door_camera/depth/points"/>
    <remap if="$(eval faults != '')" from="/door_camera/depth/camera_info" to="/sim_raw/door_camera/depth/camera_info"/>
    <remap if="$(eval faults != '')" from="/odom" to="/sim_raw/odom"/>
    <remap if="$(eval faults != '')" from="/sim/robot_pose" to="/sim_raw/sim/robot_pose"/>
  </node>
  <node if="$(eval faults != '')" pkg="active_object_search" type="fault_injector"
        name="fault_injector" output="screen" required="true">
    <param name="scenario" value="$(arg faults)"/>
  </node>

  <include if="$(arg nav)" file="$(find active_object_search)/launch/navigation.launch">
    <arg name="debug_dir" value="$(arg nav_debug_dir)"/>
    <arg name="clear_camera_marks" value="$(arg mapping)"/>
  </include>
  <include if="$(arg perception)" file="$(find active_object_search)/launch/perception.launch">
    <arg name="backend" value="sim"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="doors" value="$(arg doors)"/>
    <arg name="vision" value="$(arg vision)"/>
  </include>
  <include if="$(eval slam and not mapping)" file="$(find active_object_search)/launch/slam.launch"/>
  <include if="$(arg mapping)" file="$(find active_object_search)/launch/mapping.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="map_dir" value="$(arg map_dir)"/>
    <arg name="autosave_period" value="$(arg autosave_period)"/>
  </include>
</launch>
