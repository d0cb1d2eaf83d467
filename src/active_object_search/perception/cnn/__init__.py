"""CNN backend pieces in torch: the darknet .cfg/.weights reader (YOLOv3 Darknet-53),
YOLO box decoding and NMS (thesis 6.4.2), and the Places classifiers (6.4.1)."""
