# Scans with 10 beams more than their angles promise (range 1.0 m), and door camera
# clouds declaring 4 points per row more than their data holds, for 5 s.
name: wrong_size_scan
description: scans and door clouds whose sizes do not fit their data, 5 s
faults:
  - kind: wrong_size
    topic: scan
    start: 60.0
    duration: 5.0
    delta: 10
    fill: 1.0
  - kind: wrong_size
    topic: door_cloud
    start: 60.0
    duration: 5.0
    delta: 4
