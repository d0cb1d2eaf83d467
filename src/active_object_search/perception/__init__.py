"""Perception cores (ROS-free): scan preprocessing (thesis 6.2), doorway detection
(5.4.3, 6.3) and the vision pipeline (5.4.1-5.4.2, 6.4) with its backends.

The rospy adapters live in ``active_object_search.nodes``; nothing here imports rospy.
"""
