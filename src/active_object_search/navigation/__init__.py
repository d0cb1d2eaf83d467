"""ROS-free navigation core behind the package's move_base-compatible server.

``grid`` (occupancy grid geometry), ``costmap`` (costmap_2d-style inflation and the
scan obstacle layer), ``planner`` (optimal 8-connected Dijkstra on the inflated grid),
``path`` (pruning and resampling), ``controller`` (pure-pursuit unicycle follower within
velocity and acceleration limits, obstacle checks), ``recovery`` (clear / rotate / back
up), ``navigator`` (the goal state machine the node drives at ``controller_frequency``).
"""
