"""ROS-free cores of the low-level planner (thesis 5.7, 6.7), one concept a module.

``accessibility`` (free / occupied / unknown images, Fig. 6.11, doorway blocking),
``frontiers`` (frontier cells and exploration goals, Fig. 5.16, 6.12), ``doorway`` (move
through doorway goals and their Eq. 5.16 re-expression, Fig. 5.15, 6.10), ``peek`` (the
turn of 6.7.2), ``search_maps`` (border and direction maps, Fig. 5.18, 5.20, 6.13),
``detection_kernel`` (Fig. 5.19), ``visibility`` (Eq. 5.34, lost: our choice),
``view_value`` (Eq. 5.31-5.33, 5.35, termination), ``seen_maps`` (seen and previous-pose
maps per sector, Fig. 5.21), ``next_best_view`` (sample poses and the best one),
``search_object_map`` (the search task's own 3D update counts and object map, 6.7.4),
``probability_2d`` (listing 6.23 and the uninformed baseline's uniform map, 7.3.1),
``object_found`` (single- and multi-image decisions).
"""
