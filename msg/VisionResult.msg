# Result of one processed main-camera image (thesis 6.4, listing 6.2), sent to the mapping
# node and the low-level planner.
Header header                       # stamp = image acquisition time; frame_id = frame of
                                    # the sample positions (the camera optical frame)
DetectionSample[] samples           # random valid-depth pixels with object probabilities;
                                    # also sent when nothing was detected: all-zero samples
                                    # are the negative evidence of Eq. 5.5 (V_miss)
float32[] room_type_probabilities   # P(room type | image) over the 60 room types
                                    # (data/places205_indoor.txt order), sums to 1
time camera_pose_stamp              # stamp at which the camera pose must be looked up in tf
                                    # (equal to header.stamp for synchronous sensors)
string odom_frame                   # fixed frame the pose lookup uses (normally "odom")
