"""The one post-processing path every vision backend feeds (thesis 5.4.1, 5.4.2, 6.4.3).

A backend returns a :class:`BackendOutput`: boxes in image pixels with a probability per
darknet class (80, YOLOv3 order) and a place-category distribution with the index of each
of the 60 room types in it. This module turns that plus the organized point cloud into:

- room-type probabilities over the 60 indoor types, renormalised (5.4.2, 6.4.3);
- detections restricted to the 61 used classes, dropping those with no class above 1e-5;
- randomly drawn samples of valid depth pixels, each with the maximum probability over
  all boxes that contain it, per class (5.4.1);
- high-confidence objects (best class > 0.9): median depth z in the box, direction from
  the box centre and the camera intrinsics (6.4.3).

Pixel convention: image pixel (row r, column c) covers [c, c+1) x [r, r+1) and has its
centre at (c + 0.5, r + 0.5); boxes are (x1, y1, x2, y2) in the same coordinates. The
cloud is organized (H, W, 3) in the camera's optical frame (z forward), NaN where there is
no depth; when its size differs from the image's, boxes are scaled onto it.
"""
from __future__ import annotations

import dataclasses
from typing import Optional, Sequence, Tuple

import numpy as np

from active_object_search.core.params import param


@dataclasses.dataclass(frozen=True)
class PostprocessOptions:
    samples: int = param(1000, "points", lo=1, section="5.4.1",
                         doc="valid depth pixels drawn per image")
    min_probability: float = param(1e-5, "", lo=0.0, hi=1.0, section="6.4.3",
                                   doc="detections with no class above this are dropped")
    high_confidence: float = param(0.9, "", lo=0.0, hi=1.0, section="6.4.3",
                                   doc="best class above this: a HighConfidenceObject")
    min_box_depth_points: int = param(5, "points", lo=1, section="",
                                      doc="a high-confidence box needs this many valid "
                                          "depth pixels for its median")


@dataclasses.dataclass
class BackendOutput:
    """What a backend returns for one image."""
    boxes: np.ndarray              # (N, 4) float x1, y1, x2, y2 in image pixels
    class_probabilities: np.ndarray  # (N, 80) darknet class order
    place_probabilities: np.ndarray  # (K,) over the backend's place categories
    room_type_indices: np.ndarray  # (60,) index into place_probabilities, -1 if absent
    image_size: Tuple[int, int]    # (width, height) of the image the boxes refer to


@dataclasses.dataclass
class Intrinsics:
    fx: float
    fy: float
    cx: float
    cy: float


@dataclasses.dataclass
class VisionOutput:
    sample_points: np.ndarray          # (S, 3) in the cloud frame
    sample_probabilities: np.ndarray   # (S, 61) float32
    room_type_probabilities: np.ndarray  # (60,) float32, sums to 1
    object_positions: np.ndarray       # (H, 3) high-confidence objects, cloud frame
    object_types: np.ndarray           # (H,) int16 object ids
    object_confidences: np.ndarray     # (H,) float32
    detections: int                    # relevant detections after the 1e-5 filter
    dropped_detections: int            # detections dropped by the filter


def room_type_probabilities(place_probabilities: np.ndarray,
                            room_type_indices: Sequence[int]) -> np.ndarray:
    """Sec. 5.4.2 / 6.4.3: keep the indoor categories, renormalise them to sum 1.

    Room types the classifier does not know (index -1) get 0. When the indoor mass is 0
    the result is uniform (nothing was learnt, and the mapping needs a distribution)."""
    p = np.asarray(place_probabilities, dtype=np.float64).ravel()
    if not np.isfinite(p).all() or (p < 0).any():
        raise ValueError("place probabilities must be finite and non-negative")
    idx = np.asarray(room_type_indices, dtype=np.int64)
    if (idx >= p.size).any():
        raise ValueError("room-type index %d beyond the %d place categories"
                         % (int(idx.max()), p.size))
    known = idx >= 0
    out = np.zeros(idx.shape)
    out[known] = p[idx[known]]            # (p may be empty when every index is -1)
    total = out.sum()
    if total <= 0.0:
        out = known / max(known.sum(), 1)
        return out.astype(np.float32)
    if not np.isfinite(total):              # huge scores whose sum overflows to inf
        out = out / out.max()
        total = out.sum()
    return (out / total).astype(np.float32)


def relevant_detections(boxes: np.ndarray, class_probabilities: np.ndarray,
                        darknet_to_object_id: Sequence[int], min_probability: float
                        ) -> Tuple[np.ndarray, np.ndarray]:
    """Sec. 6.4.3: keep the used classes' columns (object-id order) and the detections
    with at least one of them above ``min_probability``."""
    b = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    p = np.asarray(class_probabilities, dtype=np.float64)
    mapping = np.asarray(darknet_to_object_id, dtype=np.int64)
    if p.ndim != 2 or p.shape[0] != b.shape[0] or p.shape[1] != mapping.size:
        raise ValueError("expected (%d, %d) class probabilities, got %s"
                         % (b.shape[0], mapping.size, p.shape))
    used = np.nonzero(mapping >= 0)[0]
    order = np.argsort(mapping[used])
    cols = used[order]
    q = p[:, cols]
    finite = np.isfinite(q).all(axis=1) & np.isfinite(b).all(axis=1)
    keep = finite & (q > min_probability).any(axis=1)
    return b[keep], q[keep].astype(np.float32)


def sample_valid_pixels(valid: np.ndarray, count: int,
                        rng: np.random.Generator) -> Tuple[np.ndarray, np.ndarray]:
    """Draw up to ``count`` distinct pixels where ``valid`` is True (rows, cols)."""
    flat = np.flatnonzero(np.asarray(valid, dtype=bool))
    if flat.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    pick = rng.choice(flat, size=min(count, flat.size), replace=False)
    return np.unravel_index(np.sort(pick), np.shape(valid))


def scale_boxes(boxes: np.ndarray, image_size: Tuple[int, int],
                cloud_shape: Tuple[int, int]) -> np.ndarray:
    """Boxes from image pixels into cloud pixels (cloud_shape = (H, W)); ValueError for
    an image size that is not positive."""
    if not (image_size[0] > 0 and image_size[1] > 0):
        raise ValueError("backend output for an image of size %r (width, height > 0 "
                         "expected)" % (tuple(image_size),))
    sx = cloud_shape[1] / float(image_size[0])
    sy = cloud_shape[0] / float(image_size[1])
    return np.asarray(boxes, dtype=np.float64) * np.array([sx, sy, sx, sy])


def max_over_boxes(rows: np.ndarray, cols: np.ndarray, boxes: np.ndarray,
                   probabilities: np.ndarray) -> np.ndarray:
    """Sec. 5.4.1: per sample and class, the maximum probability of all boxes that
    contain the sample's pixel centre (0 where no box does)."""
    u = np.asarray(cols, dtype=np.float64) + 0.5
    v = np.asarray(rows, dtype=np.float64) + 0.5
    out = np.zeros((u.size, probabilities.shape[1]), np.float32)
    for box, prob in zip(boxes, probabilities):      # loop over boxes, vectorised over samples
        inside = (u >= box[0]) & (u <= box[2]) & (v >= box[1]) & (v <= box[3])
        out[inside] = np.maximum(out[inside], prob)
    return out


def intrinsics_from_cloud(cloud: np.ndarray) -> Optional[Intrinsics]:
    """Pinhole intrinsics fitted to an organized optical-frame cloud by least squares on
    u = fx X/Z + cx and v = fy Y/Z + cy at the pixel centres; None with < 3 valid points."""
    h, w = cloud.shape[:2]
    ok = np.isfinite(cloud).all(axis=2) & (cloud[:, :, 2] > 0)
    rows, cols = np.nonzero(ok)
    if rows.size < 3:
        return None
    pts = cloud[rows, cols].astype(np.float64)
    a = pts[:, 0] / pts[:, 2]
    b = pts[:, 1] / pts[:, 2]
    u = cols + 0.5
    v = rows + 0.5
    if np.ptp(a) < 1e-9 or np.ptp(b) < 1e-9:
        return None
    fx, cx = np.polyfit(a, u, 1)
    fy, cy = np.polyfit(b, v, 1)
    return Intrinsics(float(fx), float(fy), float(cx), float(cy))


def high_confidence_objects(boxes: np.ndarray, probabilities: np.ndarray,
                            cloud: np.ndarray, intrinsics: Intrinsics,
                            options: PostprocessOptions
                            ) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sec. 6.4.3: detections whose best class exceeds the threshold, placed at the
    median z of the valid points in the box along the ray through the box centre (none
    where that position is not finite). ``boxes`` are in cloud pixels. Returns
    (positions (H, 3), object ids, confidences)."""
    positions, types, confidences = [], [], []
    if len(boxes) == 0:
        return np.zeros((0, 3)), np.zeros(0, np.int16), np.zeros(0, np.float32)
    best = probabilities.argmax(axis=1)
    conf = probabilities[np.arange(len(best)), best]
    h, w = cloud.shape[:2]
    z = cloud[:, :, 2]
    valid = np.isfinite(cloud).all(axis=2) & (z > 0)
    for i in np.nonzero(conf > options.high_confidence)[0]:   # few boxes pass
        x1, y1, x2, y2 = boxes[i]
        # the pixels whose centres (c + 0.5, r + 0.5) lie in the box (clipped first: a
        # huge box can overflow to inf when scaled onto the cloud)
        c0, c1 = (int(np.clip(c, 0, w)) for c in (np.ceil(x1 - 0.5), np.floor(x2 + 0.5)))
        r0, r1 = (int(np.clip(r, 0, h)) for r in (np.ceil(y1 - 0.5), np.floor(y2 + 0.5)))
        if c1 <= c0 or r1 <= r0:
            continue
        window = valid[r0:r1, c0:c1]
        if window.sum() < options.min_box_depth_points:
            continue
        depth = float(np.median(z[r0:r1, c0:c1][window]))
        u, v = (x1 + x2) / 2.0, (y1 + y2) / 2.0
        direction = np.array([(u - intrinsics.cx) / intrinsics.fx,
                              (v - intrinsics.cy) / intrinsics.fy, 1.0])
        if not np.isfinite(direction * depth).all():   # a box centre out at infinity
            continue
        positions.append(direction * depth)
        types.append(best[i])
        confidences.append(conf[i])
    if not positions:
        return np.zeros((0, 3)), np.zeros(0, np.int16), np.zeros(0, np.float32)
    return (np.array(positions), np.array(types, np.int16),
            np.array(confidences, np.float32))


def postprocess(output: BackendOutput, cloud: np.ndarray,
                darknet_to_object_id: Sequence[int], options: PostprocessOptions,
                rng: np.random.Generator,
                intrinsics: Optional[Intrinsics] = None) -> VisionOutput:
    """Everything of Sec. 6.4.3 for one image and its organized cloud (H, W, 3)."""
    cloud = np.asarray(cloud, dtype=np.float32)
    if cloud.ndim != 3 or cloud.shape[2] != 3:
        raise ValueError("expected an organized (H, W, 3) cloud, got shape %s"
                         % (cloud.shape,))
    rooms = room_type_probabilities(output.place_probabilities, output.room_type_indices)
    n_in = int(np.asarray(output.boxes).reshape(-1, 4).shape[0])
    boxes, probs = relevant_detections(output.boxes, output.class_probabilities,
                                       darknet_to_object_id, options.min_probability)
    boxes_c = scale_boxes(boxes, output.image_size, cloud.shape[:2])
    valid = np.isfinite(cloud).all(axis=2)
    rows, cols = sample_valid_pixels(valid, options.samples, rng)
    sample_probs = max_over_boxes(rows, cols, boxes_c, probs)
    if intrinsics is None:
        intrinsics = intrinsics_from_cloud(cloud)
    if intrinsics is None:
        hc = (np.zeros((0, 3)), np.zeros(0, np.int16), np.zeros(0, np.float32))
    else:
        hc = high_confidence_objects(boxes_c, probs, cloud, intrinsics, options)
    return VisionOutput(cloud[rows, cols].astype(np.float64), sample_probs, rooms,
                        hc[0], hc[1], hc[2], len(boxes), n_in - len(boxes))
