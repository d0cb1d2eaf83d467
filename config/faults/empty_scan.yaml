# A LIDAR driver sending scans without beams for 5 s (angles kept, ranges empty).
name: empty_scan
description: empty scans for 5 s
faults:
  - kind: empty
    topic: scan
    start: 60.0
    duration: 5.0
