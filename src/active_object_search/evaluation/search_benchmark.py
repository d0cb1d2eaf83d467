"""search_benchmark: whole searches in the simulator, many episodes, spread over a Dask
cluster (thesis 7.3.1: table 7.3 and figures 7.23, 7.24, 7.26, 7.27).

    scripts/ros_env rosrun active_object_search search_benchmark --world home \\
        --settings 1-8 --runs 3 --strategies intelligent,uninformed

Each episode is an independent job: a worker runs ``search_episode`` in its own process
group (its own ROS master on a free port, the whole stack of ``sim_search.launch``) and
returns the result row and the episode's files (trajectory PNG and CSV, result, launch
log). ``--scheduler tcp://HOST:PORT`` sends the jobs to an existing Dask cluster whose
workers have this package built (run them through ``scripts/ros_env dask worker ...``);
without it a ``LocalCluster`` runs here. A progress line is printed per finished episode;
``episodes.csv`` (one row per episode with its seed and the git revision), ``summary.md``
and the figures go to ``--out``. A failed or crashed episode is a row with its outcome and
log, never dropped. The last line is
``episodes=N found=N time_ratio=X path_ratio=X worse_settings=K realtime_factor=X``.

``--homes DIR`` runs the same episodes over the worlds ``import_floorplans`` wrote into
DIR (``--limit N`` of them drawn with ``--seed``; each world's own settings, or its first
``--settings-per-home``) and ends with
``homes=N episodes=N found_rate=X time_to_oracle_median=X time_ratio=X ...``
(evaluation/homes.py). Every episode's row carries its oracle time, ``time / oracle`` and,
for a miss, its reason (evaluation/failures.py).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable, Dict, List, Mapping, Optional, Sequence, Tuple

from active_object_search.evaluation import summary
from active_object_search.evaluation.episode import STRATEGIES

EPISODE_FILES = ("result.json", "trajectory.csv", "trajectory.png", "launch.log",
                 "search_status.log")
MAX_LOG_BYTES = 2_000_000
JOB_KEYS = ("world", "setting", "object", "start", "strategy", "run", "seed")
OPTIONAL_JOB_KEYS = ("scenario", "home", "rooms")


def parse_settings(text: str, available: Sequence[str]) -> List[str]:
    """'1-8', '1,3,5' or '2-3,7' -> setting names, each one the world must have."""
    out: List[str] = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        if "-" in part:
            lo, hi = part.split("-", 1)
            try:
                names = [str(i) for i in range(int(lo), int(hi) + 1)]
            except ValueError:
                raise ValueError("--settings: %r is not a range like 1-8" % part)
        else:
            names = [part]
        for n in names:
            if n not in available:
                raise ValueError("--settings: the world has no setting %r; its settings: %s"
                                 % (n, ", ".join(sorted(available, key=lambda s: (len(s), s)))))
            if n not in out:
                out.append(n)
    if not out:
        raise ValueError("--settings: no setting given")
    return out


def episode_jobs(world_name: str, world, settings: Sequence[str], strategies: Sequence[str],
                 runs: int, seed: int, time_limit: float, wall_limit: float,
                 rate_factor: float) -> List[Dict]:
    jobs = []
    for setting in settings:
        for strategy in strategies:
            for run in range(runs):
                s = world.settings[setting]
                jobs.append({"name": "s%s_%s_r%d" % (setting, strategy, run),
                             "world": world_name, "setting": setting,
                             "object": s.object_class, "start": s.start,
                             "strategy": strategy, "run": run, "seed": seed + run,
                             "time_limit": time_limit, "wall_limit": wall_limit,
                             "rate_factor": rate_factor, "analyse": True})
    return jobs


def run_episode_job(job: Dict) -> Tuple[Dict, Dict[str, bytes]]:
    """One episode in a fresh process group on the worker; returns its row and files.
    Never raises: a crash or a hung stack is a row saying so."""
    with tempfile.TemporaryDirectory(prefix="aos_episode_") as tmp:
        cmd = [sys.executable, "-m", "active_object_search.evaluation.cli",
               "--world", job["world"], "--setting", job["setting"],
               "--strategy", job["strategy"], "--seed", str(job["seed"]),
               "--time-limit", str(job["time_limit"]), "--wall-limit", str(job["wall_limit"]),
               "--rate-factor", str(job["rate_factor"]), "--out", tmp]
        # fault_benchmark's jobs (docs/reliability.md): the scenario and its settings
        for key, flag in (("faults", "--faults"), ("autosave_period", "--autosave-period"),
                          ("until", "--until")):
            if job.get(key):
                cmd += [flag, str(job[key])]
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                start_new_session=True)
        try:
            out, _ = proc.communicate(timeout=job["wall_limit"] + 300.0)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            out, _ = proc.communicate()
        files = {}
        for name in EPISODE_FILES:
            p = Path(tmp) / name
            if p.is_file():
                data = p.read_bytes()
                files[name] = data[-MAX_LOG_BYTES:] if name.endswith(".log") else data
        files["episode.out"] = out[-MAX_LOG_BYTES:]
        if "result.json" in files:
            row = json.loads(files["result.json"])
        else:
            tail = out.decode(errors="replace").strip().splitlines()[-1:] or [""]
            row = {"found": 0, "search_s": math.nan, "path_m": math.nan,
                   "rooms_visited": 0, "realtime_factor": math.nan, "outcome": "crashed",
                   "message": "episode exited %s without a result: %s"
                              % (proc.returncode, tail[0])}
        for key in JOB_KEYS + OPTIONAL_JOB_KEYS:
            if key in job:
                row[key] = job[key]
        if job.get("analyse"):
            analyse_row(row, job, Path(tmp) / "trajectory.csv")
    return row, files


def analyse_row(row: Dict, job: Dict, trajectory_csv: Path) -> None:
    """The oracle, ``time / oracle`` and a miss's reason (evaluation/homes.py); an error
    there is noted in the row, which is kept."""
    from active_object_search.evaluation import homes
    try:
        homes.analyse(row, job["world"], job["setting"], trajectory_csv)
    except Exception as e:  # noqa: BLE001 - the episode's row must not be lost
        row["reason"] = row.get("reason") or ("" if int(row.get("found", 0))
                                              else "analysis failed")
        row["message"] = "%s (analysis failed: %s: %s)" % (row.get("message", ""),
                                                           type(e).__name__, e)


def run_jobs(jobs: Sequence[Dict], client, job_fn: Callable = run_episode_job,
             on_done: Optional[Callable[[Dict, Dict[str, bytes], int, float], None]] = None
             ) -> List[Dict]:
    """Submits every job to the Dask client and collects the rows as they finish."""
    from distributed import as_completed
    futures = {client.submit(job_fn, job, key="episode-%s-%d" % (job["name"], i),
                             pure=False): job for i, job in enumerate(jobs)}
    rows, t0 = [], time.monotonic()
    for fut in as_completed(list(futures)):
        job = futures[fut]
        try:
            row, files = fut.result()
        except Exception as e:  # the worker died under the job: record, never drop
            row, files = {"found": 0, "search_s": math.nan, "path_m": math.nan,
                          "rooms_visited": 0, "realtime_factor": math.nan,
                          "outcome": "crashed", "message": "worker failed: %s" % e}, {}
            for key in JOB_KEYS + OPTIONAL_JOB_KEYS:
                if key in job:
                    row[key] = job[key]
            if job.get("analyse"):
                row["reason"] = "crash"
        row["name"] = job["name"]
        rows.append(row)
        if on_done:
            on_done(row, files, len(rows), time.monotonic() - t0)
    order = {job["name"]: i for i, job in enumerate(jobs)}
    rows.sort(key=lambda r: order[r["name"]])
    return rows


def add_cluster_arguments(ap) -> None:
    """``--workers`` and ``--scheduler``, the arguments of :func:`dask_client`."""
    ap.add_argument("--workers", type=int, default=0, help="LocalCluster workers "
                    "(default: one per two cores, an episode's stack keeps about two busy)")
    ap.add_argument("--scheduler", help="tcp://HOST:PORT of a Dask scheduler")


def dask_client(scheduler: Optional[str], workers: Optional[int]):
    """(client, cluster): a Client of the Dask scheduler at ``scheduler`` (cluster None),
    or of a LocalCluster of ``workers`` single-threaded worker processes (default: half
    the cores, at least one)."""
    from distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler), None
    n = workers or max(1, (os.cpu_count() or 2) // 2)
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    return Client(cluster), cluster


def git_revision() -> str:
    root = Path(__file__).resolve().parents[3]
    try:
        return subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="search_benchmark",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="home")
    ap.add_argument("--settings", default="1-8")
    ap.add_argument("--homes", help="a directory of import_floorplans worlds: each "
                    "world's own settings instead of --world/--settings")
    ap.add_argument("--limit", type=int, default=0, help="with --homes: this many homes, "
                    "drawn with --seed (0: all)")
    ap.add_argument("--settings-per-home", type=int, default=0, help="with --homes: each "
                    "home's first N settings (0: all)")
    ap.add_argument("--runs", type=int, default=None,
                    help="runs a setting and strategy (default 3; with --homes 1)")
    ap.add_argument("--strategies", default="intelligent,uninformed")
    ap.add_argument("--seed", type=int, default=0, help="seed of run 0 (run k: seed + k)")
    ap.add_argument("--time-limit", type=float, default=1800.0, help="[s] sim time")
    ap.add_argument("--wall-limit", type=float, default=1500.0, help="[s] wall time")
    ap.add_argument("--rate-factor", type=float, default=0.0)
    add_cluster_arguments(ap)
    ap.add_argument("--out", default="search_benchmark_output")
    ap.add_argument("--summarize", action="store_true", help="run no episode: make "
                    "summary.md, the figures and the last line again from OUT/episodes.csv")
    args = ap.parse_args(argv)
    runs = args.runs if args.runs is not None else (1 if args.homes else 3)
    if args.summarize:
        csv_path = Path(args.out) / "episodes.csv"
        if not csv_path.is_file():
            print("search_benchmark: --summarize: no %s" % csv_path, file=sys.stderr)
            return 2
        rows = summary.read_csv(csv_path)
        if not rows:
            print("search_benchmark: --summarize: %s holds no episode" % csv_path,
                  file=sys.stderr)
            return 2
        reanalyse(rows, Path(args.out))
        write_outputs(rows, Path(args.out), by_home=bool(args.homes) or any(
            r.get("home") for r in rows))
        return 0

    from active_object_search.evaluation import homes
    from active_object_search.sim.world import WorldFormatError, load_world
    try:
        strategies = [s.strip() for s in args.strategies.split(",") if s.strip()]
        for s in strategies:
            if s not in STRATEGIES:
                raise ValueError("--strategies: unknown strategy %r (valid: %s)"
                                 % (s, ", ".join(STRATEGIES)))
        if runs < 1:
            raise ValueError("--runs must be >= 1, got %d" % runs)
        if args.settings_per_home < 0:
            raise ValueError("--settings-per-home must be >= 0, got %d"
                             % args.settings_per_home)
        if args.homes:
            paths = homes.home_files(Path(args.homes), args.limit, args.seed)
            jobs = homes.home_jobs(paths, strategies, runs, args.seed, args.time_limit,
                                   args.wall_limit, args.rate_factor,
                                   args.settings_per_home)
        else:
            world = load_world(args.world)
            settings = parse_settings(args.settings, list(world.settings))
            jobs = episode_jobs(args.world, world, settings, strategies, runs, args.seed,
                                args.time_limit, args.wall_limit, args.rate_factor)
    except (OSError, WorldFormatError, ValueError) as e:
        print("search_benchmark: %s" % e, file=sys.stderr)
        return 2

    out = Path(args.out)
    (out / "episodes").mkdir(parents=True, exist_ok=True)
    revision = git_revision()

    client, cluster = dask_client(args.scheduler, args.workers)
    print("search_benchmark: %d episodes on %s, revision %s" % (
        len(jobs), args.scheduler or "a LocalCluster of %d" % len(cluster.workers),
        revision or "?"), flush=True)

    finished: List[Dict] = []

    def on_done(row, files, done, elapsed):
        row["revision"] = revision
        ep_dir = out / "episodes" / row["name"]
        ep_dir.mkdir(parents=True, exist_ok=True)
        for name, data in files.items():
            (ep_dir / name).write_bytes(data)
        row["log"] = str(ep_dir / "launch.log")
        eta = elapsed / done * (len(jobs) - done)
        where = ("%s setting %s" % (row["home"], row["setting"]) if "home" in row
                 else "setting %s" % row["setting"])
        extra = ""
        if "oracle_s" in row:
            extra = " oracle=%.1f s x%.1f%s" % (
                float(row["oracle_s"]), float(row.get("time_to_oracle", math.nan)),
                " (%s)" % row["reason"] if row.get("reason") else "")
        print("[%d/%d] %s %-11s found=%d time=%.1f s path=%.1f m wall=%.0f s  "
              "%s%s  ETA %.0f min" % (done, len(jobs), where, row["strategy"],
                                      int(row["found"]), float(row["search_s"]),
                                      float(row["path_m"]),
                                      float(row.get("wall_s", math.nan)),
                                      row.get("outcome", ""), extra, eta / 60.0), flush=True)
        # the rows so far, so that a benchmark stopped early leaves what it measured
        finished.append(row)
        summary.write_csv(finished, out / "episodes.csv")

    try:
        rows = run_jobs(jobs, client, on_done=on_done)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    write_outputs(rows, out, by_home=bool(args.homes))
    return 0


def reanalyse(rows: Sequence[Dict], out: Path) -> None:
    """The trajectory analysis (homes.analyse_trajectory) again for every row whose
    episode folder holds its trajectory, with this code (the oracle is kept): a benchmark
    run with older code gets the newer columns. A row that cannot be analysed is kept as
    it was."""
    from active_object_search.evaluation import homes
    loaded = {}
    for row in rows:
        traj = out / "episodes" / str(row.get("name") or _episode_name(row)) / \
            "trajectory.csv"
        if not traj.is_file():
            continue
        try:
            if row["world"] not in loaded:
                loaded[row["world"]] = homes._world_scene(row["world"])
            homes.analyse_trajectory(row, row["world"], str(row["setting"]), traj,
                                     loaded[row["world"]])
        except Exception as e:  # noqa: BLE001 - keep the row as it was
            print("search_benchmark: --summarize: %s not analysed again: %s"
                  % (traj.parent.name, e), file=sys.stderr)


def _episode_name(row: Mapping) -> str:
    """The episode folder's name (the jobs' names, episode_jobs / homes.home_jobs)."""
    run = int(row.get("run", 0))
    if row.get("home"):
        return "%s_s%s_%s_r%d" % (row["home"], row["setting"], row["strategy"], run)
    return "s%s_%s_r%d" % (row["setting"], row["strategy"], run)


def write_outputs(rows: Sequence[Dict], out: Path, by_home: bool) -> str:
    """episodes.csv, summary.md and the figures; prints the tables and returns (and
    prints) the last line."""
    from active_object_search.evaluation import failures, homes
    summary.write_csv(rows, out / "episodes.csv")
    if by_home:
        tables = ["## By room count", homes.breakdown_table(rows, "rooms", "rooms"),
                  "## By object class", homes.breakdown_table(rows, "object", "object"),
                  "## Why episodes failed", failures.reason_table(rows),
                  "## Where the time went", homes.time_table(rows)]
        line = homes.homes_summary_line(rows)
        homes.plot_home_figures(rows, out)
    else:
        tables = [summary.summary_table(rows), "## Why episodes failed",
                  failures.reason_table(rows), "## Where the time went",
                  homes.time_table(rows)]
        line = summary.summary_line(rows)
        summary.plot_figures(rows, out)
    text = "\n\n".join(tables)
    (out / "summary.md").write_text(text + "\n\n" + line + "\n")
    print(text)
    print(line, flush=True)
    return line
