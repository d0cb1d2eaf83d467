# A depth camera whose points go to +inf: x, y, z of the first 40 rows (6400 points of
# the 160 x 120 cloud) +inf in every other frame for 10 s.
name: inf_cloud
description: +inf burst in the main camera cloud, every other frame for 10 s
faults:
  - kind: nan_burst
    topic: main_cloud
    start: 60.0
    duration: 10.0
    value: inf
    first: 0
    last: 6399
    fields: [x, y, z]
    every: 2
