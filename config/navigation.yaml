# Parameters of the move_base-compatible navigation server (nodes/move_base_server.py,
# docs/navigation.md). Names follow move_base / costmap_2d / base_local_planner /
# global_planner where they mean the same; every key can also be set as a private
# parameter of the node (flat name, e.g. _max_vel_x:=0.3). "choice" marks this
# package's choice where the thesis gives no value.

server:
  controller_frequency: 10.0     # Hz, control loop (move_base default 20; choice)
  planner_frequency: 1.0         # Hz, periodic re-plan while driving (choice)
  planner_patience: 3.0          # s without a valid plan before a recovery (choice)
  controller_patience: 5.0       # s of a blocked path before a recovery (choice)
  oscillation_timeout: 20.0      # s without progress before a recovery (choice)
  oscillation_distance: 0.2      # m of cost-to-goal drop that counts as progress (choice)
  scan_timeout: 1.0              # s, older scans are not used to check the path (choice)
  path_spacing: 0.05             # m between poses of the published plan (choice)

costmap:
  robot_radius: 0.18             # m, Turtlebot 2 / Kobuki footprint (thesis 5.2)
  footprint_padding: 0.05        # m added to the radius for planning (choice)
  inflation_radius: 0.55         # m, cost gradient reaches this far (choice)
  cost_scaling_factor: 10.0      # 1/m, costmap_2d default
  lethal_cost_threshold: 65      # occupancy >= this is an obstacle (map_server's 0.65)
  track_unknown_space: true      # -1 cells stay unknown (costmap_2d)
  obstacle_range: 3.5            # m, scan hits marked up to this range (choice, LIDAR 4 m, 5.2)
  raytrace_range: 4.0            # m, scan rays clear up to this range (LIDAR max, 5.2)
  camera_hfov_deg: 58.0          # deg, main camera's view (5.2): only beams within it clear camera marks
  camera_clear_min_range: 1.5    # m, camera marks nearer the sensor stay: (1.0 - 0.15) / tan 30 deg (5.2 geometry)
  camera_clear_max_range: 3.5    # m, nor beyond the camera's range (5.2)
  camera_point_radius: 0.025     # m, scan_costmap's point_radius (config/perception.yaml): camera hits marked this much farther along the beam
  map_obstacle_margin: 0.1       # m, scan hits (LIDAR or camera) this near a map obstacle are that obstacle, not marked (choice)

planner:
  allow_unknown: false           # goals/paths in unknown space are refused (choice)
  neutral_cost: 50.0             # global_planner default
  cost_factor: 0.8               # global_planner's cost multiplier (choice; default 3.0)
  unknown_cost: 100              # costmap value of unknown cells when allowed (choice)
  default_tolerance: 0.1         # m, a goal the camera's hits put within the robot radius is planned to the nearest free cell within this (global_planner's name; its default 0.0)
  start_escape_radius: 0.3       # m, robot inside the inscribed zone starts from the nearest free cell (choice)

controller:
  max_vel_x: 0.4                 # m/s (Kobuki max 0.7, not used at full speed, thesis 5.2)
  max_vel_theta: 0.5             # rad/s, sharp images for the vision (thesis 6.4)
  min_in_place_vel_theta: 0.1    # rad/s (choice)
  acc_lim_x: 0.5                 # m/s^2 (choice)
  acc_lim_theta: 1.0             # rad/s^2 (choice)
  xy_goal_tolerance: 0.1         # m, base_local_planner default
  yaw_goal_tolerance: 0.1        # rad (choice; base_local_planner 0.05)
  latch_xy_goal_tolerance: true  # rotate on the spot once the position is reached (choice)
  lookahead_distance: 0.4        # m, pure-pursuit carrot (choice)
  rotate_in_place_angle: 0.8     # rad, heading error that turns on the spot first (choice)
  heading_gain: 2.0              # 1/s, in-place turn rate per rad of error (choice)
  obstacle_check_distance: 0.8   # m of path ahead checked against the scan (choice)
  obstacle_clearance: 0.0        # m added to robot_radius in that check (choice)
  motion_clearance: 0.03         # m added to robot_radius in the stopping-arc check of each command (choice)

recovery:
  recovery_behavior_enabled: true   # move_base
  clearing_rotation_allowed: true   # move_base
  backup_distance: 0.15             # m (choice)
  backup_speed: 0.1                 # m/s (choice)
  recovery_behaviors: [clear, rotate, backup]   # order tried (move_base-like; choice)
  conservative_reset_dist: 3.0      # m, move_base default: clear keeps obstacles within half of it
  clear_camera_marks: false         # clear also forgets the near camera marks (sim.launch: true with the mapping node's /map)
