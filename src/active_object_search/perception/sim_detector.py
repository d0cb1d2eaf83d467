"""The ``sim`` vision backend: a detector and place classifier over the simulator's world
that sees only what the camera sees, and behaves as the thesis observed the real CNNs
(7.1.1). It is the one perception component that reads ground truth (the world and the
camera's true pose); its output goes through the same post-processing as the CNNs'.

Objects (figures 7.7-7.10):

- a labelled thing (object, or furniture with a COCO class) is a candidate when at least
  ``min_pixels`` of the ray-cast owner image show it within the depth range (frustum,
  range and occlusion all come from the ray cast: nothing behind a wall is ever seen);
- visibility v = visible pixels / pixels of its unoccluded projected box;
- per class profile (``near``, ``far``, ``p_max``, ``c_max``): distance factor
  f(d) = 1 for d <= near, falling linearly to 0 at ``far``; a detection happens with
  probability p_max f(d) v^visibility_exponent blur(w), where blur(w) = max(0, 1 - |w| /
  blur_rate) for the turn rate w; its confidence is c_max f(d)^0.5 v^0.5 times a
  log-normal factor (sigma ``confidence_sigma``), capped at 0.999. Small cutlery has
  ``near`` ~ 0.6 m and ``far`` ~ 1.3 m (only close up, not always confident), remotes and
  mice detect from several metres, large furniture reliably;
- a share ``confusion`` of the probability goes to a similar class (fork/knife/spoon,
  remote/cell phone, ...); boxes are the visible pixels' extent, loosened for large
  objects by ``loose_box``; with probability ``duplicate`` a second, shifted box of lower
  confidence overlaps the first (no NMS merges them);
- false positives: Poisson(``false_positives_per_image``) boxes of a class from
  ``false_positive_classes`` on wall or furniture pixels, low confidence.

Places (figures 7.1-7.6): the visible surface points (within ``place_range``) vote for
the room type of the area they lie in; votes are sharpened (the prominent type overrules,
figure 7.5); each type keeps ``own_share`` of its mass and gives ``similar_share`` to its
similar types (kitchen/kitchenette, office/home office, living room/parlor, ...); the
rest is noise spread by a Dirichlet draw. When a share ``wall_view_fraction`` of the
image is a surface closer than ``wall_distance`` (the robot faces a wall or wardrobe) the
distribution moves toward ``wall_types`` (closet, corridor, shower, basement, figure 7.4).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Dict, List, Optional, Sequence, Tuple

import cv2
import numpy as np

from active_object_search.core import vocab
from active_object_search.core.params import param
from active_object_search.perception.backend import Frame, VisionBackend
from active_object_search.perception.vision_postprocess import BackendOutput


@dataclasses.dataclass(frozen=True)
class ClassProfile:
    near: float = param(2.0, "m", lo=0.0, section="7.1.1", doc="full detection rate up to")
    far: float = param(4.5, "m", lo=0.0, section="7.1.1", doc="never detected beyond")
    p_max: float = param(0.85, "", lo=0.0, hi=1.0, section="7.1.1")
    c_max: float = param(0.9, "", lo=0.0, hi=1.0, section="7.1.1")
    loose_box: float = param(0.05, "", lo=0.0, hi=2.0, section="7.1.1",
                             doc="box grown by up to this fraction of its size")


@dataclasses.dataclass(frozen=True)
class SimDetectorOptions:
    min_pixels: int = param(3, "px", lo=1, section="", doc="visible pixels needed")
    visibility_exponent: float = param(1.0, "", lo=0.0, section="7.1.1")
    confidence_sigma: float = param(0.25, "", lo=0.0, section="7.1.1",
                                    doc="log-normal spread of confidences")
    blur_rate: float = param(1.0, "rad/s", lo=0.0, lo_open=True, section="7.1.1",
                             doc="detection rate falls linearly to 0 at this turn rate")
    confusion: float = param(0.15, "", lo=0.0, hi=1.0, section="7.1.1",
                             doc="share of probability given to a similar class")
    duplicate: float = param(0.15, "", lo=0.0, hi=1.0, section="7.1.1",
                             doc="chance of a second overlapping box")
    false_positives_per_image: float = param(0.15, "", lo=0.0, section="7.1.1")
    false_positive_classes: List[str] = param(
        ["refrigerator", "tv", "chair", "book", "potted plant", "bottle", "cup"],
        section="7.1.1", doc="figure 7.8 (b): a refrigerator seen in a wall")
    false_positive_max_confidence: float = param(0.6, "", lo=0.0, hi=1.0, section="7.1.1")
    default: ClassProfile = dataclasses.field(default_factory=ClassProfile)
    profiles: Dict[str, Dict[str, float]] = param({}, section="7.1.1",
                                                  doc="class name -> ClassProfile fields")
    similar_classes: Dict[str, List[str]] = param({}, section="7.1.1")
    # places
    place_range: float = param(6.0, "m", lo=0.1, section="", doc="surfaces voting")
    place_pixel_step: int = param(2, "px", lo=1, section="", doc="vote subsampling")
    sharpen: float = param(2.0, "", lo=1.0, section="7.1.1",
                           doc="votes raised to this power: the prominent type overrules")
    own_share: float = param(0.6, "", lo=0.0, hi=1.0, section="7.1.1")
    similar_share: float = param(0.3, "", lo=0.0, hi=1.0, section="7.1.1")
    noise_concentration: float = param(20.0, "", lo=0.0, lo_open=True, section="",
                                       doc="Dirichlet concentration of the place noise")
    similar_room_types: Dict[str, List[str]] = param({}, section="7.1.1")
    wall_distance: float = param(0.9, "m", lo=0.0, section="7.1.1")
    wall_view_fraction: float = param(0.6, "", lo=0.0, hi=1.0, section="7.1.1")
    wall_types: Dict[str, float] = param(
        {"closet": 0.55, "corridor": 0.2, "shower": 0.1, "basement": 0.1},
        section="7.1.1", doc="figure 7.4")


@dataclasses.dataclass
class Labelled:
    owner: int
    object_id: int
    darknet_index: int
    name: str
    center: np.ndarray
    size: np.ndarray
    yaw: float


def distance_factor(d: float, near: float, far: float) -> float:
    """1 up to ``near``, linear down to 0 at ``far`` (the distance curve of 7.1.1)."""
    if d <= near:
        return 1.0
    if d >= far or far <= near:
        return 0.0
    return (far - d) / (far - near)


def box_corners(center: np.ndarray, size: np.ndarray, yaw: float) -> np.ndarray:
    """8 corners (world) of an oriented box given by its centre."""
    c, s = math.cos(yaw), math.sin(yaw)
    sx, sy, sz = np.asarray(size, dtype=float) / 2.0
    local = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    return local @ rot.T + np.asarray(center, dtype=float)


class SimDetector:
    """Detections and place probabilities for one camera pose in a simulated world.

    ``scene`` is :class:`active_object_search.sim.scene.Scene`, ``camera`` a
    :class:`active_object_search.sim.sensors.DepthCamera` with the main camera's mount
    and intrinsics (they define the frustum and the depth range)."""

    def __init__(self, scene, camera, options: SimDetectorOptions,
                 rng: np.random.Generator):
        self.scene = scene
        self.world = scene.world
        self.camera = camera
        self.options = options
        self.rng = rng
        objs = vocab.objects()
        self.rooms = vocab.room_types()
        self.labelled: Dict[int, Labelled] = {}
        for owner_idx, owner in enumerate(scene.owners):
            if not owner.coco_class:
                continue
            cls = objs.lookup(owner.coco_class)
            if cls.object_id is None:
                continue
            for name, _, center, size, yaw in self.world.labelled():
                if name == owner.name:
                    self.labelled[owner_idx] = Labelled(owner_idx, cls.object_id,
                                                        cls.darknet_index, cls.name,
                                                        np.asarray(center, float),
                                                        np.asarray(size, float), yaw)
        self.profiles: Dict[int, ClassProfile] = {}
        base = dataclasses.asdict(options.default)
        for name, fields in options.profiles.items():
            unknown = set(fields) - set(base)
            if unknown:
                raise ValueError("profile %r: unknown fields %s" % (name, sorted(unknown)))
            self.profiles[objs.lookup(name).darknet_index] = ClassProfile(
                **{**base, **fields})
        self.similar: Dict[int, List[int]] = {
            objs.lookup(k).darknet_index: [objs.lookup(v).darknet_index for v in vals]
            for k, vals in options.similar_classes.items()}
        self.fp_classes = [objs.lookup(n).darknet_index
                           for n in options.false_positive_classes]
        self.similar_rooms: Dict[int, List[int]] = {
            self.rooms.room_id(k): [self.rooms.room_id(v) for v in vals]
            for k, vals in options.similar_room_types.items()}
        self.wall_dist = np.zeros(len(self.rooms))
        for name, w in options.wall_types.items():
            self.wall_dist[self.rooms.room_id(name)] = w
        if self.wall_dist.sum() > 0:
            self.wall_dist /= self.wall_dist.sum()
        self.n_classes = len(objs.all_classes)

    def profile(self, darknet_index: int) -> ClassProfile:
        return self.profiles.get(darknet_index, self.options.default)

    # ------------------------------------------------------------------ objects
    def _projected_pixels(self, item: Labelled, world_to_optical: np.ndarray,
                          shape: Tuple[int, int]) -> float:
        """Area in pixels of the thing's unoccluded box projected into the image
        (convex hull of the 8 corners clipped to the image; 0 when partly behind the
        camera, then the visible pixels alone count)."""
        corners = box_corners(item.center, item.size, item.yaw)
        cam = corners @ world_to_optical[:3, :3].T + world_to_optical[:3, 3]
        if (cam[:, 2] <= 0.05).any():
            return 0.0
        # render pixel (r, c) sees the ray through u = c, v = r (DepthCamera); its
        # footprint is [c - 0.5, c + 0.5]
        u = self.camera.fx * cam[:, 0] / cam[:, 2] + self.camera.cx + 0.5
        v = self.camera.fy * cam[:, 1] / cam[:, 2] + self.camera.cy + 0.5
        hull = cv2.convexHull(np.stack([u, v], 1).astype(np.float32))
        h, w = shape
        frame = np.array([[0, 0], [w, 0], [w, h], [0, h]], np.float32)
        area, _ = cv2.intersectConvexConvex(hull, frame)
        return float(max(area, 0.0))

    def _probabilities(self, darknet_index: int, confidence: float) -> np.ndarray:
        p = np.zeros(self.n_classes)
        similar = self.similar.get(darknet_index, [])
        if similar and self.options.confusion > 0:
            share = confidence * self.options.confusion * self.rng.uniform(0.3, 1.0)
            p[similar[int(self.rng.integers(len(similar)))]] = share
            confidence -= share
        p[darknet_index] = confidence
        return p

    def detect_objects(self, owner: np.ndarray, depth: np.ndarray, pose_world: np.ndarray,
                       turn_rate: float) -> Tuple[List[np.ndarray], List[np.ndarray],
                                                  List[int]]:
        """Boxes (render pixels), probabilities (80) and the owner each box came from
        (-1 for false positives)."""
        opt = self.options
        h, w = owner.shape
        in_range = (depth >= self.camera.options.range_min) & \
            (depth <= self.camera.options.range_max)
        seen = np.where(in_range, owner, -1)
        ids, counts = np.unique(seen[seen >= 0], return_counts=True)
        world_to_optical = np.linalg.inv(pose_world)
        cam_pos = pose_world[:3, 3]
        blur = max(0.0, 1.0 - abs(turn_rate) / opt.blur_rate)
        boxes: List[np.ndarray] = []
        probs: List[np.ndarray] = []
        sources: List[int] = []
        for oid, count in zip(ids.tolist(), counts.tolist()):  # loop over visible things
            item = self.labelled.get(oid)
            if item is None or count < opt.min_pixels:
                continue
            prof = self.profile(item.darknet_index)
            dist = float(np.linalg.norm(item.center - cam_pos))
            f = distance_factor(dist, prof.near, prof.far)
            projected = self._projected_pixels(item, world_to_optical, (h, w))
            vis = min(1.0, count / projected) if projected > 0 else 1.0
            p_detect = prof.p_max * f * vis ** opt.visibility_exponent * blur
            if self.rng.uniform() >= p_detect:
                continue
            conf = prof.c_max * math.sqrt(f * vis) * math.exp(
                self.rng.normal(0.0, opt.confidence_sigma))
            conf = float(min(conf, 0.999))
            rows, cols = np.nonzero(seen == oid)
            box = np.array([cols.min(), rows.min(), cols.max() + 1.0, rows.max() + 1.0])
            grow = prof.loose_box * self.rng.uniform(0.0, 1.0)
            bw, bh = box[2] - box[0], box[3] - box[1]
            box += np.array([-bw, -bh, bw, bh]) * grow / 2.0 + \
                self.rng.normal(0.0, 0.05, 4) * np.array([bw, bh, bw, bh]) * grow
            boxes.append(np.clip(box, 0, [w, h, w, h]))
            probs.append(self._probabilities(item.darknet_index, conf))
            sources.append(oid)
            if self.rng.uniform() < opt.duplicate:
                shift = self.rng.uniform(-0.25, 0.25, 2) * np.array([bw, bh])
                dup = boxes[-1] + np.array([shift[0], shift[1], shift[0], shift[1]])
                boxes.append(np.clip(dup, 0, [w, h, w, h]))
                probs.append(self._probabilities(item.darknet_index,
                                                 conf * self.rng.uniform(0.2, 0.7)))
                sources.append(oid)
        # false positives on walls and furniture (figure 7.8 b)
        n_fp = int(self.rng.poisson(opt.false_positives_per_image * blur)) \
            if self.fp_classes else 0
        surface = np.argwhere(np.isin(seen, self._surface_owners()))
        for _ in range(n_fp if len(surface) else 0):
            r, c = surface[int(self.rng.integers(len(surface)))]
            bw, bh = self.rng.uniform(0.1, 0.4) * w, self.rng.uniform(0.1, 0.4) * h
            box = np.array([c - bw / 2, r - bh / 2, c + bw / 2, r + bh / 2])
            cls = self.fp_classes[int(self.rng.integers(len(self.fp_classes)))]
            boxes.append(np.clip(box, 0, [w, h, w, h]))
            probs.append(self._probabilities(
                cls, float(self.rng.uniform(0.02, opt.false_positive_max_confidence))))
            sources.append(-1)
        return boxes, probs, sources

    def _surface_owners(self) -> np.ndarray:
        return np.array([i for i, o in enumerate(self.scene.owners)
                         if o.kind in ("wall", "furniture")], dtype=np.int64)

    # ------------------------------------------------------------------ places
    def place_probabilities(self, owner: np.ndarray, depth: np.ndarray,
                            pose_world: np.ndarray) -> np.ndarray:
        """Room-type distribution (60) of the view (see the module docstring)."""
        opt = self.options
        n = len(self.rooms)
        step = opt.place_pixel_step
        h, w = owner.shape
        rays = self.camera.rays_optical.reshape(h, w, 3)[::step, ::step].reshape(-1, 3)
        z = depth[::step, ::step].ravel()
        hit = np.isfinite(z) & (owner[::step, ::step].ravel() >= 0)
        close = hit & (z < opt.wall_distance)
        wall_frac = float(close.sum()) / max(z.size, 1)
        votes = np.zeros(n)
        use = hit & (z <= opt.place_range)
        if use.any():
            pts = (rays[use] * z[use, None]) @ pose_world[:3, :3].T + pose_world[:3, 3]
            types = self.world.room_type_at(pts[:, :2])
            types = types[types >= 0]
            votes = np.bincount(types, minlength=n).astype(float)
        if votes.sum() == 0:
            cam = pose_world[:3, 3]
            t = int(self.world.room_type_at(cam[None, :2])[0])
            if t >= 0:
                votes[t] = 1.0
        dist = np.zeros(n)
        if votes.sum() > 0:
            sharp = (votes / votes.sum()) ** opt.sharpen
            sharp /= sharp.sum()
            for t in np.nonzero(sharp)[0]:          # loop over the few types in view
                similar = self.similar_rooms.get(int(t), [])
                own = opt.own_share if similar else opt.own_share + opt.similar_share
                dist[t] += sharp[t] * own
                if similar:
                    split = self.rng.dirichlet(np.full(len(similar), 4.0))
                    dist[similar] += sharp[t] * opt.similar_share * split
        mass = dist.sum()
        noise = self.rng.dirichlet(np.full(n, opt.noise_concentration / n))
        dist = dist + (1.0 - mass) * noise if mass < 1.0 else dist / mass
        if wall_frac >= opt.wall_view_fraction and self.wall_dist.sum() > 0:
            k = min(1.0, (wall_frac - opt.wall_view_fraction)
                    / max(1.0 - opt.wall_view_fraction, 1e-6) * 0.5 + 0.5)
            dist = (1.0 - k) * dist + k * self.wall_dist
        return dist / dist.sum()

    # ------------------------------------------------------------------ both
    def detect(self, x: float, y: float, yaw: float, turn_rate: float,
               image_size: Tuple[int, int]) -> BackendOutput:
        """Render the owner image at the true robot pose (x, y, yaw) and return the
        backend output, boxes scaled to ``image_size`` (width, height)."""
        frame = self.camera.render(self.scene, x, y, yaw)
        pose = self.camera.pose_in_world(x, y, yaw)
        boxes, probs, _ = self.detect_objects(frame.owner, frame.depth, pose, turn_rate)
        places = self.place_probabilities(frame.owner, frame.depth, pose)
        h, w = frame.owner.shape
        sx, sy = image_size[0] / float(w), image_size[1] / float(h)
        b = (np.array(boxes).reshape(-1, 4) * np.array([sx, sy, sx, sy]))
        p = np.array(probs).reshape(-1, self.n_classes)
        return BackendOutput(b, p, places, np.arange(len(self.rooms)), image_size)


class SimBackend(VisionBackend):
    """:class:`SimDetector` behind the backend interface (needs ``Frame.true_robot_pose``)."""
    name = "sim"

    def __init__(self, detector: SimDetector):
        self.detector = detector

    def process(self, frame: Frame) -> BackendOutput:
        if frame.true_robot_pose is None:
            raise ValueError("the sim backend needs the true robot pose of the frame "
                             "(ground truth); none arrived")
        x, y, yaw = frame.true_robot_pose
        h, w = frame.image.shape[:2]
        return self.detector.detect(x, y, yaw, frame.turn_rate, (w, h))
