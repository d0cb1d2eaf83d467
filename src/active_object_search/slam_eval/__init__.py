"""Offline evaluation of the SLAM core: CARMEN log reader, fill-in of unprocessed scans,
Kümmerle et al. 2009 relation metric, map/trajectory plotting (ROS-free)."""
