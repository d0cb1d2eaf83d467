"""search_episode: one whole search in the simulator, the way ``make demo`` runs it.

    scripts/ros_env rosrun active_object_search search_episode --world home --setting 7
    scripts/ros_env rosrun active_object_search search_episode --object remote --start 3

Prints a progress line whenever the task or the room changes (and every 30 s of sim time),
then one result line ``found=1 search_s=X path_m=X rooms_visited=N ...``; writes the launch
log, ``trajectory.csv``, ``trajectory.png`` (thesis figure 7.27) and ``result.json`` into
``--out``. Exits 0 when the object was found, 1 when it was not, 2 on a usage error.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Optional, Sequence

from active_object_search.evaluation.episode import (STRATEGIES, UNTIL, EpisodeSpec,
                                                     record_topics, run_episode,
                                                     spec_for_setting)

RESULT_KEYS = ("found", "search_s", "path_m", "rooms_visited", "position_error_m",
               "collisions", "detections", "detections_near", "high_confidence",
               "realtime_factor", "wall_s", "outcome")
FAULT_KEYS = ("scenario", "completed", "crashes", "map_loss", "task_s")


def result_line(row) -> str:
    def fmt(v):
        if isinstance(v, float):
            return "nan" if math.isnan(v) else "%g" % v
        return str(v)
    keys = RESULT_KEYS + (FAULT_KEYS if "scenario" in row else ())
    return " ".join("%s=%s" % (k, fmt(row.get(k, ""))) for k in keys)


def main(argv: Optional[Sequence[str]] = None, record: bool = False) -> int:
    prog = "record_episode" if record else "search_episode"
    ap = argparse.ArgumentParser(
        prog=prog, description=(RECORD_DOC if record else __doc__).splitlines()[0])
    if record:
        ap.add_argument("--bag", required=True, help="bag file to write")
        ap.add_argument("--topics", default="mapping,raw,truth",
                        help="topic sets: mapping (the mapping node's input), raw (the "
                        "perception nodes' input), truth (the simulator's ground truth)")
        ap.add_argument("--no-clouds", action="store_true",
                        help="leave the point clouds and images out (a small bag)")
    ap.add_argument("--world", default="home", help="built-in world name or world file")
    ap.add_argument("--setting", help="one of the world's search settings (home: 1-8, "
                    "thesis table 7.3); sets --object and --start")
    ap.add_argument("--object", default="spoon", help="COCO class to search")
    ap.add_argument("--start", default="1", help="named start pose of the world")
    ap.add_argument("--strategy", default="intelligent", choices=STRATEGIES)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--rate-factor", type=float, default=0.0,
                    help="sim seconds per wall second (0 = as fast as the stack runs)")
    ap.add_argument("--time-limit", type=float, default=1800.0, help="[s] sim time")
    ap.add_argument("--wall-limit", type=float, default=1500.0, help="[s] wall time")
    ap.add_argument("--out", default="search_output", help="directory for the log, "
                    "trajectory CSV and PNG, result.json")
    ap.add_argument("--found-radius", type=float, default=0.5,
                    help="[m] a find farther than this from every object of the class "
                    "is outcome wrong_position, found=0")
    ap.add_argument("--faults", default="", help="a fault scenario file "
                    "(config/faults/*.yaml, docs/reliability.md): the stack runs with the "
                    "fault_injector, driver faults are executed by this episode, and the "
                    "result line adds completed, crashes, map_loss, task_s")
    ap.add_argument("--autosave-period", type=float, default=0.0,
                    help="[s] the mapping node saves its map into OUT/map this often "
                    "(0: never); a respawned node loads it")
    ap.add_argument("--until", default="result", choices=UNTIL,
                    help="result: the search's own end; all_rooms: also end once every "
                    "room of the world was entered (fault_benchmark's short task)")
    ap.add_argument("--debug-views", action="store_true",
                    help="the low-level planner writes one npz per view-pose decision "
                    "into OUT/views (docs/low_level_planner.md)")
    args = ap.parse_args(argv)

    from active_object_search.core.vocab import UnknownNameError, objects
    from active_object_search.sim.world import WorldFormatError, load_world
    try:
        world = load_world(args.world)
        common = dict(strategy=args.strategy, seed=args.seed, rate_factor=args.rate_factor,
                      time_limit=args.time_limit, wall_limit=args.wall_limit,
                      debug_views=args.debug_views, found_radius=args.found_radius,
                      faults=args.faults, autosave_period=args.autosave_period,
                      until=args.until)
        if record:
            bag = Path(args.bag).resolve()
            if not bag.parent.is_dir():
                raise ValueError("--bag: no directory %s" % bag.parent)
            common.update(record_bag=str(bag), record_topics=tuple(record_topics(
                [t.strip() for t in args.topics.split(",") if t.strip()],
                clouds=not args.no_clouds)))
        if args.faults:
            from active_object_search.faults.scenario import load_scenario
            load_scenario(args.faults)
        if args.setting:
            spec = spec_for_setting(world, args.setting, world_name=args.world, **common)
        else:
            objects().object_id(args.object)
            if args.start not in world.start_poses:
                raise ValueError("world %s has no start pose %r; its start poses: %s" % (
                    world.name, args.start, ", ".join(sorted(world.start_poses))))
            spec = EpisodeSpec(world=args.world, object_class=args.object,
                               start=args.start, **common)
    except (OSError, WorldFormatError, UnknownNameError, ValueError) as e:
        # (FaultScenarioError is a ValueError naming the file and field)
        print("%s: %s" % (prog, e), file=sys.stderr)
        return 2

    out = Path(args.out)
    print("%s: world=%s object=%s start=%s strategy=%s%s -> %s" % (
        prog, spec.world, spec.object_class, spec.start, spec.strategy,
        " setting=%s" % spec.setting if spec.setting else "", out), flush=True)
    row = run_episode(spec, out, progress=lambda line: print(line, flush=True))
    if row.get("message"):
        print("search ended: %s" % row["message"], flush=True)
    print("trajectory: %s" % (out / "trajectory.png"), flush=True)
    print(result_line(row), flush=True)
    if record:
        bag = Path(spec.record_bag)
        if not bag.is_file():
            print("record_episode: no bag was written to %s (see %s)"
                  % (bag, out / "launch.log"), file=sys.stderr)
            return 1
        print("bag: %s (%.1f MB, %d topics)" % (bag, bag.stat().st_size / 1e6,
                                                len(spec.record_topics)), flush=True)
    return 0 if row["found"] else 1


RECORD_DOC = """record_episode: one whole search in the simulator, its topics recorded to a bag.

    scripts/ros_env rosrun active_object_search record_episode --world home --setting 7 \\
        --bag home_s7.bag [--topics mapping,raw,truth] [--no-clouds]

The episode is search_episode's (same arguments, same outputs in ``--out``); from the goal
to the end of the search ``rosbag record`` writes the chosen topic sets (episode.py
RECORD_TOPICS) with lz4 compression. Such a bag replays through the perception nodes or the
mapping node under ``rosbag play --clock`` (docs/evaluation.md, "Recording an episode").
"""


def record_main(argv: Optional[Sequence[str]] = None) -> int:
    return main(argv, record=True)


if __name__ == "__main__":
    sys.exit(main())
