"""The ``cnn`` vision backend: YOLOv3 from a darknet cfg + weights and a Places CNN from a
torch checkpoint + category list (thesis 6.4.1, 6.4.2). No weights ship with the package:
see docs/perception.md, "Using real CNN weights"."""
from __future__ import annotations

import dataclasses
import os
from typing import List, Tuple

import numpy as np
import torch
import torch.nn.functional as F

from active_object_search.core import vocab
from active_object_search.core.params import param
from active_object_search.perception.backend import Frame, VisionBackend
from active_object_search.perception.cnn.darknet import Darknet, load_weights, parse_cfg
from active_object_search.perception.cnn.places import (PlacesClassifier,
                                                        PlacesPreprocess,
                                                        room_type_indices)
from active_object_search.perception.cnn.yolo import detections_from_heads
from active_object_search.perception.vision_postprocess import BackendOutput


@dataclasses.dataclass(frozen=True)
class CnnOptions:
    yolo_cfg: str = param("", section="6.4.2", doc="darknet yolov3.cfg")
    yolo_weights: str = param("", section="6.4.2", doc="darknet yolov3.weights")
    input_width: int = param(640, "px", lo=32, section="6.4.2")
    input_height: int = param(480, "px", lo=32, section="6.4.2")
    objectness_threshold: float = param(0.005, "", lo=0.0, hi=1.0, section="",
                                        doc="darknet's thresh: candidate boxes need more")
    nms_threshold: float = param(0.45, "", lo=0.0, hi=1.0, section="6.4.2",
                                 doc="IoU above which the less probable box is dropped")
    places_architecture: str = param("resnet18", section="6.4.1",
                                     doc="vgg16 (Places205) or resnet18 (Places365)")
    places_checkpoint: str = param("", section="6.4.1")
    places_categories: str = param("", section="6.4.1",
                                   doc="category list; empty: the package's list for the "
                                       "architecture")
    places_input: int = param(224, "px", lo=16, section="6.4.1")
    places_scale: float = param(255.0, "", lo_open=True, lo=0.0, section="",
                                doc="pixel values divided by this")
    places_mean: List[float] = param([0.485, 0.456, 0.406], section="",
                                     doc="per channel, after scaling")
    places_std: List[float] = param([0.229, 0.224, 0.225], section="")
    places_bgr: bool = param(False, section="", doc="true for Caffe-converted models")
    threads: int = param(0, "", lo=0, section="", doc="torch threads (0: torch default)")


def _need_file(path: str, what: str) -> str:
    if not path:
        raise FileNotFoundError("the cnn backend needs %s; set it in config/perception.yaml"
                                " (see docs/perception.md, 'Using real CNN weights')" % what)
    if not os.path.isfile(path):
        raise FileNotFoundError("%s %r does not exist" % (what, path))
    return path


class YoloDetector:
    """YOLOv3 in torch: image -> (corner boxes in image pixels, (N, C) probabilities)."""

    def __init__(self, cfg: str, weights: str, width: int, height: int,
                 threshold: float, nms_threshold: float):
        self.model = Darknet(parse_cfg(cfg), width, height)
        load_weights(self.model, weights)
        self.threshold = threshold
        self.nms_threshold = nms_threshold

    def detect(self, rgb: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        h, w = rgb.shape[:2]
        x = torch.from_numpy(np.ascontiguousarray(rgb)).float().permute(2, 0, 1)[None]
        x = F.interpolate(x / 255.0, size=(self.model.height, self.model.width),
                          mode="bilinear", align_corners=False)
        with torch.no_grad():
            heads = self.model(x)
        raw = [t[0].numpy() for t in heads]
        return detections_from_heads(raw, [hd.anchors for hd in self.model.heads],
                                     (self.model.width, self.model.height), (w, h),
                                     self.model.heads[0].classes, self.threshold,
                                     self.nms_threshold)


class CnnBackend(VisionBackend):
    name = "cnn"

    def __init__(self, options: CnnOptions):
        if options.threads > 0:
            torch.set_num_threads(options.threads)
        self.yolo = YoloDetector(_need_file(options.yolo_cfg, "a YOLOv3 cfg (yolo_cfg)"),
                                 _need_file(options.yolo_weights,
                                            "YOLOv3 weights (yolo_weights)"),
                                 options.input_width, options.input_height,
                                 options.objectness_threshold, options.nms_threshold)
        n_classes = self.yolo.model.heads[0].classes
        if n_classes != len(vocab.objects().all_classes):
            raise ValueError("the YOLO cfg has %d classes, the package's class list %d"
                             % (n_classes, len(vocab.objects().all_classes)))
        categories = options.places_categories or default_categories(
            options.places_architecture)
        self.places = PlacesClassifier(
            options.places_architecture,
            _need_file(options.places_checkpoint, "a Places checkpoint (places_checkpoint)"),
            _need_file(categories, "a Places category list (places_categories)"),
            PlacesPreprocess(options.places_input, options.places_scale,
                             options.places_mean, options.places_std, options.places_bgr))
        self.room_indices = room_type_indices(self.places.categories,
                                              vocab.room_types().names)

    def process(self, frame: Frame) -> BackendOutput:
        place = self.places.classify(frame.image)          # 6.4: place CNN first
        boxes, probs = self.yolo.detect(frame.image)        # then the object detector
        h, w = frame.image.shape[:2]
        return BackendOutput(boxes, probs, place, self.room_indices, (w, h))


def default_categories(architecture: str) -> str:
    from active_object_search import data_path
    if architecture == "vgg16":
        return data_path("places", "categoryIndex_places205.txt")
    return data_path("places", "categories_places365.txt")
