# Detections whose most likely class has probability > 0.9 (thesis 6.4.3, listing 6.3),
# sent to the low-level planner. The three arrays are parallel.
Header header                       # stamp = image time; frame_id = frame of positions
geometry_msgs/Point[] positions     # object location from the box centre direction and
                                    # the median depth in the box [m]
int16[] object_types                # object id of each detection (0..60)
float32[] confidences               # probability of that class, in (0.9, 1]
