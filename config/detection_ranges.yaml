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
  fork: {near: 0.5, far: 1.2}
  knife: {near: 0.5, far: 1.2}
  cell phone: {near: 1.2, far: 2.5}
  wine glass: {near: 1.0, far: 2.5}
  scissors: {near: 0.8, far: 1.8}
  toothbrush: {near: 0.7, far: 1.5}
  remote: {near: 2.5, far: 4.5}
