# One doorway (edge) of the topological map (thesis 5.5.6, listing 6.11).
int16 room1                         # room on the side of door1_pose
int16 room2                         # room on the other side, set from the moment the
                                    # doorway is found (an unvisited room until entered)
geometry_msgs/Pose door1_pose       # doorway pose in room 1's map frame, facing out of room 1
geometry_msgs/Pose door2_pose       # doorway pose in room 2's map frame, facing out of
                                    # room 2 (while room 2 is unvisited its frame coincides
                                    # with room 1's: door1_pose turned by 180 deg)
float32[] traverse_times            # [s] to every doorway of TopologicalMap.doorways
                                    # (index-aligned); -1 where not in a shared room
