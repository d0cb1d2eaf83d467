"""Doorway detection from the upward camera and the laser (thesis 5.4.3, 6.3, listing 6.1,
figures 5.7, 6.3, 6.4).

1. The upward camera's cloud, in the robot frame, gives two floor-projected binary images
   (listing 6.1): points with ``band_low <= z <= band_high`` (the underside of a lintel,
   but also the walls beside it) and points with ``z < band_low`` (the walls).
2. band - below, then a closing (fill holes) and an opening (remove stray pixels).
3. Contours and minimum-area rectangles (OpenCV); a rectangle is ruled out when its depth
   d (short side) is < 0.05 m or > 0.5 m or its width w (long side) is < 0.6 m. A blob
   too deep that bends (two lintels at a corner, an L) is first split into one rectangle
   per wall direction (this package's addition, ``split_bends``).
4. Laser check (figure 6.4) with the scan nearest in time, in the robot frame at the
   cloud's stamp: fewer than 5 points in the red area (inside the doorway and in front of
   and behind it: the passage must be free), more than 30 in the green areas (beside it:
   there must be a wall).
   A rectangle clipped by the view only at its ends (a lintel wider than the view at
   the band's height) takes those ends from the jambs the laser sees (this package's
   addition, ``laser_jambs``), then faces the size rule and the laser check.
5. Pose at the rectangle centre, oriented along the short axis, pointing in the robot's
   positive x direction (out of the room the robot is driving out of).
"""
from __future__ import annotations

import dataclasses
import math
from typing import List, Optional, Tuple

import cv2
import numpy as np

from active_object_search.core.params import param


@dataclasses.dataclass(frozen=True)
class DoorDetectionOptions:
    band_low: float = param(1.95, "m", section="6.3", doc="lower edge of the 2 m band")
    band_high: float = param(2.05, "m", section="6.3", doc="upper edge of the 2 m band")
    resolution: float = param(0.02, "m/px", lo=0.001, hi=0.5, section="",
                              doc="size of one image pixel on the floor (listing 6.1)")
    half_extent: float = param(3.0, "m", lo=0.1, hi=20.0, section="",
                               doc="the images cover [-e, e] x [-e, e] around the robot")
    closing_px: int = param(5, "px", lo=1, hi=51, section="6.3",
                            doc="square kernel of the closing")
    opening_px: int = param(3, "px", lo=1, hi=51, section="6.3",
                            doc="square kernel of the opening")
    min_depth: float = param(0.05, "m", lo=0.0, section="6.3")
    max_depth: float = param(0.5, "m", lo=0.0, section="6.3")
    min_width: float = param(0.6, "m", lo=0.0, section="6.3")
    max_width: float = param(2.0, "m", lo=0.0, section="",
                             doc="not in the thesis: longer rectangles are not doorways")
    max_red_points: int = param(5, "points", lo=0, section="6.3",
                                doc="a doorway needs FEWER than this in the red area")
    min_green_points: int = param(30, "points", lo=0, section="6.3",
                                  doc="a doorway needs MORE than this in the green areas")
    red_side_margin: float = param(0.05, "m", lo=0.0, section="",
                                   doc="the red area is this much narrower than the gap")
    red_length: float = param(0.5, "m", lo=0.0, section="",
                              doc="red area reaches this far in front of and behind the "
                                  "rectangle")
    green_gap: float = param(0.05, "m", lo=0.0, section="",
                             doc="green areas start this far beside the gap")
    green_length: float = param(0.6, "m", lo=0.01, section="",
                                doc="length of each green area along the wall")
    green_tolerance: float = param(0.15, "m", lo=0.0, section="",
                                   doc="green areas reach this far beyond the rectangle's "
                                       "depth on both faces")
    reject_clipped: bool = param(True, section="",
                                 doc="organized clouds: skip a rectangle that band points "
                                     "from the image border fall into (the lintel runs "
                                     "out of the camera's view, so its centre is wrong)")
    laser_jambs: bool = param(True, section="",
                              doc="a rectangle clipped only at its ends (a lintel wider "
                                  "than the view) takes its clipped ends from the jambs "
                                  "the laser sees, then faces the size and laser checks")
    clip_end_margin: float = param(0.25, "m", lo=0.0, hi=2.0, section="",
                                   doc="clipped only at its ends: every border band point "
                                       "inside the rectangle lies this close to one of "
                                       "its ends (an image border crossing the lintel at "
                                       "35 deg spans d / tan 35 deg = 0.17 m of it)")
    split_bends: bool = param(True, section="",
                              doc="a blob too deep for a doorway that bends (two lintels "
                                  "meeting at a corner) is split into one rectangle per "
                                  "wall direction")
    jamb_points: int = param(3, "points", lo=1, section="",
                             doc="laser points of the wall needed within 0.1 m beyond a "
                                 "jamb")

    def __post_init__(self) -> None:
        if self.band_low >= self.band_high:
            raise ValueError("DoorDetectionOptions: band_low (%g) must be below band_high "
                             "(%g)" % (self.band_low, self.band_high))


@dataclasses.dataclass
class Rectangle:
    center: np.ndarray     # (2,) robot frame, m
    width: float           # long side, m (along the wall)
    depth: float           # short side, m (through the wall)
    axis: np.ndarray       # (2,) unit vector along the long side
    normal: np.ndarray     # (2,) unit vector along the short side, positive x


@dataclasses.dataclass
class Doorway:
    x: float
    y: float
    yaw: float             # direction of the normal: out of the room
    width: float
    depth: float
    red_points: int
    green_points: int


@dataclasses.dataclass
class Candidate:
    """One rectangle of the filtered image and the check that decided it: ``"doorway"``
    (passed every check), ``"size"``, ``"clipped"`` or ``"laser"``; the laser counts are
    -1 where the laser check was not reached."""
    rect: Rectangle
    verdict: str
    red_points: int = -1
    green_points: int = -1


@dataclasses.dataclass
class DoorDetectionResult:
    doorways: List[Doorway]
    candidates: int                      # rectangles checked (a split blob's arms for it)
    rejected_size: int
    rejected_laser: int
    rejected_clipped: int
    band_image: np.ndarray = dataclasses.field(repr=False)
    filtered_image: np.ndarray = dataclasses.field(repr=False)
    checked: List[Candidate] = dataclasses.field(default_factory=list, repr=False)


def projection_images(points: np.ndarray, options: DoorDetectionOptions
                      ) -> Tuple[np.ndarray, np.ndarray]:
    """Listing 6.1: (band image, below-band image), uint8 0/255, rows = y, cols = x.

    Pixel (row, col) covers x in [-e + col r, -e + (col + 1) r) and likewise y by row.
    Non-finite points and points outside the images are dropped."""
    e, res = options.half_extent, options.resolution
    size = int(math.ceil(2.0 * e / res))
    band = np.zeros((size, size), np.uint8)
    below = np.zeros((size, size), np.uint8)
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    p = p[np.isfinite(p).all(axis=1)]
    col = np.floor((p[:, 0] + e) / res).astype(np.int64)
    row = np.floor((p[:, 1] + e) / res).astype(np.int64)
    inside = (col >= 0) & (col < size) & (row >= 0) & (row < size)
    z = p[:, 2]
    in_band = inside & (z >= options.band_low) & (z <= options.band_high)
    under = inside & (z < options.band_low)
    band[row[in_band], col[in_band]] = 255
    below[row[under], col[under]] = 255
    return band, below


def filtered_image(band: np.ndarray, below: np.ndarray,
                   options: DoorDetectionOptions) -> np.ndarray:
    """Figure 6.3 (c): band minus below-band, closing, then opening."""
    diff = cv2.subtract(band, below)
    close_k = np.ones((options.closing_px, options.closing_px), np.uint8)
    open_k = np.ones((options.opening_px, options.opening_px), np.uint8)
    closed = cv2.morphologyEx(diff, cv2.MORPH_CLOSE, close_k)
    return cv2.morphologyEx(closed, cv2.MORPH_OPEN, open_k)


def rectangles(image: np.ndarray, options: DoorDetectionOptions) -> List[Rectangle]:
    """Minimum-area rectangle around every outer contour (figure 6.4), in metres.

    A run of n pixels spans n - 1 pixel centres, so sizes are (pixels + 1) * resolution.
    The normal points in the robot's positive x direction (5.4.3: "the doorway has to
    face in positive x-direction", so a robot driving through sees the same direction
    before and after the lintel); a doorway exactly beside the robot faces away from it."""
    e, res = options.half_extent, options.resolution
    contours, _ = cv2.findContours(image, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    out: List[Rectangle] = []
    for contour in contours:
        (cx, cy), _, _ = cv2.minAreaRect(contour)
        corners = cv2.boxPoints(cv2.minAreaRect(contour)).astype(np.float64)
        edge_a = corners[1] - corners[0]
        edge_b = corners[2] - corners[1]
        len_a, len_b = np.hypot(*edge_a), np.hypot(*edge_b)
        if len_a >= len_b:
            long_edge, w_px, d_px = edge_a, len_a, len_b
        else:
            long_edge, w_px, d_px = edge_b, len_b, len_a
        norm = np.hypot(*long_edge)
        axis = long_edge / norm if norm > 0 else np.array([0.0, 1.0])
        normal = np.array([axis[1], -axis[0]])
        center = np.array([-e + (cx + 0.5) * res, -e + (cy + 0.5) * res])
        if abs(normal[0]) > 1e-3:
            if normal[0] < 0.0:              # 5.4.3: the doorway faces positive x
                normal = -normal
        elif float(normal @ center) < 0.0:   # exactly beside the robot: face away
            normal = -normal
        out.append(Rectangle(center, (w_px + 1.0) * res, (d_px + 1.0) * res, axis, normal))
    return out


def split_bends(image: np.ndarray, rect: Rectangle, options: DoorDetectionOptions
                ) -> List[Rectangle]:
    """The rectangles of a blob that bends (two lintels meeting at a corner: an L whose
    minimum-area rectangle is too deep for a doorway), one per wall direction: the blob
    (the filtered image's component under ``rect``'s centre region) opened with a line
    of ``min_width / 2`` along each side of its minimum-area rectangle keeps the arm
    along that direction; the corner both arms keep goes to neither. Empty when the
    blob has no two such arms."""
    e, res = options.half_extent, options.resolution
    n, labels = cv2.connectedComponents(image, connectivity=8)
    if n <= 1:
        return []
    # the component whose pixels the rectangle's centre region covers most
    c = ((rect.center + e) / res - 0.5)
    half = int(max(rect.width, rect.depth) / res / 2.0) + 1
    r0, r1 = max(0, int(c[1]) - half), min(image.shape[0], int(c[1]) + half + 1)
    c0, c1 = max(0, int(c[0]) - half), min(image.shape[1], int(c[0]) + half + 1)
    sub = labels[r0:r1, c0:c1]
    ids = np.bincount(sub[sub > 0].ravel(), minlength=n)
    if ids.max() == 0:
        return []
    blob = (labels == int(ids.argmax())).astype(np.uint8) * 255
    length = max(3, int(round(options.min_width / 2.0 / res)))
    arms = []
    for axis in (rect.axis, rect.normal):
        kernel = np.zeros((2 * length + 1, 2 * length + 1), np.uint8)
        a = np.round(axis * length).astype(int)
        cv2.line(kernel, (length - a[0], length - a[1]), (length + a[0], length + a[1]), 1)
        arms.append(cv2.morphologyEx(blob, cv2.MORPH_OPEN, kernel))
    both = cv2.bitwise_and(arms[0], arms[1])
    out: List[Rectangle] = []
    for arm in arms:
        only = cv2.subtract(arm, both)
        if not only.any():
            return []
        out += rectangles(only, options)
    return out


def size_ok(rect: Rectangle, options: DoorDetectionOptions) -> bool:
    """Section 6.3 size rule: ruled out if d < 0.05 m or d > 0.5 m or w < 0.6 m."""
    return not (rect.depth < options.min_depth or rect.depth > options.max_depth
                or rect.width < options.min_width or rect.width > options.max_width)


def laser_counts(rect: Rectangle, laser_xy: np.ndarray,
                 options: DoorDetectionOptions) -> Tuple[int, int]:
    """Figure 6.4: laser points in the red area (the passage) and the green areas (the
    wall beside the gap), counted in the rectangle's frame (u along the wall, v through
    it)."""
    p = np.asarray(laser_xy, dtype=np.float64).reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    d = p - rect.center
    u = np.abs(d @ rect.axis)
    v = np.abs(d @ rect.normal)
    half_w, half_d = rect.width / 2.0, rect.depth / 2.0
    red = (u <= half_w - options.red_side_margin) & (v <= half_d + options.red_length)
    green = ((u >= half_w + options.green_gap)
             & (u <= half_w + options.green_gap + options.green_length)
             & (v <= half_d + options.green_tolerance))
    return int(red.sum()), int(green.sum())


def border_band_points(cloud_robot: np.ndarray, options: DoorDetectionOptions
                       ) -> np.ndarray:
    """(K, 2) floor positions of the band points on the border rows and columns of an
    organized (H, W, 3) cloud: where the camera's view ends at the band's height. Empty
    for an unorganized (N, 3) cloud."""
    c = np.asarray(cloud_robot, dtype=np.float64)
    if c.ndim != 3 or c.shape[0] < 3 or c.shape[1] < 3:
        return np.zeros((0, 2))
    edge = np.concatenate([c[0], c[-1], c[1:-1, 0], c[1:-1, -1]])
    edge = edge[np.isfinite(edge).all(axis=1)]
    band = (edge[:, 2] >= options.band_low) & (edge[:, 2] <= options.band_high)
    return edge[band, :2]


def clipped(rect: Rectangle, border_xy: np.ndarray, options: DoorDetectionOptions) -> bool:
    """True when band points from the image border lie inside the rectangle: the lintel
    continues beyond the camera's view, so its size and centre are not measured."""
    return len(_border_in(rect, border_xy, options)) > 0


def _border_in(rect: Rectangle, border_xy: np.ndarray, options: DoorDetectionOptions
               ) -> np.ndarray:
    """u (along the rectangle's axis, from its centre) of the border band points inside
    it: within its length (the rectangle spans its end pixels whole, so a point anywhere
    in an end pixel counts; half a pixel in from the ends, as it was, missed the border
    points in the outer half of the end pixel and let a clipped lintel through as a
    doorway) and a pixel beyond its faces."""
    if len(border_xy) == 0:
        return np.zeros(0)
    d = border_xy - rect.center
    u = d @ rect.axis
    v = np.abs(d @ rect.normal)
    res = options.resolution
    inside = (np.abs(u) < rect.width / 2.0) & (v < rect.depth / 2.0 + res)
    return u[inside]


def clipped_ends(rect: Rectangle, border_xy: np.ndarray, options: DoorDetectionOptions
                 ) -> Optional[Tuple[bool, bool]]:
    """Which ends (-u, +u) of a clipped rectangle run out of the view, when the view
    cuts it only there (every border band point inside it within ``clip_end_margin`` of
    an end); None when the border runs along it (its depth is not measured either)."""
    u = _border_in(rect, border_xy, options)
    if len(u) == 0:
        return (False, False)
    reach = rect.width / 2.0 - options.clip_end_margin
    if np.any(np.abs(u) < reach) or reach <= 0.0:
        return None
    return bool((u < 0).any()), bool((u > 0).any())


def jambs_from_laser(rect: Rectangle, ends: Tuple[bool, bool], laser_xy: np.ndarray,
                     options: DoorDetectionOptions) -> Optional[Rectangle]:
    """The rectangle with each clipped end (``ends``: -u, +u) moved to the jamb the laser
    sees: the nearest wall point (within the lintel's depth + ``green_tolerance`` of its
    centre line) beyond the visible lintel on that side, with ``jamb_points`` wall points
    within 0.1 m beyond it; None when a clipped end has no such jamb. An end the image
    saw whole moves to a jamb found within 0.1 m beyond it (the image's ends lie up to a
    camera pixel and the morphology inside the lintel), else stays."""
    p = np.asarray(laser_xy, dtype=np.float64).reshape(-1, 2)
    p = p[np.isfinite(p).all(axis=1)]
    d = p - rect.center
    u = d @ rect.axis
    v = np.abs(d @ rect.normal)
    wall = np.sort(u[v <= rect.depth / 2.0 + options.green_tolerance])
    half = rect.width / 2.0
    lo, hi = -half, half
    for side, is_clipped in ((-1.0, ends[0]), (1.0, ends[1])):
        # beyond the visible part on this side (a point inside it is in the passage:
        # the red area rules on that)
        beyond = np.sort(side * wall[side * wall >= half - options.resolution])
        if len(beyond) < options.jamb_points or \
                beyond[options.jamb_points - 1] > beyond[0] + 0.1:
            if is_clipped:
                return None
            continue
        if not is_clipped and beyond[0] > half + 0.1:
            continue
        if is_clipped and not _gap_seen(rect, side * half, side * beyond[0], p, options):
            return None
        if side < 0:
            lo = -beyond[0]
        else:
            hi = beyond[0]
    center = rect.center + rect.axis * (lo + hi) / 2.0
    return Rectangle(center, hi - lo, rect.depth, rect.axis, rect.normal)


def _gap_seen(rect: Rectangle, u_end: float, u_jamb: float, laser_xy: np.ndarray,
              options: DoorDetectionOptions, max_gap_deg: float = 2.0) -> bool:
    """Whether the laser (at the robot frame's origin) saw through the wall line from the
    lintel's visible end ``u_end`` to the jamb ``u_jamb``: the beams between those two
    directions leave no gap over ``max_gap_deg``, with a beam that near each end, and each
    reaches the wall line (the
    first wall point beyond a stretch the laser did not see, in its blind sector or
    behind something, is no jamb). A laser inside the wall's band sees along the line
    and the jamb face directly: true."""
    o_v = float(-rect.center @ rect.normal)
    half_d = rect.depth / 2.0
    if abs(o_v) <= half_d + options.resolution:
        return True
    ends = [rect.center + rect.axis * u for u in (u_end, u_jamb)]
    a = [math.atan2(q[1], q[0]) for q in ends]
    span = math.atan2(math.sin(a[1] - a[0]), math.cos(a[1] - a[0]))
    phi = np.arctan2(laser_xy[:, 1], laser_xy[:, 0])
    # a beam near each end's direction: the two directions may lie closer together than
    # max_gap_deg, both in the scanner's blind sector (a robot 0.13 m off the wall line,
    # turned away: r2v_00_a7's 1.32 m lintel took a corner 0.24 m past its jamb)
    for end in a:
        near = np.abs(np.arctan2(np.sin(phi - end), np.cos(phi - end)))
        if len(near) == 0 or float(near.min()) > math.radians(max_gap_deg):
            return False
    if abs(span) < 1e-6:
        return True
    rel = np.arctan2(np.sin(phi - a[0]), np.cos(phi - a[0])) / span   # 0 .. 1 inside
    inside = (rel >= 0.0) & (rel <= 1.0)
    t = np.sort(np.concatenate([[0.0, 1.0], rel[inside]]))
    if np.max(np.diff(t)) * abs(span) > math.radians(max_gap_deg):
        return False
    # each of those beams reaches the wall line (less half its depth)
    dirs = np.column_stack([np.cos(phi[inside]), np.sin(phi[inside])])
    along = dirs @ rect.normal
    with np.errstate(divide="ignore", invalid="ignore"):
        t_line = (rect.center @ rect.normal) / along
    reach = np.hypot(laser_xy[inside, 0], laser_xy[inside, 1])
    need = t_line - half_d / np.maximum(np.abs(along), 1e-6)
    return bool(np.all(reach >= need - 0.02))


def detect_doorways(cloud_robot: np.ndarray, laser_xy_robot: np.ndarray,
                    options: DoorDetectionOptions) -> DoorDetectionResult:
    """Thesis 6.3 on one upward cloud ((H, W, 3) organized, or (N, 3)) and one laser scan
    (M, 2), both in the robot frame at the cloud's time."""
    band, below = projection_images(cloud_robot, options)
    image = filtered_image(band, below, options)
    rects = rectangles(image, options)
    border = border_band_points(cloud_robot, options) if options.reject_clipped \
        else np.zeros((0, 2))
    doorways: List[Doorway] = []
    checked: List[Candidate] = []
    queue = [(r, True) for r in rects]
    while queue:
        rect, may_split = queue.pop(0)
        if not size_ok(rect, options):
            arms = split_bends(image, rect, options) \
                if options.split_bends and may_split and rect.depth > options.max_depth \
                else []
            if arms:   # each arm faces every check on its own (and is not split again)
                queue = [(a, False) for a in arms] + queue
                continue
            checked.append(Candidate(rect, "size"))
            continue
        if clipped(rect, border, options):
            ends = clipped_ends(rect, border, options) if options.laser_jambs else None
            whole = jambs_from_laser(rect, ends, laser_xy_robot, options) \
                if ends is not None else None
            if whole is None:
                checked.append(Candidate(rect, "clipped"))
                continue
            rect = whole
            if not size_ok(rect, options):
                checked.append(Candidate(rect, "size"))
                continue
        red, green = laser_counts(rect, laser_xy_robot, options)
        if red >= options.max_red_points or green <= options.min_green_points:
            checked.append(Candidate(rect, "laser", red, green))
            continue
        checked.append(Candidate(rect, "doorway", red, green))
        doorways.append(Doorway(float(rect.center[0]), float(rect.center[1]),
                                math.atan2(rect.normal[1], rect.normal[0]),
                                rect.width, rect.depth, red, green))
    count = {v: sum(c.verdict == v for c in checked) for v in ("size", "laser", "clipped")}
    return DoorDetectionResult(doorways, len(checked), count["size"], count["laser"],
                               count["clipped"], band, image, checked)
