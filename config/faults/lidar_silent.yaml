# The LIDAR silent for 10 s (no /scan at all).
name: lidar_silent
description: no scans for 10 s
faults:
  - kind: silence
    topic: scan
    start: 60.0
    duration: 10.0
