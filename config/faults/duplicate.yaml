# Every scan and every odometry message delivered twice for 10 s.
name: duplicate
description: duplicated scans and odometry for 10 s
faults:
  - kind: duplicate
    topic: scan
    start: 60.0
    duration: 10.0
    copies: 1
  - kind: duplicate
    topic: odom
    start: 60.0
    duration: 10.0
    copies: 1
