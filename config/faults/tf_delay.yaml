# tf odom -> base_footprint arriving 0.5 s late for 10 s (order kept; the lag fades
# out after the window).
name: tf_delay
description: odom -> base_footprint delayed 0.5 s for 10 s
faults:
  - kind: delay
    topic: tf
    start: 60.0
    duration: 10.0
    delay: 0.5
    child_frames: [base_footprint]
