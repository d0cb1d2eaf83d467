# Mapping parameters (thesis 5.5, 6.5). "(choice)" marks a value the thesis does not
# give (it says "found in tests" or is silent): docs/parameters.md explains each choice.
# Loaded by active_object_search.core.options.load_mapping(); the C++ mapping node reads
# the same keys from its private namespace.
mapping:
  particles: 30                     # 4.3 (choice): RBPF particles, slam_gmapping's default
  resolution_2d: 0.05               # 5.5 (choice): [m] 2D navigation / room-type map cells
  resolution_3d: 0.1                # 5.5.2 (choice): [m] OctoMap and Object-Map voxels
  occupancy_threshold: 0.5          # 5.5.1 (choice): OctoMap nodes above it are projected down
  ground_margin: 0.05               # 6.5.2 (choice): [m] points below are ground (clear only)
  object_prior: 0.01                # 5.5.2 (choice): P(O_c^o | occ_c), Eq. 5.3 prior
  v_hit: 0.7                        # 5.5.2 (choice): Eq. 5.5 weight of a detection
  v_miss: 0.005                     # 5.5.2 (choice): Eq. 5.5 false-negative term
  v_eq: 0.4                         # 5.5.3 (choice): diagonal V_eq of P(R_c | R_I), Eq. 5.9 (docs/knowledge_base.md)
  room_type_view_range: 3.5         # 5.5.3 (choice): [m] cells in the view cone up to this range
  gaussian_sigma: 0.5               # 5.5.5 (choice): [m] kernel G of Eq. 5.11
  n_v: 40.0                         # 5.5.5 (choice): cells seen in a dataset image, Eq. 5.12 (docs/parameters.md)
  min_probability_factor: 0.5       # 5.5.5: floor = half the room-type based probability
  doorway_association_distance: 0.5 # 5.5.4 (choice): [m] farther detections are new doorways
  doorway_average_window: 10        # 6.5.2 (choice): poses in the running average
  doorway_block_half_width: 0.6     # 6.5.2 (choice): [m] virtual wall across a doorway
  room_occupied_margin: 0.7         # 5.5.5 (choice): [m] furniture this deep belongs to the room (a counter's back)
  samples_per_image: 1000           # 5.4.1 (choice): depth samples per VisionResult

# The C++ mapping node's own values (mapping_node, mapping_offline; docs/mapping.md):
# keys the Python side does not read. Costs behind the choices are in docs/mapping.md.
mapping_node:
  particles: 10                     # 4.3 (choice, measured): overrides mapping.particles for the node
  cloud_interval: 0.4               # 6.5.2 (choice, measured): [s] clouds closer in time are skipped
  vision_interval: 0.4              # 6.5.2 (choice, measured): [s] vision results closer in time are skipped
  downsample_leaf: 0.1              # 6.5.2 (choice): [m] voxel grid of the cloud downsampling
  max_points: 500                   # 6.5.2 (choice, measured): points per cloud after downsampling
  octomap_prob_miss: 0.45           # 5.5.1 (choice, measured): liboctomap's miss probability (0.4 in
                                    # octomap_server) weakened: grazing rays no longer clear table tops
                                    # (docs/mapping_benchmark.md "Table tops and the miss probability")
  robot_height: 1.1                 # 5.5.1 (choice, figure 5.4): [m] obstacles below are projected down
  cloud_max_range: 3.5              # 5.2: [m] rays cut at the camera range
  room_type_hfov: 1.0122909661567112  # 5.2: [rad] view cone of Eq. 5.9, the camera's 58 deg
  room_type_cap: 0.8                # 7.2.2: saturation of the most likely room type
  room_type_min_room_share: 0.5     # beyond the thesis: an image with less of its depth samples on this side of the room's doorways shows another room; no room-type update (0: every image)
  doorway_orientation_weight: 0.5   # 5.5.4 (choice): [m/rad] angle difference in the association cost
  occ_thresh_2d: 0.25               # 5.5.1: SLAM grid hits/visits above it are obstacles (slam_gmapping)
  map_update_interval: 1.0          # 6.5.2 (choice): [s] between /map publications
  odometry_max_speed: 0.8           # beyond the thesis (choice): [m/s] a step between two scans beyond
                                    # it is an odometry jump, absorbed in map -> odom (the Kobuki's
                                    # 0.7 m/s of thesis 5.2, +14 %; 0: off)
  odometry_max_turn_rate: 3.5       # beyond the thesis (choice): [rad/s] (its 180 deg/s, +11 %)
  odometry_jump_margin: 0.05        # (choice): [m] added to odometry_max_speed x dt
  odometry_jump_angle_margin: 0.05  # (choice): [rad] added to odometry_max_turn_rate x dt

# slam_gmapping parameters of the node's RBPF (as launch/slam.launch sets them for slam_node).
mapping_slam:
  maxRange: 4.0                     # 5.2: URG-04LX range
  maxUrange: 3.9                    # beams at full range only clear space

map_switch:
  beyond_threshold: 0.2             # 6.5.2: [m] robot x in the doorway frame must exceed it
  max_distance: 1.0                 # 6.5.2: [m] and its distance to the doorway stay below

topology:                           # beyond the thesis (docs/hybrid_mapper.md): loops, and
                                    # passes to where the robot once stood
  loop_association_distance: 1.0    # (choice): [m] a new doorway this close to the flipped
                                    # pose of a known doorway into an unvisited room closes a loop
  loop_association_angle: 0.7854    # (choice): [rad] and its heading this close
  known_room_distance: 1.0          # (choice): [m] a pass into an unvisited room this close to a
                                    # visited room's path is no new room (0: the thesis)
  known_room_sight: 3.0             # (choice): [m] a doorway into an unvisited room whose far side
                                    # another visited room's map shows free, in sight of its path
                                    # this close, leads into that room (0: never)

room_attributes:
  n_room: 2000                      # 5.5.7 (choice): cells of an unexplored room, Eq. 5.18
                                    # (2D columns of resolution_3d, the unit of n_v)
  n_min: 200                        # 5.5.7 (choice): minimum unexplored cells, Eq. 5.18
  candidate_share: 0.3              # beyond the thesis: share of a room's columns that can hold an
                                    # object; each column of Eq. 5.18 / 5.20 weighs this in Eq. 5.21
                                    # (unvisited and undiscovered rooms; 1: the thesis)
  candidate_share_measured: true    # a room with n_min explored columns or more uses its own share
  n_adj_corridor: 6.0               # 5.5.7: adjacent rooms of a corridor, Eq. 5.20
  n_adj_other: 1.2                  # 5.5.7: adjacent rooms of any other type, Eq. 5.20
  t_c: 0.5                          # 5.5.7 (choice): [s] search time per occupied cell, Eq. 5.22
                                    # (occupied 2D columns of resolution_3d)
  t_room: 120.0                     # 5.5.7 (choice): [s] search time of an unexplored room
  t_min: 30.0                       # 5.5.7 (choice): [s] minimum for unexplored areas
  time_step: 10.0                   # 5.5.7 (choice): [s] time discretisation of Eq. 5.27
  average_velocity: 0.2             # 5.5.7 (choice): [m/s] for doorway/room movement times
