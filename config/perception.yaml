# Parameters of the perception nodes (thesis 5.4, 6.2-6.4). Each value names the thesis
# section that gives it, or says "package's choice" where the thesis is silent.
# Loaded by the nodes (section per node); a private rosparam of the same name overrides.

scan_filter:
  trim_deg_each_side: 10.0      # 6.2 / fig. 6.2: robot parts seen at both ends (value: package's choice)
  max_range_every_nth: 5        # 6.2: invalid readings of every fifth scan -> maximum range

scan_costmap:
  floor_margin: 0.05            # 6.2: points at or below are floor [m] (value: package's choice)
  robot_height: 1.1             # 5.2: nothing above the robot can be hit [m]
  point_radius: 0.025           # package's choice: a projected point is a disc of this radius [m]
  grid_cell: 0.05               # package's choice: projected points thinned to one per cell [m]
  trim_deg_each_side: 10.0      # 6.2: same cut as scan_filter [deg]

door_detection:
  band_low: 1.95                # 6.3: the 2 m band [m]
  band_high: 2.05               # 6.3
  resolution: 0.02              # listing 6.1 "resolution"; value: package's choice [m/px]
  half_extent: 3.0              # package's choice: images cover +-3 m around the robot
  closing_px: 5                 # 6.3 closing (kernel: package's choice) [px]
  opening_px: 3                 # 6.3 opening (kernel: package's choice) [px]
  min_depth: 0.05               # 6.3: ruled out if d < 0.05 m
  max_depth: 0.5                # 6.3: ... or d > 0.5 m
  min_width: 0.6                # 6.3: ... or w < 0.6 m
  max_width: 2.0                # package's choice (thesis has no upper bound) [m]
  max_red_points: 5             # 6.3: fewer than 5 laser points in the red areas
  min_green_points: 30          # 6.3: more than 30 in the green area
  red_side_margin: 0.05         # fig. 6.4 red area geometry: package's choice [m]
  red_length: 0.5               # fig. 6.4: reaches 0.5 m in front of/behind the lintel (choice)
  green_gap: 0.05               # fig. 6.4 green areas start 5 cm beside the gap (choice)
  green_length: 0.6             # fig. 6.4 green areas are 0.6 m long (choice)
  green_tolerance: 0.15         # fig. 6.4 green areas reach 15 cm off the wall faces (choice)
  reject_clipped: true          # package's choice: skip lintels that run out of the camera's view
  # laser_jambs and split_bends are on (issue 20): door_benchmark finds every doorway of
  # home, institute and lab and 308/312 in 30 imported homes (off: 283/312; 25 of the misses
  # wider than the camera's view), max error 0.060 m. They were off from b7fa4e2: the whole
  # search in `home` (setting 7, run 33, with d469196 before both gap checks) mapped false
  # doorways 0.56 m past a jamb; not rerun since (docs/perception.md)
  laser_jambs: true             # package's choice: a lintel clipped only at its ends takes them from the laser's jambs
  clip_end_margin: 0.25         # package's choice: border points this close to an end clip only the end [m]
  split_bends: true             # package's choice: an L-shaped blob is split into one rectangle per wall direction
  jamb_points: 3                # package's choice: wall points within 0.1 m beyond a jamb

door_gate:                      # 6.3: "runs only when the robot has moved considerably"
  min_translation: 0.1          # package's choice [m]
  min_rotation: 0.15            # package's choice [rad]
  max_angular_velocity: 100.0   # no blur limit for the door camera (6.3 names none) [rad/s]
  velocity_window: 0.2          # package's choice [s]

vision_gate:
  min_translation: 0.3          # 6.4: at least 0.3 m ...
  min_rotation: 0.1             # 6.4: ... or 0.1 rad since the last processed image
  max_angular_velocity: 0.5     # 6.4: no image while turning faster than 0.5 rad/s
  velocity_window: 0.2          # package's choice: turn rate measured over 0.2 s of odometry [s]

postprocess:
  samples: 1000                 # 5.4.1 "a sufficient number" of samples: package's choice
  min_probability: 1.0e-5       # 6.4.3: detections with no class above 1e-5 are dropped
  high_confidence: 0.9          # 6.4.3: HighConfidenceObjects above 0.9
  min_box_depth_points: 5       # package's choice: valid depth pixels needed for the median

cnn:
  # No weights ship with the package: put yours anywhere and point these at them
  # (docs/perception.md, "Using real CNN weights").
  yolo_cfg: ""                  # 6.4.2: darknet yolov3.cfg
  yolo_weights: ""              # 6.4.2: darknet yolov3.weights (COCO, 80 classes)
  input_width: 640              # 6.4.2: input changed to the camera's 640x480
  input_height: 480
  objectness_threshold: 0.005   # package's choice (darknet's thresh; thesis keeps >1e-5 classes)
  nms_threshold: 0.45           # 6.4.2 NMS overlap threshold (darknet example's value)
  places_architecture: resnet18 # 6.4.1 used vgg16 (Places205); resnet18 = public Places365
  places_checkpoint: ""         # torch checkpoint (state_dict or {"state_dict": ...})
  places_categories: ""         # empty: data/places/ list of the architecture
  places_input: 224             # 6.4.1: VGG16/ResNet input side [px]
  places_scale: 255.0           # Places365 torch models: pixels / 255 then ImageNet mean/std
  places_mean: [0.485, 0.456, 0.406]
  places_std: [0.229, 0.224, 0.225]
  places_bgr: false             # true for Caffe-converted VGG16 (BGR, scale 1, mean 105/114/116)
  threads: 0                    # torch threads; 0 = torch's default
