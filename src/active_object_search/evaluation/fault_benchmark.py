"""fault_benchmark: the fault scenarios of config/faults/ against the whole stack in the
simulator, K runs each and a fault-free baseline (issue 17 item 3; docs/reliability.md,
"fault_benchmark").

    scripts/ros_env rosrun active_object_search fault_benchmark --runs 2
    scripts/ros_env rosrun active_object_search fault_benchmark --runs 1 \\
        --scenarios kill_mapping,nan_scan --out fb_out

Each run is one episode of ``search_episode`` (the episode driver of
``evaluation.episode``, through the Dask path of ``search_benchmark``: a job per run, a
``LocalCluster`` here or ``--scheduler``): the search of ``--setting`` (default 2, the
remote from start 3 in ``home``) with the scenario's faults, ended by the search itself
or, with ``--until all_rooms`` (the default), once every room of the world was entered
(a short task: about 100 s of sim time in ``home``). The scenarios are moved in time so
that their earliest fault starts ``--fault-at`` s of the simulator's clock after its
start (``reliability.shift_scenario``: the shipped ones start at 60-120 s, beyond the
short task); the moved copies and the baseline (``faults: []``: the injector's hop, no
fault) are written to ``OUT/scenarios``. The mapping node saves its map every
``--autosave-period`` s in every run (the baseline included, so the overhead is the
fault's). Per run the episode records completed, crashes, map_loss and the task time
(``reliability`` defines them); ``episodes.csv``, ``summary.md`` (the per-scenario table)
and each run's files go to ``--out``. The last line is
``scenarios=M runs=N completed=N crashes=N map_loss=N overhead_median=X``.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import yaml

from active_object_search import config_path
from active_object_search.evaluation import reliability
from active_object_search.evaluation.episode import UNTIL
from active_object_search.evaluation.search_benchmark import (add_cluster_arguments,
                                                              dask_client, git_revision,
                                                              run_jobs)

BASELINE = "baseline"
ROW_KEYS = ("scenario", "run", "seed", "completed", "found", "crashes", "map_loss",
            "task_s", "search_s", "path_m", "rooms_visited", "realtime_factor", "wall_s",
            "outcome", "message", "faults_reached", "restart_s", "cancelled_move_goals",
            "crash_reasons", "map_losses", "map_before", "map_after", "unknown_class",
            "notes", "name", "revision")


def shipped_scenarios() -> Dict[str, Path]:
    """name -> file of every scenario in config/faults/ (sorted by name)."""
    folder = Path(config_path("faults"))
    return {p.stem: p for p in sorted(folder.glob("*.yaml"))}


def pick_scenarios(text: Optional[str], available: Dict[str, Path]) -> List[str]:
    """``a,b`` -> those names (each one shipped); None or empty: all of them."""
    if not text:
        return list(available)
    out = []
    for part in text.split(","):
        name = part.strip()
        if not name:
            continue
        if name.endswith(".yaml"):
            name = name[:-5]
        if name == BASELINE:
            continue        # always run
        if name not in available:
            raise ValueError("--scenarios: no scenario %r in config/faults; there are: %s"
                             % (name, ", ".join(available)))
        if name not in out:
            out.append(name)
    if not out:
        raise ValueError("--scenarios: no scenario given")
    return out


def write_scenarios(names: Sequence[str], available: Dict[str, Path], folder: Path,
                    fault_at: float) -> Dict[str, Path]:
    """The baseline and each named scenario moved to ``fault_at``, validated, written
    to ``folder``; name -> file."""
    from active_object_search.faults.scenario import load_scenario
    folder.mkdir(parents=True, exist_ok=True)
    out = {}
    base = folder / (BASELINE + ".yaml")
    base.write_text("# fault_benchmark's baseline: the injector relays, no fault\n"
                    "name: %s\ndescription: no fault (relay only)\nfaults: []\n" % BASELINE)
    out[BASELINE] = base
    for name in names:
        with open(available[name], encoding="utf-8") as f:
            data = yaml.safe_load(f)
        moved = reliability.shift_scenario(data, fault_at)
        moved.setdefault("name", name)
        moved["description"] = "%s (moved: the earliest fault at %g s)" % (
            moved.get("description") or name, min(
                [float(f["start"]) for f in moved.get("faults") or []] or [fault_at]))
        path = folder / (name + ".yaml")
        path.write_text("# %s moved by fault_benchmark (--fault-at %g)\n%s" % (
            available[name].name, fault_at, yaml.safe_dump(moved, sort_keys=False)))
        load_scenario(str(path))        # a moved scenario must still validate
        out[name] = path
    return out


def fault_jobs(files: Dict[str, Path], runs: int, world: str, setting: str, obj: str,
               start: str, seed: int, time_limit: float, wall_limit: float,
               rate_factor: float, autosave_period: float, until: str) -> List[Dict]:
    jobs = []
    for name, path in files.items():
        for run in range(runs):
            jobs.append({"name": "%s_r%d" % (name, run), "scenario": name,
                         "faults": str(Path(path).resolve()), "world": world,
                         "setting": setting, "object": obj, "start": start,
                         "strategy": "intelligent", "run": run, "seed": seed + run,
                         "time_limit": time_limit, "wall_limit": wall_limit,
                         "rate_factor": rate_factor, "autosave_period": autosave_period,
                         "until": until})
    return jobs


def write_csv(rows: Sequence[Dict], path: Path) -> None:
    """One line per run, ROW_KEYS; lists and mappings as JSON."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=ROW_KEYS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (json.dumps(r[k], sort_keys=True)
                            if isinstance(r.get(k), (list, dict)) else r.get(k, ""))
                        for k in ROW_KEYS})


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="fault_benchmark", description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=2, help="runs per scenario (and baseline)")
    ap.add_argument("--scenarios", help="comma-separated names of config/faults/*.yaml "
                    "(default: all); the baseline always runs")
    ap.add_argument("--world", default="home")
    ap.add_argument("--setting", default="2", help="the world's search setting")
    ap.add_argument("--until", default="all_rooms", choices=UNTIL)
    ap.add_argument("--fault-at", type=float, default=30.0,
                    help="[s] simulator clock at which each scenario's earliest fault "
                    "starts (the search starts at about 2 s)")
    ap.add_argument("--autosave-period", type=float, default=10.0,
                    help="[s] the mapping node's autosave period in every run")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--time-limit", type=float, default=600.0, help="[s] sim time")
    ap.add_argument("--wall-limit", type=float, default=600.0, help="[s] wall time a run "
                    "(the task takes 150-420 s of wall time on a loaded two-core machine)")
    ap.add_argument("--rate-factor", type=float, default=0.0)
    add_cluster_arguments(ap)
    ap.add_argument("--out", default="fault_benchmark_output")
    args = ap.parse_args(argv)

    from active_object_search.faults.scenario import FaultScenarioError
    from active_object_search.sim.world import WorldFormatError, load_world
    out = Path(args.out)
    try:
        if args.runs < 1:
            raise ValueError("--runs must be >= 1, got %d" % args.runs)
        if not args.fault_at > 1.0:
            raise ValueError("--fault-at must be > 1 s (the simulator starts at 1 s)")
        world = load_world(args.world)
        if args.setting not in world.settings:
            raise ValueError("--setting: world %s has no setting %r" % (world.name,
                                                                         args.setting))
        available = shipped_scenarios()
        names = pick_scenarios(args.scenarios, available)
        files = write_scenarios(names, available, out / "scenarios", args.fault_at)
    except (OSError, WorldFormatError, ValueError, FaultScenarioError) as e:
        print("fault_benchmark: %s" % e, file=sys.stderr)
        return 2
    s = world.settings[args.setting]
    jobs = fault_jobs(files, args.runs, args.world, args.setting, s.object_class, s.start,
                      args.seed, args.time_limit, args.wall_limit, args.rate_factor,
                      args.autosave_period, args.until)

    revision = git_revision()
    client, cluster = dask_client(args.scheduler, args.workers)
    print("fault_benchmark: %d scenarios + baseline x %d runs = %d episodes (setting %s, "
          "until %s, faults from %g s) on %s, revision %s" % (
              len(names), args.runs, len(jobs), args.setting, args.until, args.fault_at,
              args.scheduler or "a LocalCluster of %d" % len(cluster.workers),
              revision or "?"), flush=True)
    (out / "episodes").mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()

    def on_done(row, files_, done, elapsed):
        row["revision"] = revision
        ep_dir = out / "episodes" / row["name"]
        ep_dir.mkdir(parents=True, exist_ok=True)
        for name, data in files_.items():
            (ep_dir / name).write_bytes(data)
        row.setdefault("completed", 0)
        row.setdefault("crashes", 1 if row.get("outcome") == "crashed" else 0)
        row.setdefault("map_loss", 0)
        row.setdefault("task_s", math.nan)
        eta = elapsed / done * (len(jobs) - done)
        print("[%d/%d] %-20s run %d completed=%d crashes=%d map_loss=%d task=%.1f s "
              "wall=%.0f s %s%s  ETA %.0f min" % (
                  done, len(jobs), row["scenario"], int(row["run"]), int(row["completed"]),
                  int(row["crashes"]), int(row["map_loss"]), float(row["task_s"]),
                  float(row.get("wall_s", math.nan)), row.get("outcome", ""),
                  "".join(" | " + r for r in (row.get("crash_reasons") or [])
                          + (row.get("map_losses") or [])), eta / 60.0), flush=True)

    try:
        rows = run_jobs(jobs, client, on_done=on_done)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    write_csv(rows, out / "episodes.csv")
    table = reliability.markdown_table(rows, BASELINE)
    line = reliability.summary_line(rows, BASELINE)
    (out / "summary.md").write_text("%s\n\n%s\n\nwall %.0f s\n" % (
        table, line, time.monotonic() - t0))
    print(table)
    print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
