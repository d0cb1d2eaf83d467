"""The navigation state machine the move_base server drives (ROS-free).

The node feeds it maps, scans and robot poses and calls :meth:`Navigator.step` at
``controller_frequency``; it returns the velocity command and the goal's outcome. Time is
passed in (sim time in the node, a counter in tests).

A goal is checked against the *static* map first: outside the map, in an obstacle, closer
to one than the robot radius, in unknown space (unless ``allow_unknown``) or not connected
to the robot is ABORTED at once with a status text saying so. A goal that the scan
obstacles cut off is re-planned, and after ``planner_patience`` (or ``controller_patience``
of a blocked path, or ``oscillation_timeout`` without moving ``oscillation_distance``) the
recovery behaviours run in order; ABORTED when they are used up.
"""
from __future__ import annotations

import dataclasses
import enum
import math
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

from active_object_search.core.geometry import Pose2D
from active_object_search.core.params import ParameterError, param
from active_object_search.navigation import path as pathlib
from active_object_search.navigation.controller import (Command, ControllerOptions,
                                                         ControlState, PathFollower)
from active_object_search.navigation.costmap import INSCRIBED, LETHAL, Costmap, CostmapOptions
from active_object_search.navigation.grid import GridMap
from active_object_search.navigation.planner import (GridPlanner, NavigationFunction,
                                                      PlanError, PlannerOptions,
                                                      cell_multiplier)
from active_object_search.navigation.recovery import (BackupRecovery, ClearRecovery,
                                                       RecoveryBehavior, RecoveryOptions,
                                                       RotateRecovery)


@dataclasses.dataclass(frozen=True)
class ServerOptions:
    controller_frequency: float = param(10.0, "Hz", lo=0.0, lo_open=True)
    planner_frequency: float = param(1.0, "Hz", lo=0.0, doc="periodic re-plans while "
                                     "driving (0: only on new goal, map, blockage)")
    planner_patience: float = param(3.0, "s", lo=0.0)
    controller_patience: float = param(5.0, "s", lo=0.0)
    oscillation_timeout: float = param(20.0, "s", lo=0.0, doc="0 disables")
    oscillation_distance: float = param(0.2, "m", lo=0.0)
    scan_timeout: float = param(1.0, "s", lo=0.0, lo_open=True,
                                doc="older scans are not used for the path check")
    path_spacing: float = param(0.05, "m", lo=0.0, lo_open=True,
                                doc="spacing of the published plan's poses")


@dataclasses.dataclass(frozen=True)
class NavigationOptions:
    server: ServerOptions = ServerOptions()
    costmap: CostmapOptions = CostmapOptions()
    planner: PlannerOptions = PlannerOptions()
    controller: ControllerOptions = ControllerOptions()
    recovery: RecoveryOptions = RecoveryOptions()


def merge_overrides(sections: Dict[str, Any], flat: Dict[str, Any]) -> Dict[str, Any]:
    """YAML sections of NavigationOptions with flat ``name: value`` overrides (private
    ROS parameters such as ``max_vel_x``) put into the section that declares the name.
    Unknown names raise ParameterError naming them."""
    out = {k: dict(v or {}) for k, v in sections.items()}
    owners = {f.name: section for section, cls in _SECTION_TYPES.items()
              for f in dataclasses.fields(cls)}
    unknown = sorted(set(flat) - set(owners))
    if unknown:
        raise ParameterError("navigation: unknown parameter(s) %s; known: %s"
                             % (", ".join(unknown), ", ".join(sorted(owners))))
    for name, value in flat.items():
        out.setdefault(owners[name], {})[name] = value
    return out


_SECTION_TYPES = {"server": ServerOptions, "costmap": CostmapOptions,
                  "planner": PlannerOptions, "controller": ControllerOptions,
                  "recovery": RecoveryOptions}


class Outcome(enum.Enum):
    IDLE = "idle"
    ACTIVE = "active"
    SUCCEEDED = "succeeded"
    ABORTED = "aborted"


@dataclasses.dataclass(frozen=True)
class Step:
    v: float
    w: float
    outcome: Outcome
    text: str = ""
    state: str = ""


class _PlanningGrid:
    """A GridPlanner and its per-goal navigation function for one cost grid."""

    def __init__(self, costs: np.ndarray, resolution: float, options: PlannerOptions):
        self.planner = GridPlanner(costs, resolution, options)
        self.multiplier = cell_multiplier(costs, options)
        self.field: Optional[NavigationFunction] = None
        self.goal_cell: Optional[Tuple[int, int]] = None

    def field_for(self, goal_cell) -> NavigationFunction:
        goal_cell = (int(goal_cell[0]), int(goal_cell[1]))
        if self.field is None or self.goal_cell != goal_cell:
            self.field = self.planner.navigation_function(goal_cell)
            self.goal_cell = goal_cell
        return self.field


class Navigator:
    def __init__(self, options: NavigationOptions = NavigationOptions()) -> None:
        self.options = options
        self.costmap: Optional[Costmap] = None
        self.follower = PathFollower(options.controller, options.costmap.robot_radius)
        self._static: Optional[_PlanningGrid] = None
        self._dynamic: Optional[_PlanningGrid] = None
        self._dynamic_version = -1
        self.goal: Optional[Pose2D] = None
        self.outcome = Outcome.IDLE
        self.plan: Optional[np.ndarray] = None   # pruned polyline of the current plan
        self.plan_count = 0
        self._scan_points: Optional[np.ndarray] = None
        self._camera_points: Tuple[Any, np.ndarray] = (None, np.zeros((0, 2)))
        self._scan_time = -math.inf
        # called as on_recovery(pose, why, behaviour) when a recovery starts (tracing a
        # failed goal: move_base_server's ~debug_dir dumps the costmap layers)
        self.on_recovery: Optional[Callable[[Pose2D, str, str], None]] = None
        self._reset_goal_state(0.0)

    # ----------------------------------------------------------------- inputs
    def set_map(self, grid: GridMap) -> None:
        """A new or changed map: costs rebuilt (scan obstacles kept if the geometry is
        unchanged) and the active goal re-planned at the next step."""
        old = self.costmap
        self.costmap = Costmap(grid, self.options.costmap)
        if old is not None and old.grid.same_geometry(grid):
            self.costmap.obstacles.copy_from(old.obstacles)
            self.costmap.invalidate()
        self._static = None
        self._dynamic = None
        self._replan = True
        # the cost-to-goal is measured anew on the new map: re-based at the next step,
        # not counted as progress (SLAM sends a map every second; counting the re-base
        # as progress re-armed the recoveries at "clear" each time and a blocked goal
        # never ended)
        self._rebase_togo = True

    def add_scan(self, sensor_xy, endpoints: np.ndarray, hit: np.ndarray, now: float,
                 camera: Optional[np.ndarray] = None,
                 sensor_yaw: Optional[float] = None) -> None:
        """A scan in the map frame: each beam's end point, ``hit`` False for no return;
        ``camera`` True for the hits the RGB-D camera put into /scan_costmap (kept in
        the costmap until the camera sees the cell free, see ObstacleLayer)."""
        endpoints = np.asarray(endpoints, dtype=float).reshape(-1, 2)
        hit = np.asarray(hit, dtype=bool).reshape(-1)
        good = np.all(np.isfinite(endpoints), axis=1)
        self._scan_points = endpoints[good & hit]
        self._scan_time = now
        if self.costmap is not None:
            cam = None if camera is None else np.asarray(camera, dtype=bool).reshape(-1)[good]
            self.costmap.add_scan(sensor_xy, endpoints[good], hit[good], cam, sensor_yaw)

    def set_goal(self, goal: Pose2D, pose: Pose2D, now: float) -> Step:
        """Start a new goal (replacing any active one); ABORTED at once when the static
        map rules it out."""
        self._reset_goal_state(now)
        self.goal = goal
        self.outcome = Outcome.ACTIVE
        self.follower.latched = False
        if self.costmap is None:
            return self._abort("no map received yet")
        planned, abort = self._try_plan(pose, now)
        if abort is not None:
            return abort
        if not planned:
            self._fail_since = now
            self.plan = None
        return Step(0.0, 0.0, self.outcome, "", "planning")

    def update_goal(self, goal: Pose2D) -> None:
        """The active goal re-expressed (the map frame moved): re-plan."""
        self.goal = goal
        self._replan = True

    def cancel(self) -> None:
        self.goal = None
        self.outcome = Outcome.IDLE
        self.plan = None
        self.follower.reset_velocity()

    # --------------------------------------------------------------- planning
    def _grid(self, with_obstacles: bool) -> _PlanningGrid:
        cm = self.costmap
        assert cm is not None
        if not with_obstacles:
            if self._static is None:
                self._static = _PlanningGrid(cm.costs(False), cm.grid.resolution,
                                             self.options.planner)
            return self._static
        if not cm.obstacles.marked.any():
            return self._grid(False)
        if self._dynamic is None or self._dynamic_version != cm.version:
            self._dynamic = _PlanningGrid(cm.costs(True), cm.grid.resolution,
                                          self.options.planner)
            self._dynamic_version = cm.version
        return self._dynamic

    def compute_plan(self, start: Pose2D, goal: Pose2D,
                     with_obstacles: bool = True) -> np.ndarray:
        """Pruned optimal polyline (N, 2) start -> goal in the map frame; PlanError."""
        if self.costmap is None:
            raise PlanError(PlanError.UNREACHABLE, "no map received yet")
        grid = self.costmap.grid
        pg = self._grid(with_obstacles)
        cells = grid.world_to_cell(np.array([[start.x, start.y], [goal.x, goal.y]]))
        field = pg.field_for(pg.planner.check_goal(cells[1]))
        path_cells, _ = pg.planner.plan(cells[0], cells[1], field)
        rc = path_cells
        togo = field.distance[rc[:, 0], rc[:, 1]] / grid.resolution
        if not np.isfinite(togo[0]):   # start outside the free space: escape cell first
            togo[0] = togo[1] + 1.0 + 1e9
        keep = pathlib.prune(rc, togo, pg.multiplier, pg.planner.ok)
        pts = grid.cell_to_world(rc[keep])
        pts[0] = (start.x, start.y)
        if grid.world_to_cell(np.array([[goal.x, goal.y]]))[0].tolist() == list(field.goal_cell):
            pts[-1] = (goal.x, goal.y)
        return pts

    def make_plan(self, start: Pose2D, goal: Pose2D) -> Tuple[Optional[np.ndarray], str]:
        """(N, 3) x, y, yaw poses every ``path_spacing`` for nav_msgs/GetPlan, or (None,
        why)."""
        try:
            pts = self.compute_plan(start, goal)
        except PlanError as err:
            return None, str(err)
        return self.dense_plan(pts, goal.theta), ""

    def dense_plan(self, pts: np.ndarray, final_yaw: float) -> np.ndarray:
        dense = pathlib.resample(pts, self.options.server.path_spacing)
        return np.column_stack([dense, pathlib.headings(dense, final_yaw)])

    def _plan_to_goal(self, pose: Pose2D, now: float) -> None:
        assert self.goal is not None
        pts = self.compute_plan(pose, self.goal)
        latched = self.follower.latched
        self.follower.set_path(pts, self.goal.theta)
        self.follower.latched = latched
        self.plan = pts
        self.plan_count += 1
        self._last_plan_time = now
        self._fail_since = None
        self._replan = False

    def _try_plan(self, pose: Pose2D, now: float) -> Tuple[bool, Optional[Step]]:
        """Plan to the goal: (True, None) planned; (False, None) no plan for now (the
        scan obstacles cut the goal off); (False, ABORTED step) the bare map rules the
        goal out."""
        try:
            self._plan_to_goal(pose, now)
        except PlanError:
            static = self._static_failure(pose)
            return False, (self._abort(static) if static is not None else None)
        return True, None

    def _static_cost_to_goal(self, pose: Pose2D) -> float:
        """Cost (m) from the robot's cell to the goal on the bare map; inf if none."""
        if self.costmap is None or self.goal is None:
            return math.inf
        grid = self.costmap.grid
        cells = grid.world_to_cell(np.array([[pose.x, pose.y], [self.goal.x, self.goal.y]]))
        pg = self._grid(False)
        try:
            field = pg.field_for(pg.planner.check_goal(cells[1]))
        except PlanError:
            return math.inf
        if not grid.inside(cells[:1])[0]:
            return math.inf
        return float(field.distance[cells[0, 0], cells[0, 1]])

    def _static_failure(self, pose: Pose2D) -> Optional[str]:
        """Why the goal cannot be reached even on the bare map, or None if it can."""
        try:
            self.compute_plan(pose, self.goal, with_obstacles=False)
        except PlanError as err:
            return "Goal not reachable: %s." % err
        return None

    # ---------------------------------------------------------------- control
    def _reset_goal_state(self, now: float) -> None:
        self._replan = True
        self._last_plan_time = -math.inf
        self._fail_since: Optional[float] = None
        self._blocked_since: Optional[float] = None
        self._plan_blocked = False
        self._best_togo = math.inf
        self._rebase_togo = False
        self._progress_time = now
        self._recovery_index = 0
        self._recovery: Optional[RecoveryBehavior] = None
        self._last_step = now
        self.recoveries_run: List[str] = []

    def _abort(self, text: str) -> Step:
        self.outcome = Outcome.ABORTED
        self.goal = None
        self.plan = None
        self.follower.reset_velocity()
        return Step(0.0, 0.0, Outcome.ABORTED, text, "aborted")

    def _behaviors(self) -> List[str]:
        ro = self.options.recovery
        if not ro.recovery_behavior_enabled:
            return []
        names = list(ro.recovery_behaviors)
        if not ro.clearing_rotation_allowed:
            names = [n for n in names if n != "rotate"]
        return names

    def _make_behavior(self, name: str) -> RecoveryBehavior:
        co = self.options.controller
        if name == "clear":
            assert self.costmap is not None
            ro = self.options.recovery
            cm, keep = self.costmap, ro.conservative_reset_dist / 2.0
            return ClearRecovery(lambda: cm.clear_obstacles(
                keep, (self._recovery_pose.x, self._recovery_pose.y), ro.clear_camera_marks))
        if name == "rotate":
            return RotateRecovery(co.max_vel_theta, co.acc_lim_theta, co.acc_lim_x)
        if name == "backup":
            return BackupRecovery(self.options.recovery.backup_distance,
                                  min(self.options.recovery.backup_speed, co.max_vel_x),
                                  co.acc_lim_x, self._way_back_free)
        raise ValueError("unknown recovery behaviour %r (known: clear, rotate, backup)" % name)

    def _way_back_free(self, pts: np.ndarray) -> bool:
        """Whether reversing along ``pts`` (robot first) keeps the robot clear: no
        lethal cell on it, and it does not come nearer than robot_radius +
        motion_clearance (+ half a cell) to an obstacle cell of the map or the layers
        unless it is moving away (the LIDAR does not see behind the robot, and the
        inscribed zone it may stand in has one cost all the way to the obstacle)."""
        assert self.costmap is not None
        cost = self.costmap.cost_at(pts[1:])
        if np.any(cost == LETHAL):
            return False
        cm = self.costmap
        lethal = (cm.static == LETHAL) | cm.obstacles.marked
        grid = cm.grid
        c = grid.world_to_cell(pts[:1])[0]
        k = int(math.ceil(1.0 / grid.resolution))
        r0, c0 = max(int(c[0]) - k, 0), max(int(c[1]) - k, 0)
        rows, cols = np.nonzero(lethal[r0:int(c[0]) + k + 1, c0:int(c[1]) + k + 1])
        if rows.size == 0:
            return True
        cells = grid.cell_to_world(np.stack([rows + r0, cols + c0], axis=1))
        d = np.hypot(pts[:, None, 0] - cells[None, :, 0],
                     pts[:, None, 1] - cells[None, :, 1]).min(axis=1)
        limit = self.options.costmap.robot_radius + \
            self.options.controller.motion_clearance + 0.5 * grid.resolution
        return not (d[1:].min() < limit and d[1:].min() < d[0] - 1e-3)

    def _start_recovery(self, pose: Pose2D, now: float, why: str) -> Optional[Step]:
        names = self._behaviors()
        if self._recovery_index >= len(names):
            return self._abort("Failed to reach the goal (%s), even after executing "
                               "recovery behaviors." % why)
        self._recovery_pose = pose
        self._recovery = self._make_behavior(names[self._recovery_index])
        self._recovery_index += 1
        self.recoveries_run.append(self._recovery.name)
        self._recovery.start(pose)
        self._recovery_why = why
        if self.on_recovery is not None:
            self.on_recovery(pose, why, self._recovery.name)
        return None

    def _recent_obstacles(self, now: float) -> Optional[np.ndarray]:
        """The points the controller checks the path ahead against: the latest scan's
        hits and every cell the camera marked (a table top the robot has come too close
        to for the camera to see is still there: the LIDAR passes under it). A scan older
        than scan_timeout is left out, the camera's cells are not (before, a LIDAR silence
        left the path unchecked: issue 17's lidar_silent); None when there is neither."""
        scan = self._scan_points
        if now - self._scan_time > self.options.server.scan_timeout:
            scan = None
        if self.costmap is None:
            return scan
        key = (id(self.costmap), self.costmap.version)
        if self._camera_points[0] != key:
            self._camera_points = (key, self.costmap.obstacles.camera_points())
        camera = self._camera_points[1]
        if len(camera) == 0:
            return scan
        return camera if scan is None else np.vstack([scan, camera])

    def _map_points(self, pose: Pose2D) -> Optional[np.ndarray]:
        """The map's obstacle cells the next commands could reach: within the farthest
        a command's stopping arc can go (max_vel_x over its braking plus a period), the
        robot radius, the clearance and a cell."""
        if self.costmap is None:
            return None
        co = self.options.controller
        reach = co.max_vel_x * (co.max_vel_x / co.acc_lim_x + 0.1)
        radius = reach + self.options.costmap.robot_radius + co.motion_clearance + \
            self.costmap.grid.resolution
        return self.costmap.map_points_near((pose.x, pose.y), radius)

    def step(self, pose: Pose2D, now: float) -> Step:
        """One control period: the command to send and the goal's outcome."""
        if self.outcome != Outcome.ACTIVE or self.goal is None:
            return Step(0.0, 0.0, self.outcome)
        so = self.options.server
        dt = max(0.0, now - self._last_step)
        self._last_step = now
        f = self.follower

        # progress watchdog: progress is a drop of the static cost-to-goal by
        # oscillation_distance below the best so far (re-based, not counted, when a new
        # map arrives); it also re-arms the recoveries
        togo = self._static_cost_to_goal(pose)
        if self._rebase_togo:
            self._rebase_togo = False
            if math.isfinite(self._best_togo):
                self._best_togo = togo
        if f.latched or togo < self._best_togo - so.oscillation_distance:
            if togo < self._best_togo - so.oscillation_distance and self._recovery is None:
                self._recovery_index = 0
            self._best_togo = min(self._best_togo, togo)
            self._progress_time = now

        if self._recovery is not None:
            v, w, done = self._recovery.step(pose, dt, f.v, f.w)
            f.reset_velocity(v, w)
            if not done:
                return Step(v, w, Outcome.ACTIVE, "", "recovery: " + self._recovery.name)
            self._recovery = None
            self._replan = True
            self._fail_since = now
            self._blocked_since = None
            self._progress_time = now

        periodic = so.planner_frequency > 0.0 and \
            now - self._last_plan_time >= 1.0 / so.planner_frequency
        if self._replan or periodic or self.plan is None:
            planned, abort = self._try_plan(pose, now)
            if abort is not None:
                return abort
            if not planned:
                if self._fail_since is None:
                    self._fail_since = now
                self._replan = True
                self._last_plan_time = now
                # like move_base, keep following the last plan while the planner fails
                # (the controller's check stops the robot at obstacles); without a plan,
                # or with a blocked one, wait planner_patience, then recover
                following = self.plan is not None and not self._plan_blocked
                if not following and now - self._fail_since >= so.planner_patience:
                    self._fail_since = None
                    stop = self._start_recovery(pose, now, "no valid plan")
                    if stop is not None:
                        return stop
                    return self.step(pose, now)
                if not following:
                    cmd = f.brake(dt)
                    return Step(cmd.v, cmd.w, Outcome.ACTIVE, "", "no plan, waiting")

        cmd: Command = f.compute(pose, dt, self._recent_obstacles(now),
                                 self._map_points(pose))
        if cmd.state == ControlState.REACHED:
            self.outcome = Outcome.SUCCEEDED
            self.goal = None
            self.plan = None
            return Step(0.0, 0.0, Outcome.SUCCEEDED, "Goal reached.", "reached")
        self._plan_blocked = cmd.state == ControlState.BLOCKED
        if cmd.state == ControlState.BLOCKED:
            self._replan = True
            if self._blocked_since is None:
                self._blocked_since = now
            elif now - self._blocked_since >= so.controller_patience:
                self._blocked_since = None
                stop = self._start_recovery(pose, now, "the path stays blocked")
                if stop is not None:
                    return stop
        else:
            self._blocked_since = None
        if so.oscillation_timeout > 0.0 and not f.latched and \
                now - self._progress_time >= so.oscillation_timeout:
            self._progress_time = now
            stop = self._start_recovery(pose, now, "no progress for %.0f s"
                                        % so.oscillation_timeout)
            if stop is not None:
                return stop
        return Step(cmd.v, cmd.w, Outcome.ACTIVE, "", cmd.state.value)
