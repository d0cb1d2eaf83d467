"""The robot's path during one search, labelled by the high-level task that drove it.

ROS-free: the episode runner appends ground-truth poses (world frame, ``/sim/robot_pose``)
together with the task the planner reported at that time; this module measures the path
and draws it like thesis figures 7.26 and 7.27 (exploration blue, move-through-doorway red,
search green, start cyan, final pose where the object was found purple).
"""
from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

# Task names as the high-level planner reports them (SearchObject feedback current_task;
# HighLevelTask.action type constants).
TASKS = ("MOVE_THROUGH_DOORWAY", "PEEK", "EXPLORE", "SEARCH")
IDLE = "IDLE"

# Task -> the segment label of sim.render's figure 7.27 colours (exploration blue,
# move-through-doorway red, search green, peek orange; start cyan, found purple).
CSV_COLUMNS = ("stamp", "x", "y", "yaw", "task")

SEGMENT_LABEL: Dict[str, str] = {
    "EXPLORE": "exploration", "MOVE_THROUGH_DOORWAY": "doorway", "SEARCH": "search",
    "PEEK": "peek", IDLE: "idle",
}


def task_name(description: str) -> str:
    """The task type of a feedback description ("EXPLORE room 0", "MOVE_THROUGH_DOORWAY 1
    into room 2"): its first word when that is a task type, else IDLE."""
    words = (description or "").split()
    return words[0] if words and words[0] in TASKS else IDLE


@dataclasses.dataclass
class TrajectoryLog:
    """Poses in the world frame with the task active at each; appended in time order.
    The heading (``yaws``) is kept for the failure analysis (was the object in view?);
    nan where it was not recorded (files written before it was)."""
    stamps: List[float] = dataclasses.field(default_factory=list)
    xy: List[Tuple[float, float]] = dataclasses.field(default_factory=list)
    tasks: List[str] = dataclasses.field(default_factory=list)
    yaws: List[float] = dataclasses.field(default_factory=list)

    def append(self, stamp: float, x: float, y: float, task: str,
               yaw: float = math.nan) -> bool:
        """Adds one pose; a non-finite position or a stamp older than the last is refused
        (returns False) so a bad message cannot bend the measured path. A non-finite
        heading is kept as nan (the path does not need it)."""
        if not (math.isfinite(stamp) and math.isfinite(x) and math.isfinite(y)):
            return False
        if self.stamps and stamp < self.stamps[-1]:
            return False
        self.stamps.append(float(stamp))
        self.xy.append((float(x), float(y)))
        self.tasks.append(task_name(task))
        self.yaws.append(float(yaw) if math.isfinite(yaw) else math.nan)
        return True

    def __len__(self) -> int:
        return len(self.stamps)

    def points(self) -> np.ndarray:
        return np.asarray(self.xy, dtype=float).reshape(-1, 2)

    def step_lengths(self) -> np.ndarray:
        p = self.points()
        if len(p) < 2:
            return np.zeros(0)
        return np.hypot(*np.diff(p, axis=0).T)

    def path_length(self) -> float:
        """[m] distance driven: the sum of the steps between consecutive poses."""
        return float(self.step_lengths().sum())

    def length_by_task(self) -> Dict[str, float]:
        """[m] driven per task; a step belongs to the task active at its start."""
        steps = self.step_lengths()
        out: Dict[str, float] = {}
        for task, d in zip(self.tasks[:-1], steps):
            out[task] = out.get(task, 0.0) + float(d)
        return out

    def time_by_task(self) -> Dict[str, float]:
        """[s] of sim time per task; the time between two poses belongs to the task
        active at the first."""
        out: Dict[str, float] = {}
        for task, t0, t1 in zip(self.tasks[:-1], self.stamps[:-1], self.stamps[1:]):
            out[task] = out.get(task, 0.0) + (t1 - t0)
        return out

    def write_csv(self, path: Path) -> None:
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(CSV_COLUMNS)
            for s, (x, y), yaw, t in zip(self.stamps, self.xy, self.yaws, self.tasks):
                w.writerow(["%.3f" % s, "%.4f" % x, "%.4f" % y, "%.4f" % yaw, t])

    @classmethod
    def read_csv(cls, path: Path) -> "TrajectoryLog":
        """Reads :meth:`write_csv`'s file, or one without the yaw column (older)."""
        log = cls()
        with open(path, newline="") as f:
            rows = csv.DictReader(f)
            if rows.fieldnames not in (list(CSV_COLUMNS), ["stamp", "x", "y", "task"]):
                raise ValueError("%s: expected the columns %s, found %s"
                                 % (path, ",".join(CSV_COLUMNS), rows.fieldnames))
            for i, row in enumerate(rows, start=2):
                try:
                    ok = log.append(float(row["stamp"]), float(row["x"]), float(row["y"]),
                                    row["task"], float(row.get("yaw", "nan")))
                except ValueError:
                    ok = False
                if not ok:
                    raise ValueError("%s line %d: not a finite pose in time order" % (path, i))
        return log


def plot_trajectory(world, log: TrajectoryLog, out_path: Optional[str] = None,
                    found: Optional[Sequence[float]] = None,
                    title: Optional[str] = None, dpi: int = 150):
    """Thesis figure 7.27 over the world drawing: each step coloured by its task, the
    start cyan, the final pose purple (sim.render draws those), and ``found`` (the
    reported object position) as a purple star."""
    from active_object_search.sim.render import SEGMENT_COLORS, render_world
    import matplotlib.pyplot as plt

    pts = log.points()
    moving = len(pts) >= 2
    fig = render_world(world, None, trajectory=pts if moving else None,
                       segments=[SEGMENT_LABEL[t] for t in log.tasks[:-1]] if moving else None,
                       segment_colors={"idle": "0.55"}, title=title, labels=False, dpi=dpi)
    ax = fig.axes[0]
    if found is not None and all(math.isfinite(v) for v in found[:2]):
        ax.plot(found[0], found[1], "*", ms=14, color=SEGMENT_COLORS["found"], mec="k",
                zorder=21)
    if out_path:
        fig.savefig(out_path, dpi=dpi)
        plt.close(fig)
    return fig
