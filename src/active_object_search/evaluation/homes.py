"""The search benchmark over real homes (issue "search in real homes"): the worlds that
``import_floorplans`` wrote from R2V plans, each with its own settings, both strategies,
measured against the oracle (``oracle.py``) and with a reason for every miss
(``failures.py``).

ROS-free. ``search_benchmark --homes DIR`` builds its jobs here; each worker runs the
episode and then :func:`analyse` on its row (the oracle and the failure reason need the
world's ray-casting scene, so they are computed where the episode ran). Definitions
(docs/evaluation.md, "Real homes"):

- ``found_rate``: found episodes / episodes of the intelligent search (the product; the
  uninformed baseline's rate is ``found_rate_uninformed``);
- ``time_to_oracle``: an episode's search time / its oracle time; a miss counts with the
  time it ran, so misses are not dropped; ``time_to_oracle_median`` over the intelligent
  episodes whose oracle is finite;
- ``time_ratio``: mean intelligent search time / mean uninformed one over the same episodes
  (``summary.ratios``).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Dict, List, Mapping, Optional, Sequence

import numpy as np

from active_object_search.evaluation import summary

HOME_GLOB = "r2v_*.yaml"


def home_files(directory: Path, limit: int = 0, seed: int = 0) -> List[Path]:
    """The world files of an ``import_floorplans`` output directory (``r2v_*.yaml``,
    sorted); with ``limit`` a sample of that many drawn with ``seed``, in name order."""
    directory = Path(directory)
    if not directory.is_dir():
        raise ValueError("--homes: %s is not a directory" % directory)
    paths = sorted(directory.glob(HOME_GLOB))
    if not paths:
        raise ValueError("--homes: %s holds no %s world (run import_floorplans into it)"
                         % (directory, HOME_GLOB))
    if limit < 0:
        raise ValueError("--limit must be >= 0, got %d" % limit)
    if limit and limit < len(paths):
        pick = np.random.default_rng(seed).choice(len(paths), size=limit, replace=False)
        paths = [paths[i] for i in sorted(pick)]
    return paths


def home_jobs(paths: Sequence[Path], strategies: Sequence[str], runs: int, seed: int,
              time_limit: float, wall_limit: float, rate_factor: float,
              settings_per_home: int = 0) -> List[Dict]:
    """One job a home, setting (its first ``settings_per_home``, 0: all), strategy and
    run. A world that does not load is a ValueError naming it."""
    from active_object_search.sim.world import WorldFormatError, load_world
    jobs = []
    for path in paths:
        try:
            world = load_world(str(path))
        except (OSError, WorldFormatError) as e:
            raise ValueError("--homes: %s: %s" % (path, e))
        names = sorted(world.settings, key=lambda s: (len(s), s))
        if settings_per_home:
            names = names[:settings_per_home]
        for setting in names:
            s = world.settings[setting]
            for strategy in strategies:
                for run in range(runs):
                    jobs.append({
                        "name": "%s_s%s_%s_r%d" % (path.stem, setting, strategy, run),
                        "world": str(path), "home": path.stem, "rooms": len(world.rooms),
                        "setting": setting, "object": s.object_class, "start": s.start,
                        "target": s.target, "strategy": strategy, "run": run,
                        "seed": seed + run, "time_limit": time_limit,
                        "wall_limit": wall_limit, "rate_factor": rate_factor,
                        "analyse": True})
    return jobs


def analyse(row: Dict, world_name: str, setting: str, trajectory_csv: Optional[Path]
            ) -> Dict:
    """Adds ``oracle_s``, ``time_to_oracle`` and what :func:`analyse_trajectory` adds to
    an episode's row."""
    from active_object_search.evaluation.oracle import oracle
    world, scene, cam = _world_scene(world_name)
    s = world.settings[setting]
    st = world.start(s.start)
    orc = oracle(world, scene, cam, (st.x, st.y, st.yaw), s.target)
    row["oracle_s"] = round(orc.time_s, 2) if math.isfinite(orc.time_s) else math.inf
    t = float(row.get("search_s", math.nan))
    row["time_to_oracle"] = (round(t / orc.time_s, 3)
                             if math.isfinite(t) and 0 < orc.time_s < math.inf else math.nan)
    return analyse_trajectory(row, world_name, setting, trajectory_csv, (world, scene, cam))


def _world_scene(world_name: str):
    from active_object_search.sim.options import CameraOptions
    from active_object_search.sim.scene import Scene
    from active_object_search.sim.sensors import DepthCamera
    from active_object_search.sim.world import load_world
    world = load_world(world_name)
    return world, Scene(world), DepthCamera(CameraOptions())


TASK_COLUMNS = {"EXPLORE": "t_explore", "MOVE_THROUGH_DOORWAY": "t_doorway",
                "PEEK": "t_peek", "SEARCH": "t_search", "IDLE": "t_idle"}


def analyse_trajectory(row: Dict, world_name: str, setting: str,
                       trajectory_csv: Optional[Path], loaded=None) -> Dict:
    """Adds ``in_view_s`` (sim seconds from the start to the first pose with the object
    in view; inf never), ``target_room_entered``, the sim seconds spent in each task
    (``t_explore``, ``t_doorway``, ``t_peek``, ``t_search``, ``t_idle``) and ``reason``
    (failures.py; '' for a find) to an episode's row, from its trajectory."""
    from active_object_search.evaluation import failures
    from active_object_search.evaluation.trajectory import TrajectoryLog
    world, scene, cam = loaded or _world_scene(world_name)
    s = world.settings[setting]
    in_view, entered = math.nan, False
    if trajectory_csv is not None and Path(trajectory_csv).is_file():
        log = TrajectoryLog.read_csv(Path(trajectory_csv))
        in_view = failures.first_in_view(world, scene, cam, s.object_class, log.stamps,
                                         log.points(), log.yaws)
        entered = failures.entered_room(world, world.object_named(s.target).room,
                                        log.points())
        by_task = log.time_by_task()
        for task, col in TASK_COLUMNS.items():
            row[col] = round(by_task.get(task, 0.0), 1)
    row["in_view_s"] = round(in_view, 1) if math.isfinite(in_view) else in_view
    row["target_room_entered"] = int(entered)
    row["reason"] = failures.failure_reason(row, in_view, entered)
    return row


def time_table(rows: Sequence[Mapping]) -> str:
    """Markdown: per strategy, the mean sim seconds an episode spent in each task."""
    lines = ["| strategy | episodes | " + " | ".join(
        c[2:] + " [s]" for c in TASK_COLUMNS.values()) + " |",
        "|---|---|" + "---|" * len(TASK_COLUMNS)]
    for (strategy,), rs in sorted(summary.group(rows, ["strategy"]).items()):
        lines.append("| %s | %d | %s |" % (strategy, len(rs), " | ".join(
            "%.1f" % summary._mean(r.get(c) for r in rs) for c in TASK_COLUMNS.values())))
    return "\n".join(lines)


def _median(values) -> float:
    v = [float(x) for x in values if x is not None and math.isfinite(float(x))]
    return float(np.median(v)) if v else math.nan


def _rate(rows: Sequence[Mapping]) -> float:
    return sum(int(r["found"]) for r in rows) / len(rows) if rows else math.nan


def homes_summary_line(rows: Sequence[Mapping]) -> str:
    """``homes=N episodes=N found_rate=X time_to_oracle_median=X time_ratio=X``, then the
    uninformed baseline's found rate and median."""
    intel = [r for r in rows if r["strategy"] == "intelligent"]
    unin = [r for r in rows if r["strategy"] == "uninformed"]
    return ("homes=%d episodes=%d found_rate=%.3f time_to_oracle_median=%.2f "
            "time_ratio=%.3f found_rate_uninformed=%.3f time_to_oracle_median_uninformed=%.2f"
            % (len({r["home"] for r in rows}), len(rows), _rate(intel),
               _median(r.get("time_to_oracle") for r in intel),
               summary.ratios(rows)["time_ratio"], _rate(unin),
               _median(r.get("time_to_oracle") for r in unin)))


def breakdown_table(rows: Sequence[Mapping], key: str, label: str) -> str:
    """Markdown: per value of ``key`` (``rooms``, ``object``) and strategy, homes,
    episodes, found rate, median time / oracle, mean search time."""
    lines = ["| %s | strategy | homes | episodes | found | median time / oracle | "
             "mean search time [s] |" % label, "|---|---|---|---|---|---|---|"]

    def order(k):
        try:
            return (0, float(k[0]), k[1])
        except ValueError:
            return (1, k[0], k[1])
    for (value, strategy), rs in sorted(summary.group(rows, [key, "strategy"]).items(),
                                        key=lambda kv: order(kv[0])):
        lines.append("| %s | %s | %d | %d | %.0f %% | %.1f | %.1f |" % (
            value, strategy, len({r["home"] for r in rs}), len(rs), 100.0 * _rate(rs),
            _median(r.get("time_to_oracle") for r in rs),
            summary._mean(r["search_s"] for r in rs)))
    return "\n".join(lines)


def plot_home_figures(rows: Sequence[Mapping], out_dir: Path) -> List[Path]:
    """Success rate and time / oracle against the home's room count, per strategy."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colors = {"intelligent": "tab:green", "uninformed": "tab:gray"}
    strategies = [s for s in ("intelligent", "uninformed")
                  if any(r["strategy"] == s for r in rows)]
    counts = sorted({int(r["rooms"]) for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    width = 0.8 / max(1, len(strategies))
    for j, s in enumerate(strategies):
        by = summary.group([r for r in rows if r["strategy"] == s], ["rooms"])
        xs = np.arange(len(counts)) + (j - (len(strategies) - 1) / 2) * width
        rates = [_rate(by.get((str(c),), [])) for c in counts]
        axes[0].bar(xs, rates, width, color=colors[s], alpha=0.8, label=s)
        for x, c in zip(xs, counts):
            vals = [float(r["time_to_oracle"]) for r in by.get((str(c),), [])
                    if math.isfinite(float(r.get("time_to_oracle", math.nan)))]
            axes[1].plot([x] * len(vals), vals, ".", color=colors[s], ms=5)
            if vals:
                axes[1].plot([x - width / 2, x + width / 2], [np.median(vals)] * 2,
                             "-", color=colors[s], lw=2)
    for ax in axes:
        ax.set_xticks(np.arange(len(counts)))
        ax.set_xticklabels([str(c) for c in counts])
        ax.set_xlabel("rooms in the home")
    axes[0].set_ylim(0, 1.05)
    axes[0].set_ylabel("found rate")
    axes[0].legend(fontsize=8)
    axes[1].set_yscale("log")
    axes[1].set_ylabel("search time / oracle time")
    fig.suptitle("Search in real homes: success and time against the oracle "
                 "(dots episodes, bars medians)", fontsize=9)
    fig.tight_layout()
    p = Path(out_dir) / "homes_by_rooms.png"
    fig.savefig(p, dpi=130)
    plt.close(fig)
    return [p]
