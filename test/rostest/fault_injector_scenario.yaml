# The tiny scenario of fault_injector.test (fault_injector_check.py works out what
# comes out of it by hand).
name: rostest
description: one fault of each sort the check can see on /scan, /tf and /clock
faults:
  - {kind: kill_node, start: 1.5, node: /mapping_node}          # only announced
  - {kind: nan_burst, topic: scan, start: 2.0, duration: 1.0, first: 3, last: 5}
  - {kind: delay, topic: tf, start: 3.0, duration: 0.5, delay: 0.5,
     child_frames: [base_footprint]}
  - {kind: silence, topic: scan, start: 4.0, duration: 1.0}
  - {kind: reorder, topic: scan, start: 6.0, duration: 0.3, group: 3}
  - {kind: clock_jump, start: 8.0, back: 5.0}
