<?xml version="1.0"?>
<package format="3">
  <name>active_object_search</name>
  <version>0.1.0</version>
  <description>
    Active object search for a mobile robot: finds an object of a named COCO class in an
    unknown indoor environment by reasoning about rooms (hybrid topological/semantic map,
    commonsense room/object knowledge, expected-search-time planning). A port of the
    master's thesis described in docs/, with its own GMapping-style SLAM, OctoMap-based
    semantic mapping, vision (YOLOv3 + Places CNN, or a simulated detector), planners, a
    simulator and a move_base-compatible navigation server.
  </description>
  <maintainer email="maintainers@active-object-search.invalid">active_object_search maintainers</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>message_filters</depend>
  <!-- optional: slam_offline reads .gz CARMEN logs directly when zlib is found -->
  <build_depend>zlib</build_depend>
  <depend>octomap</depend>

  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- numpy, scipy, opencv, torch, octomap-python, embreex: pinned in requirements.txt
       and installed into the venv by `make setup` (Debian has no torch or embreex). -->

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>

  <export>
  </export>
</package>
