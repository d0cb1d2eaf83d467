"""slam_benchmark: the RBPF SLAM over a whole CARMEN log, scored with the Kümmerle et al.
2009 relation metric.

Runs the C++ offline runner (``slam_offline``, the same core the node uses) once, fills in
the poses of the scans the filter did not process (forward and blended, see fill_in), and
prints the errors, the particle count and the real-time factor (log duration / the runner's
processing wall time). Writes the corrected trajectory (every scan, blended fill-in) and a
PNG of the final map (the best particle's scans re-registered along its path). Without
``--relations`` (a log nobody has relations for) it writes the same files and prints the
real-time factor but no errors. The beam angles follow from the FLASER beam count (180/181
beams 1 deg apart, 360/361 0.5 deg apart from -90 deg, ...: carmen.beam_layout);
``--angle-min-deg`` / ``--angle-increment-deg`` override them.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from . import carmen, fill_in, plot, relations
from .sim_drive import SimBenchmarkError


def find_runner(explicit: str | None) -> str:
    """The slam_offline executable: --runner, $AOS_SLAM_OFFLINE, the catkin workspace, PATH."""
    if explicit:
        return explicit
    env = os.environ.get("AOS_SLAM_OFFLINE")
    if env:
        return env
    try:
        from catkin.find_in_workspaces import find_in_workspaces
        found = find_in_workspaces(search_dirs=["libexec"], project="active_object_search",
                                   path="slam_offline", first_match_only=True)
        if found:
            return found[0]
    except ImportError:
        pass
    which = shutil.which("slam_offline")
    if which:
        return which
    raise SystemExit("slam_benchmark: cannot find the slam_offline executable; build the "
                     "workspace (make build) or pass --runner")


def parse_runner_output(text: str) -> dict[str, str]:
    """The key=value pairs of the runner's summary line."""
    for line in reversed(text.strip().splitlines()):
        if "processing_wall_s=" in line:
            return dict(kv.split("=", 1) for kv in line.split() if "=" in kv)
    raise ValueError(f"slam_offline printed no summary line:\n{text}")


SIM_KEYS = ("iou_free", "iou_occupied", "iou_occupied_tol1", "occupied_precision_tol1",
            "free_precision", "coverage", "final_pose_err_m", "final_yaw_err_deg",
            "odom_final_err_m", "path_length_m", "path_err_mean_m", "path_err_aligned_mean_m",
            "scan_precision_aligned_tol1")


def print_sim_figures(f: dict, seed: int, wall: float) -> None:
    rooms = f"{int(f['rooms_visited'])}/{int(f['rooms'])} rooms"
    if f["unreachable"]:
        rooms += f" (unreachable: {', '.join(f['unreachable'])})"
    done = "" if f["drive_completed"] else " (stopped before the end: stalled or out of time)"
    print(f"world {f['world']}: scripted drive of {f['path_length_m']:.1f} m in "
          f"{f['drive_s']:.0f} s simulated ({int(f['scans'])} scans){done}, {rooms}, "
          f"{int(f['collisions'])} collisions, "
          f"{f['narrow_m']:.1f} m of the plan closer than the preferred clearance, "
          f"seed {seed}, {wall:.1f} s wall")
    print(f"map vs ground truth: free IoU {f['iou_free']:.3f}, occupied IoU {f['iou_occupied']:.3f} "
          f"(within one cell: {f['iou_occupied_tol1']:.3f}); {100 * f['occupied_precision_tol1']:.1f} % "
          f"of mapped walls within one cell of a true obstacle, {100 * f['free_precision']:.1f} % of "
          f"mapped free cells truly free; {100 * f['coverage']:.1f} % of the known truth mapped")
    print(f"final pose error: SLAM {f['final_pose_err_m']:.3f} m / {f['final_yaw_err_deg']:.2f} deg, "
          f"odometry {f['odom_final_err_m']:.3f} m / {f['odom_final_yaw_err_deg']:.2f} deg")
    print(f"smoothed path vs truth: mean {f['path_err_mean_m']:.3f} m, max "
          f"{f['path_err_max_m']:.3f} m; after the best rigid alignment (rotation "
          f"{f['align_rot_deg']:.2f} deg, shift {f['align_shift_m']:.3f} m) mean "
          f"{f['path_err_aligned_mean_m']:.3f} m; scan endpoints within one cell of a true "
          f"obstacle: {100 * f['scan_precision_true_tol1']:.1f} % from the true poses, "
          f"{100 * f['scan_precision_tol1']:.1f} % from the SLAM poses, "
          f"{100 * f['scan_precision_aligned_tol1']:.1f} % aligned", flush=True)


def world_files(folder: str, limit: int | None) -> list[Path]:
    """The world files (``*.yaml`` but import_floorplans' ``summary.yaml``) of a folder,
    sorted, the first ``limit``."""
    d = Path(folder)
    if not d.is_dir():
        raise FileNotFoundError(f"--homes {folder}: no such folder")
    files = sorted(p for p in d.glob("*.yaml") if p.name != "summary.yaml")
    if not files:
        raise FileNotFoundError(f"--homes {folder}: no world files (*.yaml) in it")
    return files[:limit] if limit is not None else files


def sim_benchmark(args, params: dict[str, str]) -> int:
    from . import sim_drive
    params = {k: v for k, v in params.items() if k != "particles"}
    runner = find_runner(args.runner)
    out = Path(args.out_dir)
    if not args.homes:
        t0 = time.monotonic()
        f = sim_drive.run(args.sim_world, runner, args.particles, args.seed, out, params)
        print_sim_figures(f, args.seed, time.monotonic() - t0)
        print(f"wrote {out / 'slam_sim_map.png'}")
        print(" ".join(f"{k}={f[k]:.4f}" for k in SIM_KEYS)
              + f" rooms_visited={int(f['rooms_visited'])}/{int(f['rooms'])}"
              f" drive_completed={int(f['drive_completed'])} particles={args.particles}")
        return 0
    results = []
    for wf in world_files(args.homes, args.limit):
        t0 = time.monotonic()
        try:
            f = sim_drive.run(str(wf), runner, args.particles, args.seed, out, params,
                              png_name=f"slam_sim_map_{wf.stem}.png")
        except (sim_drive.SimBenchmarkError, ValueError) as err:
            # one bad home is reported and counted, the others still run
            print(f"world {wf.stem}: failed: {one_line(err)}", flush=True)
            results.append(None)
            continue
        print_sim_figures(f, args.seed, time.monotonic() - t0)
        results.append(f)
    ok = [f for f in results if f is not None]
    print(f"wrote {out}/slam_sim_map_<world>.png")
    line = f"homes={len(ok)} failed={len(results) - len(ok)}"
    if ok:
        err = np.array([f["final_pose_err_m"] for f in ok])
        line += (f" rooms_visited={int(sum(f['rooms_visited'] for f in ok))}"
                 f"/{int(sum(f['rooms'] for f in ok))}"
                 f" drives_completed={int(sum(f['drive_completed'] for f in ok))}"
                 f" final_pose_err_mean_m={err.mean():.4f} final_pose_err_max_m={err.max():.4f}"
                 f" odom_final_err_mean_m={np.mean([f['odom_final_err_m'] for f in ok]):.4f}"
                 f" occupied_precision_tol1_mean="
                 f"{np.mean([f['occupied_precision_tol1'] for f in ok]):.4f}"
                 f" free_precision_mean={np.mean([f['free_precision'] for f in ok]):.4f}"
                 f" path_length_mean_m={np.mean([f['path_length_m'] for f in ok]):.1f}")
    print(line + f" particles={args.particles}")
    return 0 if len(ok) == len(results) else 1


def one_line(err: BaseException) -> str:
    """The first line of an error's message (a runner's output can follow it)."""
    text = str(err).strip() or type(err).__name__
    return text.splitlines()[0]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="slam_benchmark", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--log", help="CARMEN log (.clf or .clf.gz)")
    ap.add_argument("--relations", help="Kümmerle relations file")
    ap.add_argument("--sim-world", metavar="WORLD",
                    help="instead of a log: a scripted drive through a simulator world "
                         "(e.g. home), ending with the robot standing 5 s, the filter with "
                         "temporalUpdate 4 s unless --param sets it; prints map IoU against "
                         "the ground truth and the final pose error")
    ap.add_argument("--homes", metavar="DIR",
                    help="instead of a log: the --sim-world drive in every world file of DIR "
                         "(e.g. import_floorplans' output), one line each and a summary")
    ap.add_argument("--limit", type=int, default=None, metavar="N",
                    help="with --homes: only the first N world files (sorted by name)")
    ap.add_argument("--particles", type=int, default=30)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out-dir", default=os.path.join(tempfile.gettempdir(), "slam_benchmark"),
                    help="where the trajectory and map PNG go (created; default: %(default)s)")
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                    help="slam_gmapping-named filter parameter, e.g. linearUpdate=0.5")
    ap.add_argument("--runner", help="path of the slam_offline executable")
    ap.add_argument("--refine", action="store_true",
                    help="also score a refined fill-in: every unprocessed scan scan-matched "
                         "against the final map from its blended pose (this package's addition)")
    ap.add_argument("--refine-sigma", type=float, default=0.005,
                    help="score sigma of the refinement matcher [m^2] (the filter's is 0.05)")
    ap.add_argument("--max-dt", type=float, default=0.1,
                    help="largest relation-to-scan time gap [s]")
    ap.add_argument("--angle-min-deg", type=float, default=None,
                    help="with --log: the first beam's angle [deg] (default: inferred from "
                         "the beam count, -90 for 180/181/360/361 beams)")
    ap.add_argument("--angle-increment-deg", type=float, default=None,
                    help="with --log: the angle between beams [deg] (default: inferred from "
                         "the beam count: 1 for 180/181 beams, 0.5 for 360/361, ...)")
    args = ap.parse_args(argv)

    params: dict[str, str] = {}
    for p in args.param:
        if "=" not in p:
            ap.error(f"--param expects NAME=VALUE, got {p!r}")
        k, v = p.split("=", 1)
        params[k] = v
    params["particles"] = str(args.particles)
    try:
        lin = float(params.get("linearUpdate", 1.0))
        ang = float(params.get("angularUpdate", 0.5))
    except ValueError as err:
        ap.error(f"--param linearUpdate / angularUpdate: {err}")

    if args.particles < 1:
        ap.error(f"--particles must be at least 1, got {args.particles}")
    if args.limit is not None and args.limit < 1:
        ap.error(f"--limit must be at least 1, got {args.limit}")
    if args.sim_world and args.homes:
        ap.error("--sim-world and --homes exclude each other")
    try:
        if args.sim_world or args.homes:
            return sim_benchmark(args, params)
        if not args.log:
            ap.error("--log is required (or --sim-world / --homes)")
        return log_benchmark(args, params, lin, ang)
    except (OSError, ValueError, SimBenchmarkError) as err:
        # a bad world, an unreachable start, a missing or malformed file: one line, exit 1
        print(f"slam_benchmark: {one_line(err)}", file=sys.stderr)
        return 1


def log_benchmark(args, params: dict[str, str], lin: float, ang: float) -> int:
    """The relation-metric benchmark over a CARMEN log (see the module's docstring)."""
    for name, path in (("--log", args.log), ("--relations", args.relations)):
        if path is not None and not os.path.isfile(path):
            raise FileNotFoundError(f"{name} {path}: no such file")
    log = carmen.read_carmen(args.log)
    rel = relations.read_relations(args.relations) if args.relations else None
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    runner = find_runner(args.runner)
    with tempfile.TemporaryDirectory() as tmp:
        traj_f, online_f, map_f = (Path(tmp) / n for n in ("traj.txt", "online.txt", "map.pgm"))
        cmd = [runner, "--log", args.log, "--seed", str(args.seed), "--trajectory", str(traj_f),
               "--online", str(online_f), "--map", str(map_f)]
        for k, v in params.items():
            cmd += [f"--{k}", v]
        for flag, value in (("--angle-min-deg", args.angle_min_deg),
                            ("--angle-increment-deg", args.angle_increment_deg)):
            if value is not None:
                cmd += [flag, repr(value)]
        refined_f = Path(tmp) / "refined.txt"
        if args.refine:
            cmd += ["--refined", str(refined_f), "--refine-sigma", str(args.refine_sigma)]
        t0 = time.monotonic()
        proc = subprocess.run(cmd, capture_output=True, text=True)
        runner_wall = time.monotonic() - t0
        if proc.returncode != 0:
            sys.stderr.write(proc.stderr)
            raise SystemExit(f"slam_benchmark: slam_offline failed (exit {proc.returncode})")
        summary = parse_runner_output(proc.stdout)
        traj = np.loadtxt(traj_f, ndmin=2)
        online = np.loadtxt(online_f, ndmin=2)
        idx = traj[:, 0].astype(int)
        processed_poses = traj[:, 2:5]
        if len(online) != len(log.stamps):
            raise SystemExit(f"runner saw {len(online)} scans, the Python reader {len(log.stamps)}")
        forward = fill_in.fill_forward(log.odometry, idx, processed_poses)
        blended = fill_in.fill_blended(log.odometry, idx, processed_poses, lin, ang)
        e_refined = None
        if rel is not None:
            e_blend = relations.relation_errors(log.stamps, blended, rel, args.max_dt)
            e_fwd = relations.relation_errors(log.stamps, forward, rel, args.max_dt)
            e_online = relations.relation_errors(log.stamps, online[:, 2:5], rel, args.max_dt)
            e_odom = relations.relation_errors(log.stamps, log.odometry, rel, args.max_dt)
            if args.refine:
                refined = np.loadtxt(refined_f, ndmin=2)[:, 2:5]
                e_refined = relations.relation_errors(log.stamps, refined, rel, args.max_dt)
        traj_out = out / "slam_trajectory.txt"
        np.savetxt(traj_out, np.column_stack([np.arange(len(blended)), log.stamps, blended,
                                              np.isin(np.arange(len(blended)), idx)]),
                   fmt=["%d", "%.6f", "%.5f", "%.5f", "%.6f", "%d"],
                   header="scan_index stamp x y theta processed (blended fill-in)")
        png_out = out / "slam_map.png"
        plot.map_png_with_trajectory(map_f, blended, png_out)

    wall = float(summary["processing_wall_s"])
    rtf = log.duration / wall if wall > 0 else float("inf")
    beams = (f"{summary.get('beams', '?')} beams from {summary.get('angle_min_deg', '?')} deg, "
             f"{summary.get('angle_increment_deg', '?')} deg apart")
    print(f"log: {args.log}: {len(log.stamps)} scans over {log.duration:.1f} s ({beams}); "
          + (f"{len(rel.t1)} relations" if rel is not None else "no relations (no errors)"))
    print(f"filter: {summary['processed']} scans processed, {summary['resamplings']} resamplings, "
          f"best particle changed lineage {summary.get('best_switches', '?')} times, "
          f"{args.particles} particles, seed {args.seed}, params {params}")
    print(f"time: processing {wall:.2f} s wall ({float(summary['processing_cpu_s']):.2f} s CPU, "
          f"one thread), runner total {runner_wall:.2f} s incl. reading")
    if rel is None:
        print(f"wrote {traj_out} and {png_out}")
        print(f"scans={len(log.stamps)} processed={summary['processed']} "
              f"real_time_factor={rtf:.1f} particles={args.particles}")
        return 0
    named = [("blended", e_blend), ("forward", e_fwd), ("online", e_online), ("odometry", e_odom)]
    if e_refined is not None:
        named.insert(2, ("refined", e_refined))
        print(f"refinement: {float(summary.get('refine_s', 'nan')):.2f} s wall (sigma {args.refine_sigma})")
    for name, e in named:
        print(f"{name:>9}: trans {e.trans_mean:.4f} +- {e.trans_std:.4f} m, "
              f"rot {e.rot_mean_deg:.3f} +- {e.rot_std_deg:.3f} deg")
    print(f"wrote {traj_out} and {png_out}")
    print(f"trans_err_mean={e_blend.trans_mean:.4f} trans_err_std={e_blend.trans_std:.4f} "
          f"rot_err_mean_deg={e_blend.rot_mean_deg:.3f} rot_err_std_deg={e_blend.rot_std_deg:.3f} "
          f"trans_err_mean_forward={e_fwd.trans_mean:.4f} real_time_factor={rtf:.1f} "
          f"particles={args.particles}")
    return 0
