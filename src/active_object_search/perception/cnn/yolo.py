"""YOLOv3 output decoding and non-maximum suppression (thesis 6.4.2, darknet's
``get_yolo_detections`` and ``do_nms_sort``).

For a [yolo] output of shape (A (5 + C), H, W), anchor a at grid cell (row i, column j):

    x = (j + sigmoid(t_x)) / W          y = (i + sigmoid(t_y)) / H
    w = exp(t_w) anchor_w / net_w       h = exp(t_h) anchor_h / net_h
    objectness = sigmoid(t_o)           p_c = objectness sigmoid(t_c)

(x, y, w, h) are fractions of the image (the image is resized to the network input, no
letterbox). Candidates need objectness above the threshold; class probabilities at or
below it are set to 0, as darknet does. NMS then runs per class in decreasing order of
probability: a box whose overlap (IoU) with an already kept box exceeds the threshold gets
probability 0 for that class.
"""
from __future__ import annotations

from typing import List, Sequence, Tuple

import numpy as np


def sigmoid(x: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.tanh(0.5 * x))   # overflow-free logistic


def decode_yolo(raw: np.ndarray, anchors: np.ndarray, net_size: Tuple[int, int],
                classes: int, threshold: float) -> Tuple[np.ndarray, np.ndarray]:
    """One [yolo] layer's raw output (A (5 + C), H, W) -> (boxes (N, 4) as centre x,
    centre y, width, height in image fractions, class probabilities (N, C))."""
    a = len(anchors)
    raw = np.asarray(raw, dtype=np.float64)
    if raw.ndim != 3 or raw.shape[0] != a * (5 + classes):
        raise ValueError("expected a (%d, H, W) yolo output, got %s"
                         % (a * (5 + classes), raw.shape))
    _, h, w = raw.shape
    t = raw.reshape(a, 5 + classes, h, w)
    rows, cols = np.meshgrid(np.arange(h), np.arange(w), indexing="ij")
    net_w, net_h = net_size
    x = (cols[None] + sigmoid(t[:, 0])) / w
    y = (rows[None] + sigmoid(t[:, 1])) / h
    bw = np.exp(np.clip(t[:, 2], -50, 50)) * anchors[:, 0, None, None] / net_w
    bh = np.exp(np.clip(t[:, 3], -50, 50)) * anchors[:, 1, None, None] / net_h
    obj = sigmoid(t[:, 4])
    probs = obj[:, None] * sigmoid(t[:, 5:])
    keep = obj > threshold
    boxes = np.stack([x[keep], y[keep], bw[keep], bh[keep]], axis=1)
    p = np.moveaxis(probs, 1, -1)[keep]
    p[p <= threshold] = 0.0
    return boxes, p


def to_corners(boxes_xywh: np.ndarray, image_size: Tuple[int, int]) -> np.ndarray:
    """(centre x, centre y, w, h) fractions -> (x1, y1, x2, y2) image pixels."""
    b = np.asarray(boxes_xywh, dtype=np.float64).reshape(-1, 4)
    w, h = image_size
    return np.stack([(b[:, 0] - b[:, 2] / 2) * w, (b[:, 1] - b[:, 3] / 2) * h,
                     (b[:, 0] + b[:, 2] / 2) * w, (b[:, 1] + b[:, 3] / 2) * h], axis=1)


def iou_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Intersection over union of every corner box in ``a`` with every one in ``b``."""
    a = np.asarray(a, dtype=np.float64).reshape(-1, 4)
    b = np.asarray(b, dtype=np.float64).reshape(-1, 4)
    iw = np.clip(np.minimum(a[:, None, 2], b[None, :, 2])
                 - np.maximum(a[:, None, 0], b[None, :, 0]), 0, None)
    ih = np.clip(np.minimum(a[:, None, 3], b[None, :, 3])
                 - np.maximum(a[:, None, 1], b[None, :, 1]), 0, None)
    inter = iw * ih
    area_a = (a[:, 2] - a[:, 0]) * (a[:, 3] - a[:, 1])
    area_b = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    union = area_a[:, None] + area_b[None, :] - inter
    return np.where(union > 0, inter / np.where(union > 0, union, 1.0), 0.0)


def nms_per_class(boxes: np.ndarray, probabilities: np.ndarray,
                  threshold: float) -> np.ndarray:
    """Darknet's do_nms_sort: a copy of ``probabilities`` where, per class, every box
    overlapping a more probable kept box by IoU > threshold has that class zeroed.

    Greedy per class; each kept box is compared with the remaining candidates only, so
    memory stays linear in the number of boxes."""
    p = np.array(probabilities, dtype=np.float64, copy=True)
    b = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    if len(b) == 0:
        return p
    for c in np.nonzero((p > 0).any(axis=0))[0]:     # loop over classes present
        order = np.argsort(-p[:, c], kind="stable")
        order = order[p[order, c] > 0]
        while order.size > 1:                        # loop over kept boxes
            rest = order[1:]
            overlap = iou_matrix(b[order[0]], b[rest])[0] > threshold
            p[rest[overlap], c] = 0.0
            order = rest[~overlap]
    return p


def detections_from_heads(raw_heads: Sequence[np.ndarray], anchors: Sequence[np.ndarray],
                          net_size: Tuple[int, int], image_size: Tuple[int, int],
                          classes: int, threshold: float, nms_threshold: float
                          ) -> Tuple[np.ndarray, np.ndarray]:
    """All [yolo] layers -> corner boxes in image pixels and per-class probabilities
    after NMS; boxes left with no class above 0 are dropped."""
    boxes: List[np.ndarray] = []
    probs: List[np.ndarray] = []
    for raw, anc in zip(raw_heads, anchors):
        b, p = decode_yolo(raw, anc, net_size, classes, threshold)
        boxes.append(b)
        probs.append(p)
    b = to_corners(np.concatenate(boxes), image_size) if boxes else np.zeros((0, 4))
    p = np.concatenate(probs) if probs else np.zeros((0, classes))
    p = nms_per_class(b, p, nms_threshold)
    keep = (p > 0).any(axis=1)
    return b[keep], p[keep]
