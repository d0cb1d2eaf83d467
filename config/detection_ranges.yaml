# How far the object detector finds each class (thesis 7.1.1, package's addition to
# Eq. 5.5 and figure 5.19; docs/parameters.md, "Detection ranges"). Weight w(d) of a
# detection-free sample at distance d [m] from the camera: 1 up to `near`, falling
# linearly to 0 at `far`, 0 beyond. The mapping node scales the negative evidence of
# Eq. 5.5 by w (a miss where the class cannot be seen says nothing), the low-level
# planner's detection kernel (fig. 5.19) is cut to the same range. Positive detections
# always count. The thesis has one model for every class; 7.1.1 reports that small
# cutlery was "only detected when the robot was right in front", remotes and mice "even
# from some distance". Classes not listed take `default`: the camera's range (5.2), i.e.
# the thesis' behaviour. On a real robot measure them with `vision_benchmark`; in the
# simulator they are the simulated detector's distance curve (config/sim_detector.yaml).
# Names: data/coco_classes.txt (official or darknet name). Loaded by
# active_object_search.core.detection_range and by mapping_node (~detection_ranges).
detection_ranges:
  default: {near: 3.5, far: 3.5}
  spoon: {near: 1.0, far: 1.6}
  fork: {near: 1.0, far: 1.6}
  knife: {near: 1.0, far: 1.6}
  cell phone: {near: 1.2, far: 2.5}
  wine glass: {near: 1.0, far: 2.5}
  scissors: {near: 0.8, far: 1.8}
  toothbrush: {near: 0.7, far: 1.5}
  remote: {near: 2.5, far: 4.5}

# Per-image detection rate r of each class at full range weight (w = 1): the probability
# that one image detects an unoccluded object of the class (package's addition, beyond
# the thesis; docs/low_level_planner.md, "When is a surface searched"). The search task
# counts a surface as searched once every image of it so far would have missed the object
# with probability prod (1 - r w) <= search.exhausted_miss_probability (config/planning.yaml).
# On a real robot measure them with `vision_benchmark` (detections per image of an object
# in view); in the simulator they are the simulated detector's p_max
# (config/sim_detector.yaml). Classes not listed take `default`; without this section
# every rate is 1. Not read by mapping_node.
detection_rates:
  default: 0.85
  spoon: 0.6
  fork: 0.6
  knife: 0.6
  cell phone: 0.6
  wine glass: 0.5
  scissors: 0.5
  toothbrush: 0.4
  remote: 0.85
  mouse: 0.95

# Motion blur (thesis 6.4 and figure 7.10; package's addition): `rate` [rad/s] is the
# turn rate at which the detector finds nothing; an image taken turning at w detects
# with b(w) = max(0, 1 - |w| / rate) of its rate, and the search task weighs that
# image's misses by b (docs/low_level_planner.md, "When is a surface searched"). The
# vision gate passes images up to 0.5 rad/s (6.4), where b is 0.5 here. On a real robot
# measure it with the detector on a turning robot; in the simulator it is the simulated
# detector's blur_rate (config/sim_detector.yaml). Without this section: no blur. Not
# read by mapping_node.
detection_blur:
  rate: 1.0
