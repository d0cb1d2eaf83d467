"""Move through doorway (thesis 5.7.1, 6.7.1, figures 5.15, 6.10).

A doorway pose faces out of the room it is expressed in. The goals are ``distance`` in
front of the doorway facing it (STARTED), ``distance`` behind it with the same heading
(FIRST_GOAL_REACHED), and, after the map switch, the same place in the new room's frame:
``distance`` in front of the new room's doorway pose, heading flipped, i.e. away from the
doorway into the new room (OTHER_ROOM_REACHED). When a goal is not accessible, goals
shifted sideways (parallel to the doorway, the blue lines of figure 6.10) are tried,
nearest first. The doorway is tracked by id; a room switch re-expresses it with the
transform of Eq. 5.16 and flips it so it faces out of the new room.
"""
from __future__ import annotations

import enum
import math
from typing import Callable, Dict, Iterable, Optional

import numpy as np

from active_object_search.core.geometry import T_FLIP, Pose2D, compose, wrap_angle


class DoorwayState(enum.Enum):
    STARTED = "STARTED"
    FIRST_GOAL_REACHED = "FIRST_GOAL_REACHED"
    OTHER_ROOM_REACHED = "OTHER_ROOM_REACHED"
    FINISHED = "FINISHED"


def preferred_goal(door: Pose2D, state: DoorwayState, distance: float) -> Pose2D:
    """The unshifted goal of ``state`` for ``door`` (in the door's current frame)."""
    if state == DoorwayState.STARTED:
        return compose(door, Pose2D(-distance, 0.0, 0.0))
    if state == DoorwayState.FIRST_GOAL_REACHED:
        return compose(door, Pose2D(distance, 0.0, 0.0))
    if state == DoorwayState.OTHER_ROOM_REACHED:
        return compose(door, Pose2D(-distance, 0.0, math.pi))
    raise ValueError("no goal in state %s" % state.value)


def shifted_goals(goal: Pose2D, step: float, max_shift: float) -> Iterable[Pose2D]:
    """``goal``, then goals moved sideways by +-step, +-2 step, ... up to ``max_shift``."""
    yield goal
    if step <= 0.0:
        return
    side_x, side_y = -math.sin(goal.theta), math.cos(goal.theta)
    k = 1
    while k * step <= max_shift + 1e-9:
        for sign in (1.0, -1.0):
            s = sign * k * step
            yield Pose2D(goal.x + s * side_x, goal.y + s * side_y, goal.theta)
        k += 1


def reexpress_doorway(door_old: Pose2D, old_to_new: Pose2D) -> Pose2D:
    """The doorway in the new room's frame, facing out of the new room: with
    ``old_to_new`` = P_D_new T_flip P_D_old^-1 (Eq. 5.16), old_to_new * P_D_old * T_flip
    = P_D_new."""
    return compose(compose(old_to_new, door_old), T_FLIP)


class DoorwayTask:
    """The state machine of 6.7.1 without ROS: feed it doorway updates, reached goals
    and room switches; ask it for the goal to send."""

    def __init__(self, door: Pose2D, doorway_id: int, distance: float, shift_step: float,
                 max_shift: float) -> None:
        self.door = door
        self.doorway_id = doorway_id
        self.distance = distance
        self.shift_step = shift_step
        self.max_shift = max_shift
        self.state = DoorwayState.STARTED
        self.switched = False

    def goal(self, accessible: Optional[Callable[[Pose2D], bool]] = None) -> Optional[Pose2D]:
        """The first accessible goal of the current state (preferred, then shifted), or
        None when no candidate is accessible; every candidate counts as accessible when
        no test is given. None in FINISHED."""
        for cand in self.candidates():
            if accessible is None or accessible(cand):
                return cand
        return None

    def candidates(self) -> list:
        """Every goal candidate of the current state, in the order goal() tries them."""
        if self.state == DoorwayState.FINISHED:
            return []
        return list(shifted_goals(preferred_goal(self.door, self.state, self.distance),
                                  self.shift_step, self.max_shift))

    def at_approach(self, robot: Pose2D) -> bool:
        """Whether the robot already stands where the STARTED goal would bring it: in
        front of the doorway (its near side) and no farther than ``distance`` from it,
        within ``distance`` of its centre line. A start pose in a small room (a 0.75 m
        deep restroom of a real home) can stand 0.25 m from its door with no accessible
        approach goal left between the robot and the wall; such a robot goes on to the
        goal behind the doorway (:meth:`skip_approach`). Only in STARTED."""
        if self.state != DoorwayState.STARTED:
            return False
        c, s = math.cos(self.door.theta), math.sin(self.door.theta)
        dx, dy = robot.x - self.door.x, robot.y - self.door.y
        ahead, side = c * dx + s * dy, -s * dx + c * dy   # the robot in the door's frame
        return -self.distance - 1e-9 <= ahead <= 0.0 and abs(side) <= self.distance

    def skip_approach(self, robot: Pose2D) -> bool:
        """In STARTED with the robot :meth:`at_approach`: the approach goal counts as
        reached (FIRST_GOAL_REACHED); returns whether it did."""
        if not self.at_approach(robot):
            return False
        self.state = DoorwayState.FIRST_GOAL_REACHED
        return True

    def update_doorway(self, door: Pose2D) -> None:
        """A new estimate of the tracked doorway in the current room frame."""
        self.door = door

    def goal_reached(self) -> DoorwayState:
        """The current goal was reached: advance. Behind the doorway without a switch the
        task ends (no mapping node switching rooms, e.g. one-room maps)."""
        if self.state == DoorwayState.STARTED:
            self.state = DoorwayState.FIRST_GOAL_REACHED
        elif self.state in (DoorwayState.FIRST_GOAL_REACHED,
                            DoorwayState.OTHER_ROOM_REACHED):
            self.state = DoorwayState.FINISHED
        return self.state

    def room_switched(self, old_to_new: Pose2D) -> DoorwayState:
        """The map switched rooms (``/mapping/room_transition``): the doorway follows
        into the new frame; the goal becomes the one of OTHER_ROOM_REACHED."""
        self.door = reexpress_doorway(self.door, old_to_new)
        self.switched = True
        if self.state != DoorwayState.FINISHED:
            self.state = DoorwayState.OTHER_ROOM_REACHED
        return self.state


def goal_changed(a: Optional[Pose2D], b: Optional[Pose2D], distance: float,
                 angle: float) -> bool:
    """Whether goal ``b`` differs "noteworthy" from ``a`` (6.7.1): farther than
    ``distance`` or turned more than ``angle`` [rad]."""
    if a is None or b is None:
        return a is not b
    return (math.hypot(a.x - b.x, a.y - b.y) > distance
            or abs(wrap_angle(a.theta - b.theta)) > angle)


def match_doorway(doorways: Dict[int, Pose2D], pose: Pose2D,
                  max_distance: float) -> Optional[int]:
    """Id of the doorway nearest to ``pose`` within ``max_distance``, None when none is
    (the task's doorway at the start; the followed doorway again after a room switch,
    since doorway ids are per room)."""
    best = None
    for i, d in doorways.items():
        dist = math.hypot(d.x - pose.x, d.y - pose.y)
        if dist <= max_distance and (best is None or dist < best[0]):
            best = (dist, i)
    return None if best is None else best[1]


def no_goal_report(task: "DoorwayTask", grid, blocked, failed=(),
                   near_failed: float = 0.0) -> str:
    """Why ``task`` found no goal on ``grid`` (a navigation GridMap) with ``blocked`` the
    (rows, cols) mask of cells within the robot's radius of an obstacle: the doorway, the
    preferred goal, the map's extent, and how many candidates lay outside it, on blocked
    cells, or within ``near_failed`` of a failed goal (for the abort message and the log).
    The map's extent is that of its first and last cell centres (axis-aligned maps)."""
    cands = task.candidates()
    outside = on_blocked = beside_failed = 0
    for c in cands:
        if any(math.hypot(c.x - f.x, c.y - f.y) < near_failed for f in failed):
            beside_failed += 1
            continue
        rc = grid.world_to_cell(np.array([[c.x, c.y]]))[0]
        if not grid.inside(rc.reshape(1, 2))[0]:
            outside += 1
        elif blocked[rc[0], rc[1]]:
            on_blocked += 1
    rows, cols = grid.shape
    corners = grid.cell_to_world(np.array([[0, 0], [rows - 1, cols - 1]]))
    first = cands[0] if cands else None
    return ("doorway (%.2f, %.2f, %.0f deg), goal %s, map cells x %.2f..%.2f y %.2f..%.2f: "
            "%d candidates, %d outside the map, %d near an obstacle, %d beside a failed goal"
            % (task.door.x, task.door.y, math.degrees(task.door.theta),
               "none" if first is None else "(%.2f, %.2f)" % (first.x, first.y),
               min(corners[:, 0]), max(corners[:, 0]), min(corners[:, 1]), max(corners[:, 1]),
               len(cands), outside, on_blocked, beside_failed))
