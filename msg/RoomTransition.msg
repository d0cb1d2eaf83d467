# Published by the mapping node after every map switch (thesis 6.5.2, map switch).
Header header                       # stamp = time of the switch
int16 old_room                      # room left
int16 new_room                      # room entered
int16 doorway                       # index of the passed doorway in the topological map
geometry_msgs/Transform old_to_new  # maps old-room map coordinates into the new room's map
                                    # frame: P_D_new * T_flip * P_D_old^-1 (Eq. 5.16)
