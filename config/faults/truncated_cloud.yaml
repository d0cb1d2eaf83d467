# Main camera clouds whose data stops after 10001 bytes (the header still says
# 160 x 120 points of 16 bytes), every frame for 5 s; images truncated to half.
name: truncated_cloud
description: truncated main camera clouds and images for 5 s
faults:
  - kind: truncate
    topic: main_cloud
    start: 60.0
    duration: 5.0
    count: 10001
  - kind: truncate
    topic: main_image
    start: 60.0
    duration: 5.0
    fraction: 0.5
