"""Why a search episode did not find its object (issue "search in real homes", item 3).

ROS-free. The evidence is what an episode leaves behind: its result row (outcome, message,
``detections``), its ground-truth trajectory (``trajectory.csv``: position and heading in
the world, recorded by the evaluation only) and the world. From the trajectory this module
finds when an object of the searched class was first inside the main camera's view cone
and depth range with a free line of sight (the oracle's test, ``oracle.visible_from``, at
the robot's recorded heading) and whether the robot ever stood in the room of the
setting's target. One reason per failed episode, the first that applies:

========================== ==============================================================
``crash``                  the stack ended or never came up (``crashed``,
                           ``launch_failed``)
``wrong position``         a find reported farther than the found radius from every object
                           of the class
``navigation failure``     the search was aborted for another cause than its time limit
                           (a doorway or a goal the navigation could not reach)
``wrong room order``       the time limit (sim or wall) came before the robot ever entered
                           the target's room
``time limit``             the time limit came after the robot had been in that room
``object never in view``   the search ended (every room searched) without the object ever
                           in the camera's view
``seen but not detected``  it was in view, and no image gave the class 0.3 or more
``detected, not confirmed`` images gave the class 0.3 or more within the found radius
                           of the object (``detections_near``; a detection elsewhere is
                           a false positive or a similar class' share), and the search
                           did not conclude a find
========================== ==============================================================
"""
from __future__ import annotations

import math
from typing import Dict, Mapping, Optional, Sequence

import numpy as np

from active_object_search.evaluation.oracle import object_samples, visible_from

REASONS = ("crash", "wrong position", "navigation failure", "wrong room order",
           "time limit", "object never in view", "seen but not detected",
           "detected, not confirmed")
LIMIT_OUTCOMES = ("wall_timeout",)
CRASH_OUTCOMES = ("crashed", "launch_failed")


def hit_time_limit(row: Mapping) -> bool:
    """The episode ran into a sim or wall time limit (the planner's abort message names
    the sim one: "time limit of X s sim time reached")."""
    return (row.get("outcome") in LIMIT_OUTCOMES
            or (row.get("outcome") == "aborted"
                and "time limit" in str(row.get("message", ""))))


def first_in_view(world, scene, camera, object_class: str, stamps: Sequence[float],
                  xy: np.ndarray, yaws: Sequence[float], step_s: float = 0.5) -> float:
    """[s] from the first pose to the first one (poses at least ``step_s`` apart) from
    which an object of ``object_class`` is in the camera's view; inf if none was, nan if
    the trajectory has no headings."""
    objs = [o for o in world.objects if o.coco_class == object_class]
    stamps = np.asarray(stamps, dtype=float)
    yaws = np.asarray(yaws, dtype=float)
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    if len(stamps) == 0 or not objs:
        return math.inf
    keep, last = [], -math.inf
    for i, t in enumerate(stamps):
        if t - last >= step_s and math.isfinite(yaws[i]):
            keep.append(i)
            last = t
    if not keep:
        return math.nan if not np.isfinite(yaws).any() else math.inf
    idx = np.array(keep)
    seen = np.zeros(len(idx), dtype=bool)
    for o in objs:
        samples = object_samples(np.asarray(o.center, dtype=float), o.size, float(o.yaw))
        ok, _ = visible_from(scene, camera, scene.owner_index(o.name), samples, xy[idx],
                             yaws[idx])
        seen |= ok
    if not seen.any():
        return math.inf
    return float(stamps[idx[np.argmax(seen)]] - stamps[0])


def entered_room(world, room: Optional[str], xy: np.ndarray) -> bool:
    """Whether any trajectory position lies in the world room ``room``."""
    if room is None or len(xy) == 0:
        return False
    names = [r.name for r in world.rooms]
    if room not in names:
        return False
    return bool((world.room_index_at(np.asarray(xy).reshape(-1, 2)) == names.index(room))
                .any())


def _count(value) -> int:
    """A count from a row (an int, a float from a CSV, nan or '' for none)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return 0
    return int(v) if math.isfinite(v) else 0


def _detected(row: Mapping) -> bool:
    """Images gave the class 0.3 or more near the object (``detections_near``, within
    the found radius); a row without a known ``detections_near`` (older CSVs, or
    detections that could not be placed) falls back to ``detections`` anywhere."""
    near = row.get("detections_near")
    try:
        known = near is not None and near != "" and math.isfinite(float(near))
    except (TypeError, ValueError):
        known = False
    return _count(near) > 0 if known else _count(row.get("detections")) > 0


def failure_reason(row: Mapping, in_view_s: float, target_room_entered: bool) -> str:
    """The one-line reason of an episode that did not find its object ('' for a find);
    ``in_view_s`` from :func:`first_in_view` (inf: never in view; nan: unknown)."""
    outcome = row.get("outcome", "")
    if _count(row.get("found")):
        return ""
    if outcome in CRASH_OUTCOMES:
        return "crash"
    if outcome == "wrong_position":
        return "wrong position"
    if hit_time_limit(row):
        return "time limit" if target_room_entered else "wrong room order"
    if outcome == "aborted":
        return "navigation failure"
    if _detected(row) or _count(row.get("high_confidence")) > 0:
        return "detected, not confirmed"
    if math.isinf(in_view_s):
        return "object never in view"
    if math.isnan(in_view_s):
        return "not detected (view unknown)"
    return "seen but not detected"


def reason_table(rows: Sequence[Mapping]) -> str:
    """Markdown table of the failed episodes' reasons, per strategy."""
    strategies = sorted({str(r["strategy"]) for r in rows})
    counts: Dict[str, Dict[str, int]] = {}
    for r in rows:
        reason = r.get("reason") or ""
        if not reason:
            continue
        counts.setdefault(reason, {}).setdefault(str(r["strategy"]), 0)
        counts[reason][str(r["strategy"])] += 1
    order = [x for x in REASONS if x in counts] + sorted(set(counts) - set(REASONS))
    lines = ["| reason | " + " | ".join(strategies) + " |",
             "|---|" + "---|" * len(strategies)]
    for reason in order:
        lines.append("| %s | %s |" % (reason, " | ".join(
            str(counts[reason].get(s, 0)) for s in strategies)))
    if not order:
        lines.append("| (no failed episode) |" + " |" * len(strategies))
    return "\n".join(lines)
