<launch>
  <!-- The whole search in the simulator (thesis 7.3; docs/evaluation.md): simulator,
       perception (sim vision backend), mapping node, navigation server and both planners.
       Send a search with
         scripts/ros_env rosrun active_object_search search_object spoon
       or run one episode end to end with search_episode / make demo. Arguments:
         world, start: the world (built-in name or file) and its named start pose
         strategy: intelligent (the thesis' system) or uninformed (7.3.1 baseline: no
                   doorway detection, so one room and no doorways; the low-level planner
                   explores before it searches)
         rate_factor: simulated seconds per wall second (0 = as fast as it runs)
         seed: seeds the simulator's noise, the vision backend and the particle filter
         debug_dir: when set, the low-level planner writes one npz per view-pose
                    decision there (docs/low_level_planner.md, "Reading a search") and
                    the navigation server one npz per recovery start
         map_dir, autosave_period: the mapping node saves its map into map_dir every
                 autosave_period s (0, the default: never) and a respawned node loads it
                 (docs/mapping.md); passed to sim.launch
         faults: a fault scenario file (docs/reliability.md; empty, the default: none),
                 passed to sim.launch
         headless: true keeps the simulator's optional debug output off (no GUI exists;
                   the flag is kept for scripts written against other simulators) -->
  <arg name="world" default="home"/>
  <arg name="start" default="1"/>
  <arg name="strategy" default="intelligent"/>
  <arg name="rate_factor" default="1.0"/>
  <arg name="headless" default="true"/>
  <arg name="seed" default="0"/>
  <arg name="debug_dir" default=""/>
  <arg name="faults" default=""/>
  <arg name="map_dir" default=""/>
  <arg name="autosave_period" default="0"/>

  <include file="$(find active_object_search)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="start" value="$(arg start)"/>
    <arg name="rate_factor" value="$(arg rate_factor)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="nav" value="true"/>
    <arg name="perception" value="true"/>
    <arg name="doors" value="$(eval strategy == 'intelligent')"/>
    <arg name="mapping" value="true"/>
    <arg name="nav_debug_dir" value="$(arg debug_dir)"/>
    <arg name="faults" value="$(arg faults)"/>
    <arg name="map_dir" value="$(arg map_dir)"/>
    <arg name="autosave_period" value="$(arg autosave_period)"/>
  </include>

  <node pkg="active_object_search" type="high_level_planner" name="high_level_planner"
        output="screen"/>
  <node pkg="active_object_search" type="low_level_planner" name="low_level_planner"
        output="screen">
    <param name="strategy" value="$(eval 'informed' if strategy == 'intelligent' else 'uninformed')"/>
    <param name="debug_dir" value="$(arg debug_dir)"/>
  </node>
</launch>
