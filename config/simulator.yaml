# Parameters of the simulator (nodes/simulator.py, src/active_object_search/sim/options.py,
# docs/simulator.md). Each value names its thesis section, or "choice" where this package
# chose it. Any key can be overridden by the node's private parameters of the same path,
# e.g. _lidar/range_noise:=0.0 or <rosparam param="drive">{max_linear: 0.5}</rosparam>.
simulator:
  physics_rate: 100.0            # Hz, integration step of the drive and collision check (choice)
  odom_rate: 50.0                # Hz, /odom and tf odom->base_footprint (Kobuki driver: 50 Hz)
  ground_truth_rate: 10.0        # Hz, /sim/robot_pose (choice)
  map_resolution: 0.05           # m, cell size of the ground-truth /map (gmapping default delta)
  ceiling: true                  # a ceiling at wall height closes the rooms for the door camera (choice)
  seed: 0                        # seed of the one random generator (choice)
  lidar:                         # Hokuyo URG-04LX (thesis 5.2)
    angle_min_deg: -120.0        # 5.2
    angle_max_deg: 120.0         # 5.2
    increment_deg: 0.36          # 5.2 (667 beams, centred in the range)
    range_min: 0.02              # m, 5.2
    range_max: 4.0               # m, 5.2
    rate: 10.0                   # Hz, 5.2
    range_noise: 0.01            # m, 1 sigma, the +-10 mm accuracy of 5.2
    no_return_value: 0.0         # m, what hokuyo_node reports for a beam without return (choice: driver behaviour)
    mount_xyz: [0.0, 0.0, 0.15]  # m from base_footprint, 5.2 (about 15 cm)
  main_camera:                   # ASUS Xtion PRO LIVE, depth-registered (thesis 5.2)
    width: 160                   # px, reduced from 640 (choice: simulation cost)
    height: 120                  # px, reduced from 480 (choice)
    hfov_deg: 58.0               # 5.2
    vfov_deg: 45.0               # 5.2
    range_min: 0.55              # m, measured minimum of 5.2
    range_max: 3.5               # m, 5.2
    rate: 5.0                    # Hz, frame rate as reduced in 6.1
    depth_noise: 0.0015          # 1/m, sigma = k z^2 (choice, structured-light sensor)
    mount_xyz: [0.05, 0.0, 1.0]  # m, "about 1 m" (5.2)
    pitch_down_deg: 7.5          # deg, gives the visible band -30..+15 deg of 5.2
  door_camera:                   # the upward-looking Xtion (thesis 5.2, 5.4.3)
    width: 80                    # px (choice)
    height: 60                   # px (choice)
    hfov_deg: 58.0               # 5.2
    vfov_deg: 45.0               # 5.2
    range_min: 0.55              # m, 5.2
    range_max: 3.5               # m, 5.2
    rate: 5.0                    # Hz, 6.1
    depth_noise: 0.0015          # 1/m (choice)
    mount_xyz: [-0.05, 0.0, 0.45] # m (choice: Turtlebot 2 top plate, 0.42 m: wide at 2 m)
    pitch_down_deg: -90.0        # deg, looking straight up (5.2)
  drive:                         # Kobuki base (thesis 5.2)
    max_linear: 0.7              # m/s, 5.2
    max_angular_deg: 180.0       # deg/s, 5.2
    max_linear_accel: 1.0        # m/s^2 (choice, Kobuki smoother order of magnitude)
    max_angular_accel_deg: 360.0 # deg/s^2 (choice)
    cmd_timeout: 0.6             # s, stop without fresh /cmd_vel (Kobuki driver's 0.6 s)
    robot_radius: 0.177          # m, Kobuki footprint (354 mm diameter)
    robot_height: 1.1            # m, top of the camera mast (choice, figure 5.4)
    collision_resolution: 0.02   # m, grid of the collision distance field (choice)
  odometry_noise:                # drift, variance per unit motion (choice; gyro-aided yaw)
    alpha1: 0.001                # rad^2 per rad of rotation, on rotation
    alpha2: 0.0002               # rad^2 per m of translation, on rotation
    alpha3: 0.0004               # m^2 per m of translation, on translation
    alpha4: 0.0001               # m^2 per rad of rotation, on translation
