"""ROS-free simulator core: world model and loader (``world``), Embree ray-casting scene
(``scene``), sensors (``sensors``), differential drive and odometry (``robot``), the
stepping simulator (``simulator``) and the top-down renderer (``render``)."""
