# Scans delivered in reversed groups of 3 and main camera clouds swapped in pairs
# for 10 s.
name: out_of_order
description: out-of-order scans and clouds for 10 s
faults:
  - kind: reorder
    topic: scan
    start: 60.0
    duration: 10.0
    group: 3
  - kind: reorder
    topic: main_cloud
    start: 60.0
    duration: 10.0
    group: 2
