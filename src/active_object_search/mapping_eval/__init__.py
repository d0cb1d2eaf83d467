"""Benchmark of the semantic room maps (issue 11): a recorder that drives the simulated
robot through a world and writes the bag the C++ ``mapping_offline`` runner reads, and a
ROS-free scorer of the directory that runner writes (docs/mapping_benchmark.md)."""
