# One depth sample of an image, carrying the object-class probabilities of the detections
# that overlap its pixel (thesis 5.4.1, listing 6.2).
geometry_msgs/Point position  # 3D point of the sample [m], in VisionResult.header.frame_id
float32[] probabilities       # one per used object class, indexed by object id (61 values,
                              # data/coco_classes.txt rows flagged 1, in file order); each
                              # the maximum over all boxes overlapping the pixel, in [0, 1]
