"""``mapping_benchmark``: the semantic room maps of issue 11 on the simulator.

Records the mapping node's input while the simulated robot visits every room of a world
(:mod:`.recorder`), runs the C++ offline runner ``mapping_offline`` over that bag (the
node's code, as fast as it can), scores its output directory against the world
(:mod:`.score`), writes a PNG per room (:mod:`.figures`) and ends with one line::

    table_top_recall=X object_auc=X room_type_accuracy=X doorways=N/N particles=N \
realtime_factor=X peak_rss_mb=X

(``realtime_factor`` and ``peak_rss_mb`` are the runner's). With ``--tour`` it checks
that the drive entered every room and crossed each room-to-room passage both ways (the
recorder's drive visits every room and returns to the start, which in a home without
loops crosses each doorway out and back; in a home with a loop, a passage of a loop the
drive went round is crossed one way only, and a loop not driven round is named), prints
the world's true room and doorway counts, has the runner answer the hybrid map's
services after the replay (``mapping_offline --hybrid-report 20``), draws the per-room
Object-Probability-Map figures (:mod:`.opm_figures`) and ends with the runner's line of
issue 12 instead::

    rooms=N doorways=N switches=N topo_srv_ms_p95=X opm_srv_ms_p95=X save_load_identical=B

``record_mapping_bag`` records the bag alone (for the mapping node's rostest).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

RUNNER = "mapping_offline"
SUMMARY_KEYS = ("particles", "realtime_factor", "peak_rss_mb")
HYBRID_KEYS = ("rooms", "doorways", "switches", "topo_srv_ms_p95", "opm_srv_ms_p95",
               "save_load_identical")
HYBRID_REPEATS = 20


class BenchmarkError(RuntimeError):
    """A one-line reason the benchmark cannot go on."""


def find_runner(explicit: Optional[str]) -> str:
    """The mapping_offline executable: --runner, $AOS_MAPPING_OFFLINE, the catkin
    workspace (devel/lib/active_object_search), PATH."""
    if explicit:
        if not (os.path.isfile(explicit) and os.access(explicit, os.X_OK)):
            raise BenchmarkError("runner %s is not an executable file" % explicit)
        return explicit
    env = os.environ.get("AOS_MAPPING_OFFLINE")
    if env:
        if not (os.path.isfile(env) and os.access(env, os.X_OK)):
            raise BenchmarkError("$AOS_MAPPING_OFFLINE=%s is not an executable file" % env)
        return env
    try:
        from catkin.find_in_workspaces import find_in_workspaces
        found = find_in_workspaces(search_dirs=["libexec"], project="active_object_search",
                                   path=RUNNER, first_match_only=True)
        if found:
            return found[0]
    except ImportError:
        pass
    which = shutil.which(RUNNER)
    if which:
        return which
    raise BenchmarkError("cannot find the %s executable; build it (catkin_make %s) or "
                         "pass --runner" % (RUNNER, RUNNER))


def parse_summary(stdout: str) -> Dict[str, str]:
    """The key=value pairs of the runner's last line that carries them all."""
    for line in reversed(stdout.strip().splitlines()):
        pairs = dict(kv.split("=", 1) for kv in line.split() if "=" in kv)
        if all(k in pairs for k in SUMMARY_KEYS):
            return pairs
    raise BenchmarkError("%s printed no summary line with %s" % (RUNNER, ", ".join(SUMMARY_KEYS)))


def hybrid_line(stdout: str) -> Optional[str]:
    """The runner's ``rooms=... save_load_identical=...`` line (``--hybrid-report``), or
    None."""
    for line in reversed(stdout.strip().splitlines()):
        keys = [kv.split("=", 1)[0] for kv in line.split() if "=" in kv]
        if tuple(keys) == HYBRID_KEYS:
            return line.strip()
    return None


def room_crossings(rooms: Sequence[Optional[str]]) -> Dict[Tuple[str, str], int]:
    """How often a drive went from one room into another, from the room of each pose in
    order (None: outside every room polygon, e.g. in a door opening; skipped)."""
    out: Dict[Tuple[str, str], int] = {}
    last: Optional[str] = None
    for r in rooms:
        if r is None:
            continue
        if last is not None and r != last:
            out[(last, r)] = out.get((last, r), 0) + 1
        last = r
    return out


def not_crossed_back(crossings: Dict[Tuple[str, str], int],
                     loops: Sequence[Sequence[str]] = ()) -> List[Tuple[str, str]]:
    """Room-to-room crossings without one the other way, sorted; a crossing along one of
    ``loops`` (driven round, see :func:`loops_driven`) is not counted."""
    on_loop = set()
    for loop in loops:
        for a, b in zip(loop, list(loop[1:]) + [loop[0]]):
            on_loop.add((a, b))
    return sorted(k for k in crossings if (k[1], k[0]) not in crossings and k not in on_loop)


def loops_driven(rooms: Sequence[Optional[str]]) -> List[List[str]]:
    """The loops a drive went round, from the room of each pose in order (None skipped):
    the rooms are kept on a stack; stepping back into the room below the top pops it (an
    excursion out and back), stepping into a room deeper in the stack closes a loop
    through the rooms above it (returned in driving order, at least three rooms), which
    are then popped."""
    stack: List[str] = []
    loops: List[List[str]] = []
    for r in rooms:
        if r is None or (stack and stack[-1] == r):
            continue
        if len(stack) >= 2 and stack[-2] == r:
            stack.pop()
        elif r in stack:
            k = stack.index(r)
            if len(stack) - k >= 3:
                loops.append(stack[k:])
            del stack[k + 1:]
        else:
            stack.append(r)
    return loops


def world_loops(world) -> int:
    """Independent loops of a world's room graph (rooms as nodes, doorways as edges, two
    doorways between the same rooms included): edges - nodes + connected components."""
    parent = {r.name: r.name for r in world.rooms}

    def find(a: str) -> str:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    edges = 0
    for d in world.doorways:
        a, b = d.rooms
        if a in parent and b in parent:
            edges += 1
            parent[find(a)] = find(b)
    components = len({find(r) for r in parent})
    return edges - len(parent) + components


def run_runner(runner: str, bag: Path, out: Path, particles: Optional[int], seed: int,
               params: Optional[str], hybrid_repeats: int = 0,
               rooms_out: Optional[Path] = None,
               rooms_objects: Sequence[int] = ()) -> Tuple[Dict[str, str], str]:
    """Runs the runner; its summary pairs and its whole stdout."""
    cmd = [runner, "--bag", str(bag), "--out", str(out), "--seed", str(seed)]
    if hybrid_repeats:
        cmd += ["--hybrid-report", str(hybrid_repeats)]
    if rooms_out is not None:
        cmd += ["--rooms-out", str(rooms_out)]
        if rooms_objects:
            cmd += ["--rooms-objects", ",".join(str(i) for i in rooms_objects)]
    if particles is not None:
        cmd += ["--particles", str(particles)]
    if params:
        cmd += ["--params", params]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as err:
        raise BenchmarkError("cannot run %s: %s" % (runner, err)) from None
    for line in proc.stdout.strip().splitlines():
        print("  %s: %s" % (RUNNER, line))
    if proc.returncode < 0:
        import signal
        raise BenchmarkError("%s was killed by signal %d (%s)" % (
            RUNNER, -proc.returncode, signal.Signals(-proc.returncode).name))
    if proc.returncode != 0:
        err = (proc.stderr.strip().splitlines() or ["(no message)"])[-1]
        raise BenchmarkError("%s failed (exit %d): %s" % (RUNNER, proc.returncode, err))
    return parse_summary(proc.stdout), proc.stdout


def _load_world(name: str):
    from active_object_search.sim.world import load_world
    try:
        return load_world(name)
    except (ValueError, KeyError, OSError) as err:
        raise BenchmarkError("bad world %r: %s" % (name, err)) from None


def _fmt(v: float) -> str:
    return "nan" if v != v else "%.3f" % v


def camera_table_coverage(summary, world, rooms: Sequence[str]) -> float:
    """Fraction of the table and desk footprint cells (world grid) where the main camera
    saw a surface above the ground during the drive: the recall a perfect 3D map would
    reach (the drive's share of a low table_top_recall)."""
    import numpy as np
    from active_object_search.core.geometry import Pose2D
    from active_object_search.mapping_eval.outputs import GridMap
    from active_object_search.mapping_eval.score import table_footprint
    seen = summary.camera_surface
    grid = GridMap(np.zeros(seen.shape, np.int8), summary.camera_surface_resolution,
                   np.asarray(summary.camera_surface_origin))
    rows, cols = table_footprint(grid, world, Pose2D(), rooms)
    if len(rows) == 0:
        return float("nan")
    on = (rows >= 0) & (cols >= 0) & (rows < seen.shape[0]) & (cols < seen.shape[1])
    return float(seen[rows[on], cols[on]].sum() / len(rows))


def benchmark(args: argparse.Namespace) -> int:
    from active_object_search.core.geometry import Pose2D
    from active_object_search.mapping_eval.figures import room_figures
    from active_object_search.mapping_eval.outputs import (ContractError, read_output,
                                                           read_room_outputs)
    from active_object_search.mapping_eval.recorder import (RecordSummary, RecorderOptions,
                                                            record_bag)
    from active_object_search.core import vocab
    from active_object_search.mapping_eval.score import (FALSE_OBSTACLE_TOLERANCE,
                                                         fit_room_frame, never_detected, score,
                                                         score_rooms, true_obstacle_distance)
    from active_object_search.nodes.simulator import TIME_OFFSET

    world = _load_world(args.world)
    if args.figure_class:
        from active_object_search.core import vocab
        try:
            if vocab.objects().lookup(args.figure_class).object_id is None:
                raise BenchmarkError("--figure-class %s is not one of the 61 used classes"
                                     % args.figure_class)
        except vocab.UnknownNameError:
            raise BenchmarkError("--figure-class: unknown class %r" % args.figure_class) \
                from None
    runner = find_runner(args.runner)
    out = Path(args.out or os.path.join(tempfile.gettempdir(), "mapping_benchmark"))
    out.mkdir(parents=True, exist_ok=True)
    bag = Path(args.bag) if args.bag else out / "mapping_input.bag"
    side = Path(str(bag) + ".json")
    maps = out / "maps"
    if maps.exists():
        shutil.rmtree(maps)
    maps.mkdir()
    if args.bag and bag.is_file() and side.is_file():
        try:
            summary = RecordSummary.from_json_dict(json.loads(side.read_text()))
        except (ValueError, KeyError, TypeError) as err:
            raise BenchmarkError("%s: not a recording summary: %s" % (side, err)) from None
        if summary.world != world.name:
            raise BenchmarkError("%s was recorded in world %s, not %s"
                                 % (bag, summary.world, world.name))
        print("reusing the recording %s" % bag)
    else:
        t0 = time.monotonic()
        try:
            opts = RecorderOptions(seed=args.seed, start=args.start or "")
            if args.max_time is not None:
                opts = dataclasses.replace(opts, max_time=args.max_time)
            summary = record_bag(world, str(bag), opts)
        except KeyError as err:
            raise BenchmarkError(str(err).strip("'\"")) from None
        t_rec = time.monotonic() - t0
        side.write_text(json.dumps(summary.to_json_dict()))
        print("recorded in %.0f s wall" % t_rec)
    print("world %s: drove %.1f m in %.0f s simulated through %s (%d collisions): %s"
          % (world.name, summary.path_length_m, summary.sim_s, ", ".join(summary.rooms_visited),
             summary.collisions,
             ", ".join("%s %d" % (k, v) for k, v in summary.messages.items())))
    if summary.rooms_unreachable:
        print("rooms not reachable on the planned tour: %s" % ", ".join(summary.rooms_unreachable))
    if args.tour:
        room_of = [world.room_at(x, y) for _, x, y, _ in summary.truth]
        names = [r.name if r is not None else None for r in room_of]
        crossings = room_crossings(names)
        loops = loops_driven(names)
        n_loops = world_loops(world)
        missing = [r.name for r in world.rooms if r.name not in summary.rooms_visited]
        print("tour: world %s has rooms=%d doorways=%d loops=%d (the true counts)"
              % (world.name, len(world.rooms), len(world.doorways), n_loops))
        print("tour: crossings %s" % (", ".join("%s->%s %d" % (a, b, n) for (a, b), n
                                                 in sorted(crossings.items())) or "none"))
        for loop in loops:
            print("tour: loop driven round: %s" % " -> ".join(loop + [loop[0]]))
        back = not_crossed_back(crossings, loops)
        if missing or back or (n_loops and not loops):
            print("tour: WARNING rooms not entered: %s; not crossed back: %s%s" % (
                ", ".join(missing) or "none",
                ", ".join("%s->%s" % k for k in back) or "none",
                "; the world has a loop the drive did not go round" if n_loops and not loops
                else ""))
        else:
            print("tour: every room entered, every crossing made both ways%s"
                  % (" or along a loop driven round" if loops else ""))
    t0 = time.monotonic()
    rooms_dir = out / "rooms"
    if rooms_dir.exists():
        shutil.rmtree(rooms_dir)
    figure_ids: List[int] = []
    if args.tour:
        from active_object_search.mapping_eval.opm_figures import figure_classes
        figure_ids = figure_classes(world)
        if args.figure_class:
            from active_object_search.core import vocab
            figure_ids = [int(vocab.objects().lookup(args.figure_class).object_id)]
    runner_summary, runner_out = run_runner(runner, bag, maps, args.particles, args.seed,
                                            args.params, HYBRID_REPEATS if args.tour else 0,
                                            rooms_dir if args.tour else None, figure_ids)
    print("%s: %.0f s wall" % (RUNNER, time.monotonic() - t0))
    hybrid = hybrid_line(runner_out) if args.tour else None
    if args.tour and hybrid is None:
        raise BenchmarkError("%s --hybrid-report printed no line with %s"
                             % (RUNNER, ", ".join(HYBRID_KEYS)))
    try:
        output = read_output(maps)
        room_outputs = read_room_outputs(maps)
    except ContractError as err:
        raise BenchmarkError("%s output does not match the contract: %s" % (RUNNER, err)) from None
    start = Pose2D(*summary.start)
    seen = summary.seen_classes()
    current = score(output, world, start, seen_classes=seen, rooms=summary.rooms_visited)
    assignment: Dict[str, int] = {}
    frames: Dict[int, Pose2D] = {}
    if room_outputs:
        truth = np.asarray(summary.truth, dtype=float).reshape(-1, 4)
        for rid, o in sorted(room_outputs.items()):
            f = fit_room_frame(o.trajectory, truth, TIME_OFFSET)
            if f is not None:
                frames[rid] = f
                print("mapped room %d: frame %+.3f m, %+.3f m, %+.2f deg from the start pose "
                      "(fitted to its trajectory's true poses)"
                      % (rid, f.x - start.x, f.y - start.y,
                         math.degrees(math.remainder(f.theta - start.theta, math.tau))))
        obstacles = true_obstacle_distance(world)      # the same world for both scores
        unaligned = score_rooms(room_outputs, world, start, seen_classes=seen,
                                driven=summary.rooms_visited,
                                obstacle_distance=obstacles).scores
        rs = score_rooms(room_outputs, world, start, seen_classes=seen,
                         driven=summary.rooms_visited, frames=frames,
                         obstacle_distance=obstacles)
        s, assignment = rs.scores, rs.assignment
        print("navigation maps: %d occupied cells in the rooms driven, %d of them farther than "
              "%.2f m from every true obstacle (false obstacles: %s)"
              % (rs.occupied_cells, rs.false_obstacles, FALSE_OBSTACLE_TOLERANCE,
                 _fmt(rs.false_obstacles / rs.occupied_cells if rs.occupied_cells
                      else float("nan"))))
        for rid, sc in sorted(rs.per_room.items()):
            print("mapped room %d holds %s: table tops %s of %d cells, object AUC %s, "
                  "room types %s of %d cells, doorways %d"
                  % (rid, ", ".join(sc.rooms_driven), _fmt(sc.table_top_recall),
                     sc.table_cells, _fmt(sc.object_auc), _fmt(sc.room_type_accuracy),
                     sc.room_type_cells, len(room_outputs[rid].doorways)))
        print("every room in the start pose's frame (not fitted): table_top_recall=%s "
              "object_auc=%s room_type_accuracy=%s"
              % (_fmt(unaligned.table_top_recall), _fmt(unaligned.object_auc),
                 _fmt(unaligned.room_type_accuracy)))
        print("the current room's maps alone (scored against every room driven): "
              "table_top_recall=%s object_auc=%s room_type_accuracy=%s"
              % (_fmt(current.table_top_recall), _fmt(current.object_auc),
                 _fmt(current.room_type_accuracy)))
    else:
        s = current
    print("table and desk tops: %d footprint cells in %s, recall %s (the camera saw "
          "%s of them at all)" % (s.table_cells, ", ".join(s.rooms_driven),
                                  _fmt(s.table_top_recall), _fmt(camera_table_coverage(
                                      summary, world, s.rooms_driven))))
    for a in s.class_aucs:
        print("  object %-14s positives %5d negatives %6d  AUC %s"
              % (a.name, a.positives, a.negatives, _fmt(a.auc)))
    scored = [a for a in s.class_aucs if a.auc == a.auc]
    print("object maps: %d classes placed and seen, %d with occupied voxels scored, "
          "mean AUC %s" % (len(s.class_aucs), len(scored), _fmt(s.object_auc)))
    undetected = never_detected(list(room_outputs.values()) or [output],
                                [a.object_id for a in scored])
    if undetected:
        print("object maps: never detected on this drive (no voxel above twice the prior): %s"
              % ", ".join(vocab.objects().name(c) for c in undetected))
    print("room types: %d camera-seen free cells, accuracy %s"
          % (s.room_type_cells, _fmt(s.room_type_accuracy)))
    n_mapped = (sum(len(o.doorways) for o in room_outputs.values()) if room_outputs
                else len(output.doorways))
    print("doorways: %d mapped, found %d/%d, false %d"
          % (n_mapped, s.doorways_found, s.doorways_total, s.doorways_false))
    figures = Path(args.figures) if args.figures else out / "figures"
    written = {}
    for r in world.rooms:       # each room drawn from the maps it was scored on
        rid = assignment.get(r.name)
        source = room_outputs.get(rid, output) if rid is not None else output
        written.update(room_figures(source, world, frames.get(rid, start), [r.name],
                                    figures, args.figure_class))
    for name, p in written.items():
        print("figure %s: %s" % (name, p))
    if args.tour and rooms_dir.is_dir():
        from active_object_search.mapping_eval.opm_figures import opm_figures
        for room_id, p in sorted(opm_figures(rooms_dir, world, start, figures,
                                             figure_ids).items()):
            print("figure room %d (Object-Probability-Maps): %s" % (room_id, p))
    if not args.keep_bag and not args.bag:
        bag.unlink()
    print("table_top_recall=%s object_auc=%s room_type_accuracy=%s doorways=%d/%d "
          "particles=%s realtime_factor=%s peak_rss_mb=%s"
          % (_fmt(s.table_top_recall), _fmt(s.object_auc), _fmt(s.room_type_accuracy),
             s.doorways_found, s.doorways_total, runner_summary["particles"],
             runner_summary["realtime_factor"], runner_summary["peak_rss_mb"]))
    if hybrid is not None:
        print(hybrid)
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="mapping_benchmark", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--world", default="home", help="built-in world name or world file")
    ap.add_argument("--start", help="named start pose (default: the first)")
    ap.add_argument("--particles", type=int, help="particles (default: the runner's)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", help="working directory (the bag and its summary "
                    "mapping_input.bag.json, maps/, figures/)")
    ap.add_argument("--figures", help="folder of the PNGs (default: OUT/figures)")
    ap.add_argument("--figure-class", help="object class of the third panel "
                    "(default: per room, see docs/mapping_benchmark.md)")
    ap.add_argument("--runner", help="path of the mapping_offline executable")
    ap.add_argument("--params", help="YAML of mapping parameters passed to the runner")
    ap.add_argument("--keep-bag", action="store_true", help="keep OUT/mapping_input.bag")
    ap.add_argument("--bag", help="the recording to use: reused when it and its summary "
                    "BAG.json exist (from an earlier --bag run or record_mapping_bag), "
                    "else recorded there and kept")
    ap.add_argument("--max-time", type=float, help="stop the drive after this many "
                    "simulated seconds (a smoke test; the scores then cover less)")
    ap.add_argument("--tour", action="store_true", help="check the drive entered every "
                    "room and crossed back, and end with the hybrid map's line (rooms, "
                    "doorways, switches, service times, save + load; docs/mapping.md)")
    args = ap.parse_args(argv)
    if args.particles is not None and args.particles < 1:
        ap.error("--particles must be >= 1")
    if args.max_time is not None and not args.max_time > 0:
        ap.error("--max-time must be > 0")
    try:
        return benchmark(args)
    except BenchmarkError as err:
        print("mapping_benchmark: %s" % err, file=sys.stderr)
        return 1
    except OSError as err:
        print("mapping_benchmark: %s" % err, file=sys.stderr)
        return 1


def record_main(argv: Optional[Sequence[str]] = None) -> int:
    """``record_mapping_bag``: the mapping node's input on the simulator, as a bag."""
    ap = argparse.ArgumentParser(prog="record_mapping_bag", description=record_main.__doc__)
    ap.add_argument("--world", default="home", help="built-in world name or world file")
    ap.add_argument("--start", help="named start pose (default: the first)")
    ap.add_argument("--out", required=True, help="bag file to write")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-time", type=float, default=None,
                    help="stop after this many simulated seconds (default: the whole tour)")
    ap.add_argument("--no-spin", action="store_true", help="no turn on the spot per room")
    ap.add_argument("--raw", action="store_true", help="also the raw scans and the door "
                    "camera clouds (the perception nodes' input, for bag rostests)")
    args = ap.parse_args(argv)
    from active_object_search.mapping_eval.recorder import RecorderOptions, record_bag
    try:
        world = _load_world(args.world)
        opts = RecorderOptions(seed=args.seed, start=args.start or "")
        if args.max_time is not None:
            if not args.max_time > 0:
                raise BenchmarkError("--max-time must be > 0")
            opts = dataclasses.replace(opts, max_time=args.max_time)
        if args.no_spin:
            opts = dataclasses.replace(opts, spin_rate=0.0)
        if args.raw:
            opts = dataclasses.replace(opts, raw=True)
        try:
            summary = record_bag(world, args.out, opts)
            Path(args.out + ".json").write_text(json.dumps(summary.to_json_dict()))
        except KeyError as err:
            raise BenchmarkError(str(err).strip("'\"")) from None
        except OSError as err:
            raise BenchmarkError("cannot write %s: %s" % (args.out, err)) from None
    except BenchmarkError as err:
        print("record_mapping_bag: %s" % err, file=sys.stderr)
        return 1
    print("world %s: %.0f s simulated, %.1f m through %s; %s"
          % (world.name, summary.sim_s, summary.path_length_m,
             ", ".join(summary.rooms_visited),
             ", ".join("%s %d" % (k, v) for k, v in summary.messages.items())))
    print("wrote %s and its summary %s.json" % (args.out, args.out))
    return 0
