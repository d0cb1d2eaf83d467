# The door camera sending clouds with no points (width = height = 0) for 5 s.
name: empty_cloud
description: empty door camera clouds for 5 s
faults:
  - kind: empty
    topic: door_cloud
    start: 60.0
    duration: 5.0
