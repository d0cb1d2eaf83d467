"""Per-class detection ranges (thesis 7.1.1; package's addition to Eq. 5.5 and fig. 5.19).

The thesis uses one inverse sensor model (Eq. 5.5) and one detection kernel (figure 5.19)
for every object class, while its own evaluation (7.1.1) found small cutlery "only
detected when the robot was right in front" and remotes and mice "even from some
distance". With one model a spoon that cannot be seen from 2 m still collects the
negative evidence V_miss of every image taken from 2 m, and the search never goes close
enough to see it. ``config/detection_ranges.yaml`` gives each class ``near`` (detected as
well as anywhere up to it) and ``far`` (never beyond it); the weight

    w(d) = 1 for d <= near, (far - d) / (far - near) between, 0 for d >= far

scales a detection-free sample's evidence (the mapping node's object maps and the
search's own map) and cuts the low-level planner's detection kernel. Classes not listed
take ``default`` (the camera's range: the thesis' behaviour). docs/parameters.md,
"Detection ranges", records the choice.

The optional ``detection_rates`` section of the same file gives each class the
probability that one image at full range weight detects an unoccluded object (``default``
for the rest; 1 when the section is absent, the figure 5.19 kernel's own assumption).
The search task uses it to decide when a surface is searched
(``SearchObjectMap.exhausted``); the mapping node does not read it.

The optional ``detection_blur`` section's ``rate`` [rad/s] is the turn rate at which
motion blur leaves the detector nothing (thesis 6.4 and figure 7.10: fewer detections
while turning): an image taken turning at w detects with b(w) = max(0, 1 - |w| / rate)
of its rate, so the search weighs that image's misses by b (:func:`blur_weight`).
Absent: no blur (b 1).
"""
from __future__ import annotations

import dataclasses
import math
import sys
from typing import Dict, Mapping, Optional

import numpy as np

from active_object_search import config_path
from active_object_search.core import vocab
from active_object_search.core.params import ParameterError, load_yaml


def range_weight(d, near: float, far: float) -> np.ndarray:
    """w(d) of the module docstring (detection range weight, package addition to
    Eq. 5.5); ``near == far`` is a step at ``near``."""
    d = np.asarray(d, dtype=float)
    if far <= near:
        return np.where(d <= near, 1.0, 0.0)
    if math.isinf(far):            # no far limit: (far - d) / (far - near) -> 1, not NaN
        return np.where(d <= far, 1.0, 0.0)
    return np.clip((far - d) / (far - near), 0.0, 1.0)


def _real(v) -> bool:
    """A YAML number that is a float: not a bool, not an integer past float range."""
    return not isinstance(v, bool) and isinstance(v, (int, float)) and \
        not (isinstance(v, int) and v > sys.float_info.max)


def blur_weight(turn_rate: float, blur_rate: float) -> float:
    """b(w) of the module docstring: the share of the detection rate an image taken
    turning at ``turn_rate`` keeps (1 for a non-finite ``turn_rate``: unknown)."""
    if not math.isfinite(turn_rate):
        return 1.0
    return max(0.0, 1.0 - abs(turn_rate) / blur_rate)


def attenuated_miss(sensor: np.ndarray, weight: np.ndarray, prior: float) -> np.ndarray:
    """Eq. 5.5's sample term where it is negative evidence (below the prior) moved back
    towards the prior by the range weight: prior + w (sensor - prior). Terms above the
    prior (a detection) are kept as they are."""
    sensor = np.asarray(sensor, dtype=float)
    weight = np.asarray(weight, dtype=float)
    return np.where(sensor < prior, prior + weight * (sensor - prior), sensor)


@dataclasses.dataclass(frozen=True)
class ClassRange:
    near: float
    far: float

    def __post_init__(self):
        for name in ("near", "far"):
            v = getattr(self, name)
            if not _real(v) or not v >= 0.0:                 # NaN, 10 ** 400, True
                raise ParameterError("detection_ranges: %s must be a number >= 0 (.inf: "
                                     "no limit), got %r" % (name, v))
        if self.far < self.near:
            raise ParameterError("detection_ranges: far (%g) below near (%g)"
                                 % (self.far, self.near))


class DetectionRanges:
    """near/far per object id (0..60) from a ``detection_ranges`` mapping."""

    def __init__(self, entries: Optional[Mapping[str, Mapping[str, float]]] = None,
                 rates: Optional[Mapping[str, float]] = None, blur_rate=None):
        self.default_rate, self.rate_by_id = self._rates(rates)
        if blur_rate is None:
            blur_rate = math.inf
        if not _real(blur_rate) or not blur_rate > 0.0:
            raise ParameterError("detection_blur: rate must be a number > 0 [rad/s] (.inf: "
                                 "no blur), got %r" % (blur_rate,))
        self.blur_rate = float(blur_rate)
        entries = dict(entries or {})
        default = entries.pop("default", {"near": math.inf, "far": math.inf})
        self.default = self._entry("default", default)
        objs = vocab.objects()
        self.by_id: Dict[int, ClassRange] = {}
        for name, fields in entries.items():
            try:
                oid = objs.object_id(str(name))
            except vocab.UnknownNameError as err:
                raise ParameterError("detection_ranges: %s" % err) from None
            self.by_id[oid] = self._entry(name, fields)

    @staticmethod
    def _rates(rates) -> "tuple[float, Dict[int, float]]":
        if rates is None:
            return 1.0, {}
        if not isinstance(rates, Mapping):
            raise ParameterError("detection_rates: expected a mapping of class -> rate, "
                                 "got %r" % (rates,))
        rates = dict(rates)
        out: Dict[int, float] = {}
        default = 1.0
        objs = vocab.objects()
        for name, v in rates.items():
            if not _real(v) or not 0.0 < v <= 1.0:
                raise ParameterError("detection_rates: %s must be a number in (0, 1], got "
                                     "%r" % (name, v))
            if name == "default":
                default = float(v)
                continue
            try:
                out[objs.object_id(str(name))] = float(v)
            except vocab.UnknownNameError as err:
                raise ParameterError("detection_rates: %s" % err) from None
        return default, out

    def rate(self, object_id: int) -> float:
        """Per-image detection probability of the class at full range weight."""
        return self.rate_by_id.get(int(object_id), self.default_rate)

    @staticmethod
    def _entry(name: str, fields) -> ClassRange:
        if not isinstance(fields, Mapping) or set(fields) != {"near", "far"}:
            raise ParameterError("detection_ranges: %r needs exactly near and far, got %r"
                                 % (name, fields))
        return ClassRange(fields["near"], fields["far"])

    @classmethod
    def load(cls, path: Optional[str] = None) -> "DetectionRanges":
        path = path or config_path("detection_ranges.yaml")
        doc = load_yaml(path)        # ParameterError for unreadable, non-YAML, non-mapping
        section = doc.get("detection_ranges")
        if not isinstance(section, Mapping):
            raise ParameterError("%s: no 'detection_ranges' dictionary" % path)
        blur = doc.get("detection_blur")
        if blur is not None and (not isinstance(blur, Mapping) or set(blur) != {"rate"}):
            raise ParameterError("%s: detection_blur needs exactly rate, got %r"
                                 % (path, blur))
        return cls(section, doc.get("detection_rates"),
                   None if blur is None else blur["rate"])

    def of(self, object_id: int) -> ClassRange:
        return self.by_id.get(int(object_id), self.default)

    def blur(self, turn_rate: float) -> float:
        """:func:`blur_weight` at this file's ``detection_blur`` rate."""
        return blur_weight(turn_rate, self.blur_rate)

    def weight(self, object_id: int, d) -> np.ndarray:
        r = self.of(object_id)
        return range_weight(d, r.near, r.far)


def kernel_ranges(r: ClassRange, full_range: float, max_range: float):
    """(full, max) range of the figure 5.19 kernel for a class: P(det) 1 up to the
    smaller of the kernel's full range and the class' ``near``, 0 beyond the smaller of
    the camera range and the class' ``far``."""
    top = min(max_range, r.far)
    return min(full_range, r.near, top), top


def coverage_range(r: ClassRange, seen_range: float, camera_range: float):
    """(range, behind) [m] of the search's border coverage for a class (Eq. 5.35's
    counters, the seen maps of fig. 5.21). The thesis cuts the seen maps at 2.2 m of the
    camera's 3.5 m because "not the border is of interest, but the area behind the
    border" (6.7.4): a border cell is viewed once the point 3.5 - 2.2 = 1.3 m behind it
    was in view. The seen maps here reach the class' detection range, min(far, camera
    range), and look that share of it behind the border, range * (1 - seen_range /
    camera_range): (3.5, 1.3) for a class seen as far as the camera, (1.6, 0.59) for a
    spoon. A spoon's table edge seen from 1.6 m is not searched for a spoon."""
    view = min(r.far, camera_range)
    return view, view * max(0.0, 1.0 - seen_range / camera_range)
