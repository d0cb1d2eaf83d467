# Robot and planner parameters (thesis 5.2, 5.6, 5.7, 6.6, 6.7). "(choice)" marks values
# the thesis does not give; docs/parameters.md explains each choice.
# Loaded by active_object_search.core.options.load_planning().
robot:
  max_vel_x: 0.7                    # 5.2: [m/s] Kobuki maximum (not used at full speed)
  max_vel_theta: 3.141592653589793  # 5.2: [rad/s] 180 deg/s
  radius: 0.18                      # 5.2 (choice): [m] Turtlebot 2 footprint radius
  height: 1.1                       # 5.2 (choice): [m] obstacles below are projected to 2D
  laser_height: 0.15                # 5.2: [m] Hokuyo URG-04LX mount
  laser_min_range: 0.02             # 5.2: [m]
  laser_max_range: 4.0              # 5.2: [m]
  laser_fov_deg: 240.0              # 5.2: [deg] -120..+120
  laser_resolution_deg: 0.36        # 5.2: [deg]
  laser_rate: 10.0                  # 5.2: [Hz]
  camera_height: 1.0                # 5.2: [m] main RGB-D camera, pitched down
  camera_hfov_deg: 58.0             # 5.2: [deg]
  camera_vfov_deg: 45.0             # 5.2: [deg]
  camera_min_tilt_deg: -30.0        # 5.2: [deg] visible band -30..+15 deg
  camera_max_tilt_deg: 15.0         # 5.2: [deg]
  camera_min_range: 0.55            # 5.2: [m] measured minimum depth
  camera_max_range: 3.5             # 5.2: [m]
  camera_rate: 5.0                  # 6.1: [Hz] cameras throttled to 5 fps

high_level:
  method: exact                     # DESIGN 10: subset DP, the optimum of Eq. 5.29 (beyond
                                    # the thesis); greedy (listing 6.17) or branch_and_bound
                                    # (6.6.2, listing 6.18) are the thesis' methods
  exact_max_rooms: 20               # (choice): more rooms to search -> greedy (20: seconds)
  branch_and_bound_max_rooms: 10    # (choice): more rooms -> greedy (B&B is exponential)
  max_task_aborts: 2                # 6.6.2 (choice): ABORTED results before a task is given up
  search_passes: 2                  # beyond the thesis: times every room is searched before the
                                    # search ends not found; a pass starts from the maps' object
                                    # probabilities, misses included (1: the thesis)
  wait_timeout: 30.0                # (choice): [s] sim and wall time to wait for the mapping service
                                    # (and for one answer of it) and the low-level planner's
                                    # action server; a server silent this long in a task is lost

low_level:
  doorway_goal_distance: 0.5        # 6.7.1: [m] goals before / behind the doorway
  peek_angle_deg: 90.0              # 6.7.2: [deg] turn -90, +90, back
  peek_angular_velocity: 0.3        # 6.7.2 (choice, "low"): [rad/s]
  high_confidence: 0.9              # 6.4.3: single-image object found
  stuck_timeout: 20.0               # 6.7.3 (choice): [s] no motion -> new goal
  border_penalty: 0.5               # 6.7.3 (choice): [m] added near the accessible border
  frontier_goal_distance: 0.3       # 6.7.3 (choice): [m] goal cells kept off frontiers
  clearance: 0.05                   # 6.7.3 (choice): [m] robot radius + this = accessibility kernel
  min_frontier_cells: 5             # 6.7.3 (choice): smaller frontier clusters are noise
  failed_goal_radius: 0.5           # 6.7.3 (choice): [m] goals near a failed one are skipped
  goal_change_distance: 0.5         # 6.7.1, 6.7.3 (choice): [m] a goal moved this far is re-sent
  doorway_shift_step: 0.1           # 6.7.1 (choice): [m] side shift of a blocked doorway goal
  doorway_max_shift: 0.4            # 6.7.1 (choice): [m] largest side shift
  doorway_match_distance: 0.5       # 6.7.1 (choice): [m] task pose -> tracked doorway id
  door_block_half_width: 0.6        # 5.7.3 (choice): [m] virtual obstacle across doorways
  move_retries: 1                   # 6.7 (choice): shifted retries after a move_base abort
  wait_timeout: 10.0                # 6.7 (choice): [s] sim and wall time to wait for map, pose, service
  control_rate: 10.0                # 6.7 (choice): [Hz] task loop (peek commands, checks)

search:
  sectors: 8                        # 6.7.4 (choice): orientation sectors of the view poses
  seen_range: 2.2                   # 6.7.4: [m] seen-map update range
  update_count_threshold: 20        # 6.7.4: listing 6.23, cells updated this often are done
  exhaustion: miss_probability      # beyond the thesis (choice): updates (listing 6.23) or miss_probability
  exhausted_miss_probability: 0.02  # beyond the thesis (choice): searched once prod(1 - r w) <= this
  direction_miss: 0.1               # beyond the thesis (choice): misses from one of the sectors take a voxel no lower
  service_every: 5                  # 6.7.4: ObjectProbabilityMap every fifth pose
  border_seen_threshold: 2          # 5.7.4 (choice): border counter limit, Eq. 5.35
  v_b: 1.0e-4                       # 5.7.4 (choice): coverage weight V_B, Eq. 5.35 (docs/parameters.md)
  omega: 0.4                        # 5.7.4 (choice): [rad/s] average rotation, Eq. 5.32
  v: 0.2                            # 5.7.4 (choice): [m/s] average translation, Eq. 5.32
  t_const: 3.0                      # 5.7.4 (choice): [s] constant of Eq. 5.32
  visibility_sigma_deg: 45.0        # 5.7.4 (choice): Eq. 5.34 (lost), see docs/parameters.md
  found_threshold: 0.5              # 5.7.4 (choice): multi-image object-found probability
  found_min_detection: 0.2          # beyond the thesis (choice): the find needs one image with the class at this or more (not a similar class' share)
  sample_spacing: 0.25              # 5.7.4 (choice): [m] x/y spacing of sample view poses
  kernel_full_range: 1.5            # 5.7.4 (choice): [m] fig. 5.19, P(det) 1 up to here
  kernel_edge_deg: 10.0             # 5.7.4 (choice): [deg] fig. 5.19, P(det) falls to 0 at the FOV edge
  border_dilation: 0.15             # 6.7.4 (choice): [m] dilation of the accessible map, fig. 6.13
  uniform_probability: 0.01         # 7.3.1 (choice): uninformed baseline, P on occupied cells
  occlusion: true                   # beyond the thesis (choice): line of sight over seen surfaces in P(vis)
  occlusion_transmission: 0.5       # beyond the thesis (choice): share of a view let through per hiding line sample
  residual_p_min: 0.0               # beyond the thesis (choice): poses with P(o|p) >= this go on after B ends (0: off)
  confirm_probability: 0.15         # beyond the thesis (choice): a voxel this likely after an image stops the search for a second look (0: off)
  confirm_cover: 0.3                # beyond the thesis (choice): [m] a look covers the voxels this near its target horizontally, at every height
  confirm_images: 5                 # beyond the thesis (choice): images of the second look
  confirm_step_deg: 9.0             # beyond the thesis (choice): [deg] turn between them (over the 6.4 gate's 0.1 rad)
  confirm_approach: true            # beyond the thesis (choice): from beyond the class' full detection range, drive within it first
  confirm_approach_timeout: 30.0    # beyond the thesis (choice): [s] the drive gives up after this
  confirm_turn_rate: 0.4            # beyond the thesis (choice): [rad/s] (under the 6.4 gate's 0.5 rad/s)
  view_turn_rate: 0.15              # beyond the thesis (choice): [rad/s] turn on at a reached view pose until its image came (0: stand)
