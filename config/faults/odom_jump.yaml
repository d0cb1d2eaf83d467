# Odometry jumps 0.3 m forward, 0.1 m left and 10 deg at 60 s and stays jumped (a
# wheel slip): /odom and tf odom -> base_footprint alike.
name: odom_jump
description: odometry jump (0.3 m, 0.1 m, 10 deg) at 60 s for the rest of the run
faults:
  - kind: odom_jump
    start: 60.0
    dx: 0.3
    dy: 0.1
    dyaw_deg: 10.0
