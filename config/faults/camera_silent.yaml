# The main camera silent for 10 s: no cloud, no image, no camera_info.
name: camera_silent
description: main camera silent for 10 s
faults:
  - kind: silence
    topic: main_cloud
    start: 60.0
    duration: 10.0
  - kind: silence
    topic: main_image
    start: 60.0
    duration: 10.0
  - kind: silence
    topic: main_info
    start: 60.0
    duration: 10.0
