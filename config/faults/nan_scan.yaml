# A LIDAR that returns NaN: beams 200..466 (the front third) NaN in every scan for 10 s.
# Expected (docs/reliability.md): scan_filter ignores the NaN beams (or sets them to
# range_max every fifth scan), scan_costmap and door_detection skip them; no drop.
name: nan_scan
description: NaN burst in the front third of the scan for 10 s
faults:
  - kind: nan_burst
    topic: scan
    start: 60.0
    duration: 10.0
    value: nan
    first: 200
    last: 466
