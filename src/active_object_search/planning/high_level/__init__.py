"""ROS-free core of the high-level planner (thesis 5.6, 6.6), one concept a module.

``topological_map`` (the service response as plain data), ``movement`` (the movement
matrix M and its doorway paths, listing 6.13, scipy.sparse.csgraph), ``expected_time``
(Eq. 5.30), ``problem`` (the ordering problem and a plan), ``greedy`` (listing 6.17),
``branch_and_bound`` (listing 6.18), ``exact`` (dynamic programming over subsets, beyond
the thesis), ``planner`` (method choice and fallback), ``tasks`` (listing 6.14, figure
5.14, listing 6.19), ``state`` (listing 6.15 and the result handling of 6.6.2),
``session`` (one search as a sequence of tasks), ``instances`` (random instances for
tests and the benchmark).
"""
