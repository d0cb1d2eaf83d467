# tf odom -> base_footprint missing for 5 s (other transforms on /tf pass).
name: tf_drop
description: odom -> base_footprint missing for 5 s
faults:
  - kind: silence
    topic: tf
    start: 60.0
    duration: 5.0
    child_frames: [base_footprint]
