"""Local controller: pure pursuit of the global path by a unicycle within limits.

Every control period the robot is projected onto the path, a carrot ``lookahead_distance``
further along it is pursued on the arc through it (curvature 2 sin(alpha) / L), speeds are
capped by ``max_vel_x``, by ``max_vel_theta`` / curvature (so a turn never needs more than
the rotation limit, thesis 6.4) and by the stopping profile sqrt(2 a s) to the goal; the
command then changes from the previous one by at most ``acc_lim * dt``. A heading error
above ``rotate_in_place_angle`` turns the robot on the spot first. At the goal position
(``xy_goal_tolerance``, latched) it turns to the goal yaw (``yaw_goal_tolerance``).

Before moving it checks the path ahead (``obstacle_check_distance``) against the latest
scan points: a point closer than the robot radius to the path means BLOCKED: it brakes
and the navigator re-plans around the obstacle. It also checks the command itself: the
arc the robot would drive before it could stop (``v / acc_lim_x`` plus one period) must
not bring it nearer than ``robot_radius + motion_clearance`` to a point, unless it is
moving away from it; such a command is replaced by an arc to a carrot nearer along the
path (half the lookahead, halved again down to one path step) whose stopping arc is safe,
else by a turn on the spot towards the nearest carrot, else by braking (the pursuit near
the goal can swing the robot past the path's end, towards a wall the path kept clear of;
after a turn into a narrow door its arc cuts towards the jamb, where braking alone held
the robot until the goal was aborted). That check
also takes ``map_points``, the map's obstacle cells near the robot: a chair back or table
top the LIDAR passes under is in the map (the camera's 3D map projected), not in the scan,
and the camera no longer sees it from close by.
"""
from __future__ import annotations

import dataclasses
import enum
import math
from typing import Optional

import numpy as np

from active_object_search.core.geometry import Pose2D, point_segment_distances, wrap_angle
from active_object_search.core.params import param


@dataclasses.dataclass(frozen=True)
class ControllerOptions:
    max_vel_x: float = param(0.4, "m/s", lo=0.0, lo_open=True,
                             doc="Kobuki max is 0.7 m/s, not used at full speed (5.2)")
    max_vel_theta: float = param(0.5, "rad/s", lo=0.0, lo_open=True, section="6.4",
                                 doc="sharp images need <= 0.5 rad/s")
    min_in_place_vel_theta: float = param(0.1, "rad/s", lo=0.0)
    acc_lim_x: float = param(0.5, "m/s^2", lo=0.0, lo_open=True)
    acc_lim_theta: float = param(1.0, "rad/s^2", lo=0.0, lo_open=True)
    xy_goal_tolerance: float = param(0.1, "m", lo=0.0, lo_open=True)
    yaw_goal_tolerance: float = param(0.1, "rad", lo=0.0, lo_open=True)
    latch_xy_goal_tolerance: bool = param(True)
    lookahead_distance: float = param(0.4, "m", lo=0.0, lo_open=True)
    rotate_in_place_angle: float = param(0.8, "rad", lo=0.0, hi=math.pi)
    heading_gain: float = param(2.0, "1/s", lo=0.0, lo_open=True)
    obstacle_check_distance: float = param(0.8, "m", lo=0.0)
    obstacle_clearance: float = param(0.0, "m", lo=0.0,
                                      doc="margin added to the robot radius in the check")
    motion_clearance: float = param(0.03, "m", lo=0.0,
                                    doc="margin added to the robot radius in the check "
                                    "of the stopping arc of each command")


#: when the pursuit's arc is unsafe: carrots down to this distance along the path (one
#: step of the published plan) are tried, and the robot turns on the spot towards the
#: nearest one when its heading is off it by more than this angle (rad)
BACK_TO_PATH_STEP = 0.05
BACK_TO_PATH_ANGLE = 0.1


class ControlState(enum.Enum):
    FOLLOWING = "following"
    ROTATING = "rotating in place"
    ROTATING_TO_GOAL = "rotating to the goal orientation"
    BLOCKED = "blocked"
    REACHED = "reached"


@dataclasses.dataclass(frozen=True)
class Command:
    v: float
    w: float
    state: ControlState


def limit_acceleration(target: float, previous: float, acc: float, dt: float) -> float:
    """``target`` clipped to ``previous +- acc * dt``."""
    step = acc * max(dt, 0.0)
    return float(min(max(target, previous - step), previous + step))


def stopping_speed(distance: float, acc: float) -> float:
    """Highest speed from which braking at ``acc`` stops within ``distance``: sqrt(2 a d)."""
    return math.sqrt(2.0 * acc * max(distance, 0.0))


def distance_to_polyline(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance of each of (N, 2) ``points`` to the polyline ``poly`` (M, 2)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    poly = np.asarray(poly, dtype=float).reshape(-1, 2)
    if poly.shape[0] == 1:
        return np.hypot(pts[:, 0] - poly[0, 0], pts[:, 1] - poly[0, 1])
    return point_segment_distances(pts, poly[:-1], poly[1:])[0].min(axis=1)


class PathFollower:
    """Follows one path (a polyline in the map frame) to a goal yaw."""

    def __init__(self, options: ControllerOptions, robot_radius: float) -> None:
        self.options = options
        self.robot_radius = robot_radius
        self.path = np.zeros((0, 2))
        self.goal_yaw = 0.0
        self.v = 0.0
        self.w = 0.0
        self.progress = 0.0
        self.latched = False
        self._s = np.zeros(1)

    def set_path(self, path: np.ndarray, goal_yaw: float, reset_progress: bool = True) -> None:
        pts = np.asarray(path, dtype=float).reshape(-1, 2)
        if pts.shape[0] == 0:
            raise ValueError("PathFollower.set_path: empty path")
        self.path = pts
        self.goal_yaw = float(goal_yaw)
        self._s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
        self.progress = 0.0
        if reset_progress:
            self.latched = False

    def reset_velocity(self, v: float = 0.0, w: float = 0.0) -> None:
        self.v, self.w = float(v), float(w)

    @property
    def length(self) -> float:
        return float(self._s[-1])

    def _point_at(self, s: float) -> np.ndarray:
        s = min(max(s, 0.0), self.length)
        return np.array([np.interp(s, self._s, self.path[:, 0]),
                         np.interp(s, self._s, self.path[:, 1])])

    def _project(self, xy: np.ndarray) -> float:
        """Arc length of the closest path point, searched from 0.5 m behind the last
        projection to 2 m ahead of it (so a path crossing itself is not skipped)."""
        if self.path.shape[0] == 1:
            return 0.0
        a, b = self.path[:-1], self.path[1:]
        ab = b - a
        l2 = np.maximum(np.sum(ab * ab, axis=1), 1e-18)
        t = np.clip(np.sum((xy - a) * ab, axis=1) / l2, 0.0, 1.0)
        d = np.hypot(*(a + t[:, None] * ab - xy).T)
        s = self._s[:-1] + t * np.sqrt(l2)
        window = (self._s[1:] >= self.progress - 0.5) & (self._s[:-1] <= self.progress + 2.0)
        d = np.where(window, d, np.inf)
        k = int(np.argmin(d))
        return float(s[k])

    def path_ahead(self, s_from: float, distance: float, step: float = 0.05) -> np.ndarray:
        s = np.append(np.arange(s_from, min(s_from + distance, self.length), step),
                      min(s_from + distance, self.length))
        return np.stack([np.interp(s, self._s, self.path[:, 0]),
                         np.interp(s, self._s, self.path[:, 1])], axis=1)

    def blocked(self, pose: Pose2D, obstacles: Optional[np.ndarray]) -> bool:
        """Whether a scan point lies within the robot radius of the path ahead."""
        if obstacles is None or len(obstacles) == 0:
            return False
        ahead = self.path_ahead(self.progress, self.options.obstacle_check_distance)
        # from the robot to its projection, then along the path
        poly = np.vstack([[pose.x, pose.y], ahead])
        near = distance_to_polyline(obstacles, poly)
        return bool(np.any(near < self.robot_radius + self.options.obstacle_clearance))

    def arc_unsafe(self, pose: Pose2D, v: float, w: float, dt: float,
                   obstacles: Optional[np.ndarray]) -> bool:
        """Whether driving (v, w) until the robot could stop (v / acc_lim_x + dt) brings
        it nearer than robot_radius + motion_clearance to an obstacle point and nearer
        than it is now."""
        if obstacles is None or len(obstacles) == 0 or v <= 1e-6:
            return False
        o = self.options
        horizon = v / o.acc_lim_x + max(dt, 0.1)
        reach = v * horizon
        xy = np.array([pose.x, pose.y])
        d_now = np.hypot(*(obstacles - xy).T)
        near = d_now < reach + self.robot_radius + o.motion_clearance + 0.05
        if not near.any():
            return False
        pts = obstacles[near]
        t = np.linspace(0.0, horizon, 8)[1:]
        # distance travelled under braking from v at acc_lim_x (v t - a t^2 / 2, capped)
        s = np.minimum(v * t - 0.5 * o.acc_lim_x * t * t, v * v / (2.0 * o.acc_lim_x))
        s = np.maximum(s, 0.0) + v * max(dt, 0.1) * (t > 0)   # one period at v first
        heading = pose.theta + (w / v) * s if abs(w) > 1e-9 else np.full_like(s, pose.theta)
        if abs(w) > 1e-9:
            r = v / w
            px = pose.x + r * (np.sin(heading) - math.sin(pose.theta))
            py = pose.y - r * (np.cos(heading) - math.cos(pose.theta))
        else:
            px = pose.x + s * math.cos(pose.theta)
            py = pose.y + s * math.sin(pose.theta)
        d_pred = np.hypot(px[:, None] - pts[None, :, 0], py[:, None] - pts[None, :, 1]).min()
        limit = self.robot_radius + o.motion_clearance
        return bool(d_pred < limit and d_pred < d_now[near].min() - 1e-3)

    def _limit(self, v_t: float, w_t: float, dt: float, state: ControlState) -> Command:
        o = self.options
        self.v = limit_acceleration(v_t, self.v, o.acc_lim_x, dt)
        self.w = limit_acceleration(w_t, self.w, o.acc_lim_theta, dt)
        return Command(self.v, self.w, state)

    def _stop(self, w0: float, dt: float, state: ControlState = ControlState.BLOCKED
              ) -> Command:
        """Emergency stop: forward speed 0 at once (the base brakes at its own limit),
        the turn rate within acc_lim_theta."""
        self.v = 0.0
        self.w = limit_acceleration(0.0, w0, self.options.acc_lim_theta, dt)
        return Command(0.0, self.w, state)

    def brake(self, dt: float, state: ControlState = ControlState.BLOCKED) -> Command:
        return self._limit(0.0, 0.0, dt, state)

    def compute(self, pose: Pose2D, dt: float,
                obstacles: Optional[np.ndarray] = None,
                map_points: Optional[np.ndarray] = None) -> Command:
        """The next velocity command; ``obstacles`` (N, 2) scan points in the map frame,
        ``map_points`` (M, 2) the map's obstacle cells near the robot (the stopping-arc
        check only: the path was planned clear of them)."""
        o = self.options
        xy = np.array([pose.x, pose.y])
        goal = self.path[-1]
        dist_goal = float(np.hypot(*(goal - xy)))
        arc_points = obstacles
        if map_points is not None and len(map_points):
            arc_points = map_points if obstacles is None or not len(obstacles) else \
                np.vstack([obstacles, map_points])
        if self.latched or dist_goal <= o.xy_goal_tolerance:
            self.latched = o.latch_xy_goal_tolerance
            w0 = self.w
            cmd = self._rotate_to_goal(pose, dt)
            if self.arc_unsafe(pose, cmd.v, cmd.w, dt, arc_points):   # still rolling on
                cmd = self._stop(w0, dt, cmd.state)
            return cmd
        self.progress = self._project(xy)
        if self.blocked(pose, obstacles):
            return self.brake(dt)
        remaining = self.length - self.progress
        alpha, v_t, kappa = self._pursuit(pose, o.lookahead_distance, remaining, dist_goal)
        if abs(alpha) > o.rotate_in_place_angle:
            return self._limit(0.0, self._turn_rate(alpha), dt, ControlState.ROTATING)
        v0, w0 = self.v, self.w
        cmd = self._limit(v_t, v_t * kappa, dt, ControlState.FOLLOWING)
        if not self.arc_unsafe(pose, cmd.v, cmd.w, dt, arc_points):
            return cmd
        # The pursuit's arc cuts towards an obstacle (off the path after a turn, a door
        # jamb ahead): steer back onto the path, which keeps the planner's clearance,
        # with carrots nearer along it, and turn on the spot towards the nearest one
        # when no arc to them is safe either; stop only when already facing it.
        for lookahead in self._back_lookaheads():
            alpha, v_t, kappa = self._pursuit(pose, lookahead, remaining, dist_goal)
            if abs(alpha) > o.rotate_in_place_angle:
                continue
            self.v, self.w = v0, w0
            cmd = self._limit(v_t, v_t * kappa, dt, ControlState.FOLLOWING)
            if not self.arc_unsafe(pose, cmd.v, cmd.w, dt, arc_points):
                return cmd
        self.v, self.w = v0, w0
        if abs(alpha) > BACK_TO_PATH_ANGLE:
            self.v = 0.0      # at once, as _stop: the base brakes at its own limit
            self.w = limit_acceleration(self._turn_rate(alpha), w0, o.acc_lim_theta, dt)
            return Command(0.0, self.w, ControlState.ROTATING)
        return self._stop(w0, dt)

    def _back_lookaheads(self):
        """Carrot distances tried when the pursuit's arc is unsafe: halving the
        lookahead down to one path step (0.05 m), nearest last."""
        out, lookahead = [], self.options.lookahead_distance / 2.0
        while lookahead > BACK_TO_PATH_STEP:
            out.append(lookahead)
            lookahead /= 2.0
        return out + [BACK_TO_PATH_STEP]

    def _pursuit(self, pose: Pose2D, lookahead: float, remaining: float, dist_goal: float):
        """(heading error to the carrot ``lookahead`` along the path, speed, curvature)
        of the pure-pursuit arc through it."""
        o = self.options
        xy = np.array([pose.x, pose.y])
        carrot = self._point_at(self.progress + lookahead)
        if remaining < lookahead or float(np.hypot(*(carrot - xy))) < 1e-6:
            carrot = self.path[-1]
        to = carrot - xy
        ld = max(float(np.hypot(*to)), 1e-6)
        alpha = wrap_angle(math.atan2(to[1], to[0]) - pose.theta)
        kappa = 2.0 * math.sin(alpha) / ld
        v_t = min(o.max_vel_x, stopping_speed(max(remaining, dist_goal), 0.8 * o.acc_lim_x))
        if abs(kappa) > 1e-9:
            v_t = min(v_t, o.max_vel_theta / abs(kappa))
        return alpha, v_t, kappa

    def _turn_rate(self, alpha: float) -> float:
        o = self.options
        return math.copysign(min(o.max_vel_theta, max(o.min_in_place_vel_theta,
                                                      o.heading_gain * abs(alpha))), alpha)

    def _rotate_to_goal(self, pose: Pose2D, dt: float) -> Command:
        o = self.options
        err = wrap_angle(self.goal_yaw - pose.theta)
        if abs(err) <= o.yaw_goal_tolerance:
            cmd = self._limit(0.0, 0.0, dt, ControlState.ROTATING_TO_GOAL)
            if abs(self.v) < 1e-3 and abs(self.w) < 1e-3:
                return Command(0.0, 0.0, ControlState.REACHED)
            return cmd
        speed = stopping_speed(abs(err) - 0.5 * o.yaw_goal_tolerance, 0.8 * o.acc_lim_theta)
        speed = min(o.max_vel_theta, max(o.min_in_place_vel_theta, speed))
        return self._limit(0.0, math.copysign(speed, err), dt, ControlState.ROTATING_TO_GOAL)
