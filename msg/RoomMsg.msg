# One room (node) of the topological map (thesis 5.5.7, listing 6.11). Every doorway found
# creates at once an unvisited room behind it (visited = false): such a room carries the
# optimistic attributes of 5.5.7 (docs/hybrid_map.md) so the planner can plan into it.
int16 id                            # room id, index into TopologicalMap.rooms
float32 object_probability          # P_r(o) of the requested object, Eq. 5.21
int16[] doorways                    # indexes into TopologicalMap.doorways of its doorways
float32[] to_doorway_times          # [s] from the room centre (centre of mass of free
                                    # cells) to each doorway of `doorways`, same order
float32 search_time                 # T_r [s], Eq. 5.22
float32 expected_search_time        # E_r(o) [s], Eq. 5.28
bool explored                       # extension: exploration of the room finished
bool visited                        # extension: the robot has been inside the room; false
                                    # for a room only known from a doorway into it
int16 dominant_room_type            # extension: most likely room type id (-1 if unknown)
float32[] room_type_probabilities   # extension: P_avg(R) of the room, Eq. 5.10 (60 values,
                                    # empty when no cell was seen by the camera)
