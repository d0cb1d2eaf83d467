# The simulated vision backend (thesis 7.1.1 behaviour of YOLOv3 and the Places CNN).
# Section 7.1.1 gives the behaviour, not numbers: every number here is this package's
# choice, tuned so that the observations of 7.1.1 hold in the simulator.
sim_detector:
  min_pixels: 3                 # visible pixels (at the 160x120 render) for a candidate
  visibility_exponent: 1.0      # detection rate ~ visible fraction ^ this
  confidence_sigma: 0.25        # "the confidence of the detections was found to vary a lot"
  blur_rate: 1.0                # rad/s at which nothing is detected any more (fig. 7.10)
  confusion: 0.15               # share of probability on a similar class
  duplicate: 0.15               # overlapping second boxes (fig. 5.5)
  false_positives_per_image: 0.15   # "some completely wrong detections" (fig. 7.8 b)
  false_positive_classes: [refrigerator, tv, chair, book, potted plant, bottle, cup]
  false_positive_max_confidence: 0.6
  default: {near: 2.0, far: 4.5, p_max: 0.85, c_max: 0.9, loose_box: 0.05}
  profiles:
    # small cutlery: "only detected when the robot was right in front, and then only
    # sometimes with high confidence" (fig. 7.7 b). The spoon's "right in front" is where
    # a robot stands at a dining table with chairs, ~1 m: the thesis' robot found the
    # spoon on the table in five of six runs, mostly from the first view poses (7.3.2,
    # fig. 7.27); 0.6 / 1.4 m made it unfindable from any pose it can reach in `home`
    # (docs/evaluation.md, runs 13 and 18). Knives and forks, named with spoons in 7.1.1,
    # take the same numbers: with 0.5 / 1.2 m, p_max 0.45 and c_max 0.8 the knives at the
    # back of home's counter (behind bottles, figure 7.21; the nearest camera position is
    # 0.8 m away) gave at most 0.10 per image and a typical confidence of 0.37, never the
    # 0.9 of a high-confidence report, and setting 5 ran 656 views without one detection;
    # the thesis chose "reliable detected objects" for table 7.3 and found the knives
    spoon: {near: 1.0, far: 1.6, p_max: 0.6, c_max: 0.95}
    fork: {near: 1.0, far: 1.6, p_max: 0.6, c_max: 0.95}
    knife: {near: 1.0, far: 1.6, p_max: 0.6, c_max: 0.95}
    # "remotes and especially mouses were detected most of the time with high
    # confidence, even from some distance" (fig. 7.7 a)
    remote: {near: 2.5, far: 4.5, p_max: 0.85, c_max: 0.97}
    mouse: {near: 3.0, far: 5.0, p_max: 0.95, c_max: 0.99}
    # small things in general are harder than large ones (YOLOv3 paper, 7.1.1)
    cell phone: {near: 1.2, far: 2.5, p_max: 0.6, c_max: 0.85}
    wine glass: {near: 1.0, far: 2.5, p_max: 0.5, c_max: 0.8}
    scissors: {near: 0.8, far: 1.8, p_max: 0.5, c_max: 0.8}
    toothbrush: {near: 0.7, far: 1.5, p_max: 0.4, c_max: 0.8}
    # large objects: reliably, but with loose boxes
    bed: {near: 4.0, far: 8.0, p_max: 0.95, c_max: 0.98, loose_box: 0.3}
    couch: {near: 4.0, far: 8.0, p_max: 0.95, c_max: 0.97, loose_box: 0.3}
    dining table: {near: 3.5, far: 7.0, p_max: 0.9, c_max: 0.9, loose_box: 0.35}
    refrigerator: {near: 4.0, far: 8.0, p_max: 0.95, c_max: 0.97, loose_box: 0.25}
    tv: {near: 4.0, far: 8.0, p_max: 0.95, c_max: 0.97, loose_box: 0.2}
    chair: {near: 3.0, far: 6.0, p_max: 0.85, c_max: 0.95, loose_box: 0.3}
    toilet: {near: 3.5, far: 7.0, p_max: 0.9, c_max: 0.97, loose_box: 0.2}
    oven: {near: 3.0, far: 6.0, p_max: 0.85, c_max: 0.9, loose_box: 0.25}
    sink: {near: 3.0, far: 6.0, p_max: 0.8, c_max: 0.9, loose_box: 0.25}
  similar_classes:
    spoon: [fork, knife]
    fork: [spoon, knife]
    knife: [fork, spoon]
    remote: [cell phone]
    cell phone: [remote]
    mouse: [remote]
    cup: [bowl, wine glass]
    bowl: [cup]
    wine glass: [cup, bottle]
    bottle: [vase, wine glass]
    couch: [chair, bed]
  # places
  place_range: 6.0              # surfaces farther than this do not vote [m]
  place_pixel_step: 2           # every 2nd pixel votes
  sharpen: 2.0                  # "the more prominent room type overrules the other" (fig. 7.5)
  own_share: 0.6                # probability kept by the true type ...
  similar_share: 0.3            # ... and spread over its similar types (fig. 7.2)
  noise_concentration: 20.0     # the rest: Dirichlet noise over all 60 types (fig. 7.3)
  similar_room_types:
    kitchen: [kitchenette, restaurant_kitchen]   # fig. 7.2 a: kitchen 0.58 / kitchenette 0.40
    kitchenette: [kitchen]
    office: [home_office]                        # fig. 7.2 b: office 0.56 / home office 0.42
    home_office: [office]
    living_room: [parlor]                        # fig. 7.1 a: living room 0.71 / parlor 0.24
    parlor: [living_room]
    dining_room: [dinette, kitchen]              # fig. 7.5 b
    dinette: [dining_room]
    bedroom: [hotel_room, dorm_room]
    corridor: [lobby]                            # fig. 7.3 b
  wall_distance: 0.9            # a surface this close ...
  wall_view_fraction: 0.6       # ... over this share of the image: "in front of a wall"
  wall_types: {closet: 0.55, corridor: 0.2, shower: 0.1, basement: 0.1}   # fig. 7.4
