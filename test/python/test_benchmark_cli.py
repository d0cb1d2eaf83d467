"""The benchmark entry points on tiny input: each prints its figures and ends with one
``key=value`` summary line whose keys are checked and whose figures are checked against
what the run itself wrote or printed; and every benchmark CLI turns a bad world, an
unreachable room or a missing file into a one-line error naming it and a non-zero exit
(run as a user would, through ``scripts/ros_env rosrun``)."""
from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
ROS_ENV = ROOT / "scripts" / "ros_env"


def summary(text: str) -> dict[str, str]:
    """The key=value pairs of the last line."""
    last = text.strip().splitlines()[-1]
    pairs = dict(kv.split("=", 1) for kv in last.split())
    assert all(pairs.values()), last
    return pairs


def rosrun(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    return subprocess.run([str(ROS_ENV), "rosrun", "active_object_search", *args],
                          capture_output=True, text=True, timeout=timeout, cwd=ROOT)


def assert_one_line_error(proc: subprocess.CompletedProcess, prog: str, *names: str) -> None:
    """A run as a user starts it: exit status not 0, one stderr line, no traceback."""
    assert proc.returncode != 0, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout, proc.stderr
    check_error_line(proc.stderr, prog, *names)


def check_error_line(stderr: str, prog: str, *names: str) -> None:
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, stderr
    assert lines[0].startswith(prog + ": ")
    for name in names:
        assert name in lines[0], lines[0]


def assert_main_error(main, argv, capsys, prog: str, *names: str) -> None:
    """The same in-process (each subprocess costs seconds of interpreter start-up): the
    entry point returns a non-zero status and prints one line, no exception escapes."""
    assert main(argv) != 0
    check_error_line(capsys.readouterr().err, prog, *names)


# ------------------------------------------------------------------ tiny inputs
TINY_WORLD = """\
name: tiny
rooms:
  - {name: den, room_type: living_room, polygon: [[0, 0], [3, 0], [3, 2.5], [0, 2.5]]}
  - {name: nook, room_type: bedroom, polygon: [[3, 0], [5, 0], [5, 2.5], [3, 2.5]]}
  - {name: closed, room_type: closet, polygon: [[0, 2.5], [3, 2.5], [3, 4], [0, 4]]}
doorways:
  - {name: d1, rooms: [den, nook], center: [3.0, 1.25], width: 0.9}
furniture:
  - {name: box1, kind: box, center: [1.5, 1.6], size: [0.6, 0.6, 0.8]}
start_poses:
  "1": [0.8, 0.8, 0]
"""


def rectangle_ranges(x: float, y: float, th: float, angles: np.ndarray,
                     w: float = 8.0, h: float = 6.0) -> np.ndarray:
    """Ranges from (x, y, th) to the walls of the room [0, w] x [0, h] (analytic)."""
    a = th + angles
    c, s = np.cos(a), np.sin(a)
    with np.errstate(divide="ignore", invalid="ignore"):
        tx = np.where(c > 0, (w - x) / c, np.where(c < 0, -x / c, np.inf))
        ty = np.where(s > 0, (h - y) / s, np.where(s < 0, -y / s, np.inf))
    return np.minimum(tx, ty)


def write_tiny_log(folder: Path, n: int = 40, beams: int = 181, w: float = 8.0, h: float = 6.0,
                   start: tuple[float, float, float] = (2.0, 2.0, 0.0),
                   name: str = "tiny", step: tuple[float, float, float] = (0.25, 0.0, 0.05)) -> tuple[Path, Path, np.ndarray, np.ndarray]:
    """A CARMEN log of a robot in a w x h box (default 8 x 6 m): `beams` beams (181 or 361)
    over 180 degrees, -90..+90 inclusive (1 or 0.5 deg apart, as a SICK writes them), `step`
    (default 0.25 m forward and 0.05 rad left) per scan from `start`, odometry with a drift of 2 %; relations
    between consecutive true poses. Returns the paths, stamps and true poses."""
    from active_object_search.slam_eval.poses import compose, relative
    angles = np.radians(np.linspace(-90.0, 90.0, beams))
    truth = [np.array(start, dtype=float)]
    for _ in range(n - 1):
        truth.append(compose(truth[-1], np.array(step, dtype=float)))
    truth = np.asarray(truth)
    odom = [truth[0]]
    for a, b in zip(truth[:-1], truth[1:]):
        odom.append(compose(odom[-1], relative(a, b) * np.array([1.02, 1.0, 1.0])))
    stamps = 100.0 + 0.5 * np.arange(n)
    log = folder / f"{name}.clf"
    with open(log, "w") as f:
        for t, p, o in zip(stamps, truth, odom):
            r = " ".join(f"{v:.3f}" for v in rectangle_ranges(*p, angles, w, h))
            f.write(f"FLASER {beams} {r} {o[0]:.5f} {o[1]:.5f} {o[2]:.5f} {o[0]:.5f} {o[1]:.5f} "
                    f"{o[2]:.5f} {t:.3f} sim {t:.3f}\n")
    rel = folder / f"{name}.relations"
    with open(rel, "w") as f:
        for i in range(n - 1):
            d = relative(truth[i], truth[i + 1])
            f.write(f"{stamps[i]:.3f} {stamps[i + 1]:.3f} {d[0]:.6f} {d[1]:.6f} 0 0 0 "
                    f"{d[2]:.6f}\n")
    return log, rel, stamps, truth


# ------------------------------------------------------------------ sim_benchmark
def test_sim_benchmark_reports_messages_per_wall_second(capsys):
    from active_object_search.nodes.simulator import benchmark_main
    assert benchmark_main(["--world", "home", "--seconds", "0.5", "--all-cores"]) == 0
    out = capsys.readouterr().out
    s = summary(out)
    assert set(s) == {"world", "cores", "sim_seconds", "wall_seconds", "scans_per_s",
                      "clouds_per_s", "real_time_factor"}
    scans, clouds = map(int, re.search(r"(\d+) scans, (\d+) clouds", out).groups())
    wall = float(s["wall_seconds"])
    assert float(s["sim_seconds"]) == pytest.approx(0.5)
    # 10 Hz LIDAR, 5 Hz camera for 0.5 s
    assert (scans, clouds) == (5, 2) or (scans, clouds) == (5, 3)
    # per wall second, from this run's counts and wall time (rounded to 3 decimals): the
    # old figures were the counts per simulated second, i.e. the configured 10 / 5 Hz
    for key, count in (("scans_per_s", scans), ("clouds_per_s", clouds),
                       ("real_time_factor", 0.5)):
        lo, hi = count / (wall + 5e-4) - 5e-3, count / (wall - 5e-4) + 5e-3
        assert lo <= float(s[key]) <= hi, (key, s[key], lo, hi)


def test_sim_benchmark_errors_are_one_line(capsys):
    from active_object_search.nodes.simulator import benchmark_main
    assert_one_line_error(rosrun("sim_benchmark", "--world", "no_such_world"),
                          "sim_benchmark", "no_such_world")
    assert_main_error(benchmark_main, ["--world", "home", "--start", "9"], capsys,
                      "sim_benchmark", "'9'")
    assert_main_error(benchmark_main, ["--config", "/nonexistent/simulator.yaml"], capsys,
                      "sim_benchmark", "/nonexistent/simulator.yaml")


# ------------------------------------------------------------------ nav_benchmark
def test_nav_benchmark_one_goal():
    proc = rosrun("nav_benchmark", "--world", "home", "--goals", "1", "--rate-factor", "4",
                  timeout=240)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    s = summary(proc.stdout)
    assert set(s) == {"succeeded", "collisions", "seconds_per_metre", "mean_time",
                      "path_ratio", "plan_ms"}
    goal = re.search(r"goal\s+0 \S+\s+\(.*\) (\S+)\s+([\d.]+) s\s+([\d.]+) m \(optimal\s+([\d.]+)\)"
                     r"\s+collisions (\d+)", proc.stdout)
    assert goal, proc.stdout
    state, secs, travelled, optimal, coll = goal.groups()
    assert s["succeeded"] == ("1/1" if state == "SUCCEEDED" else "0/1")
    assert int(s["collisions"]) == int(coll)
    if state == "SUCCEEDED":  # the summary's figures are this goal's (printed rounded)
        assert float(s["mean_time"]) == pytest.approx(float(secs), abs=0.051)
        assert float(s["seconds_per_metre"]) == pytest.approx(
            float(secs) / float(travelled), rel=0.02)
        if float(optimal) > 0.05:
            assert float(s["path_ratio"]) == pytest.approx(
                float(travelled) / float(optimal), rel=0.02)


def test_nav_benchmark_bad_world_is_one_line(tmp_path, capsys):
    from active_object_search.nodes.nav_benchmark import main
    assert_one_line_error(rosrun("nav_benchmark", "--world", "no_such_world"),
                          "nav_benchmark", "no_such_world")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nrooms: 5\n")
    # checked before anything is launched
    assert_main_error(main, ["--world", str(bad)], capsys, "nav_benchmark", str(bad), "rooms")
    assert_main_error(main, ["--world", "home", "--start", "9"], capsys, "nav_benchmark", "'9'")


# ------------------------------------------------------------------ slam_offline
def test_slam_offline_summary_matches_its_files(tmp_path):
    from active_object_search.slam_eval.benchmark import find_runner, parse_runner_output
    log, _, stamps, _ = write_tiny_log(tmp_path)
    traj, online, pgm = tmp_path / "traj.txt", tmp_path / "online.txt", tmp_path / "map.pgm"
    proc = subprocess.run([find_runner(None), "--log", str(log), "--trajectory", str(traj),
                           "--online", str(online), "--map", str(pgm), "--particles", "3"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    s = parse_runner_output(proc.stdout)
    assert {"scans", "processed", "resamplings", "particles", "processing_wall_s",
            "processing_cpu_s", "best_switches"} <= set(s)
    assert int(s["scans"]) == len(stamps) and int(s["particles"]) == 3
    t = np.loadtxt(traj, ndmin=2)
    assert int(s["processed"]) == len(t)
    # 0.25 m per scan, linearUpdate 1 m: the first scan and then every 4th or 5th
    assert 1 + (len(stamps) - 1) * 0.25 / 1.25 <= len(t) <= 1 + (len(stamps) - 1) * 0.25
    np.testing.assert_allclose(np.loadtxt(online, ndmin=2)[:, 1], stamps, atol=1e-6)
    assert pgm.read_bytes().startswith(b"P5")


def test_slam_offline_missing_log_is_one_line():
    from active_object_search.slam_eval.benchmark import find_runner
    proc = subprocess.run([find_runner(None), "--log", "/nonexistent/x.clf"],
                          capture_output=True, text=True, timeout=60)
    assert_one_line_error(proc, "slam_offline", "/nonexistent/x.clf")


# ------------------------------------------------------------------ slam_benchmark
def test_slam_benchmark_log_figures_come_from_its_trajectory(tmp_path, capsys):
    from active_object_search.slam_eval import relations
    from active_object_search.slam_eval.benchmark import main
    log, rel, stamps, _ = write_tiny_log(tmp_path)
    out = tmp_path / "out"
    assert main(["--log", str(log), "--relations", str(rel), "--particles", "3",
                 "--out-dir", str(out)]) == 0
    text = capsys.readouterr().out
    s = summary(text)
    assert set(s) == {"trans_err_mean", "trans_err_std", "rot_err_mean_deg",
                      "rot_err_std_deg", "trans_err_mean_forward", "real_time_factor",
                      "particles"}
    assert s["particles"] == "3"
    traj = np.loadtxt(out / "slam_trajectory.txt", ndmin=2)
    np.testing.assert_allclose(traj[:, 1], stamps, atol=1e-6)
    e = relations.relation_errors(traj[:, 1], traj[:, 2:5], relations.read_relations(rel))
    assert float(s["trans_err_mean"]) == pytest.approx(e.trans_mean, abs=2e-4)
    assert float(s["rot_err_mean_deg"]) == pytest.approx(e.rot_mean_deg, abs=2e-3)
    # real-time factor = log duration / the runner's processing wall time (printed)
    wall = float(re.search(r"processing ([\d.]+) s wall", text).group(1))
    duration = stamps[-1] - stamps[0]
    if wall > 0.05:  # printed with two decimals
        assert float(s["real_time_factor"]) == pytest.approx(duration / wall, rel=0.15)
    assert (out / "slam_map.png").stat().st_size > 0


def wall_precision(pgm: Path, start: np.ndarray, w: float, h: float) -> tuple[float, int]:
    """Share of a slam_offline map's occupied cells whose centre lies within 0.05 m (one cell)
    of a wall of the [0, w] x [0, h] room, and their count. The map frame is the first scan's
    pose, which is `start` in the room."""
    from active_object_search.slam_eval.plot import read_pgm_map
    from active_object_search.slam_eval.poses import compose
    img, res, ox, oy = read_pgm_map(pgm)
    rows, cols = np.nonzero(img == 0)
    cells = np.column_stack([ox + (cols + 0.5) * res, oy + (img.shape[0] - 1 - rows + 0.5) * res,
                             np.zeros(len(rows))])
    room = compose(np.tile(start, (len(cells), 1)), cells)
    d = np.min(np.abs(np.column_stack([room[:, 0], w - room[:, 0], room[:, 1], h - room[:, 1]])),
               axis=1)
    return float(np.mean(d <= 0.05)), len(d)


def test_slam_offline_reads_a_361_beam_log_with_straight_walls(tmp_path):
    """A 361-beam FLASER log (0.5 deg over 180 deg, the MIT CSAIL layout) of an analytic
    20 x 12 m hall, the robot standing still (only the first scan is processed, so the map is
    that scan's geometry alone): read with the inferred layout the mapped walls are single and
    straight (every occupied cell on a true wall); read 180/361 deg apart, as the reader did
    before, the long beams miss the walls by up to 0.5 deg (up to 4.4 cm here)."""
    from active_object_search.slam_eval.benchmark import find_runner, parse_runner_output
    start = (4.0, 3.0, 0.0)
    log, _, _, _ = write_tiny_log(tmp_path, n=5, beams=361, w=20.0, h=12.0, start=start,
                                  name="hall", step=(0.0, 0.0, 0.0))
    results = {}
    for label, extra in (("inferred", []), ("pi_over_n", ["--angle-increment-deg", str(180 / 361)])):
        pgm = tmp_path / f"{label}.pgm"
        proc = subprocess.run([find_runner(None), "--log", str(log), "--map", str(pgm),
                               "--particles", "3", *extra],
                              capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        s = parse_runner_output(proc.stdout)
        results[label] = (s, wall_precision(pgm, np.array(start), 20.0, 12.0))
    s, (share, count) = results["inferred"]
    assert (s["beams"], s["angle_min_deg"], s["angle_increment_deg"]) == ("361", "-90", "0.5")
    assert int(s["processed"]) == 1
    assert count > 300 and share > 0.99, (share, count)
    s_old, (share_old, _) = results["pi_over_n"]
    assert float(s_old["angle_increment_deg"]) == pytest.approx(180 / 361, abs=1e-5)
    assert share_old < share - 0.05, (share_old, share)


def test_slam_benchmark_without_relations_reports_trajectory_map_and_speed(tmp_path, capsys):
    from active_object_search.slam_eval.benchmark import main
    log, _, stamps, _ = write_tiny_log(tmp_path, beams=361)
    out = tmp_path / "out"
    assert main(["--log", str(log), "--particles", "3", "--out-dir", str(out)]) == 0
    text = capsys.readouterr().out
    s = summary(text)
    assert set(s) == {"scans", "processed", "real_time_factor", "particles"}
    assert s["particles"] == "3" and int(s["scans"]) == len(stamps)
    assert "361 beams from -90 deg, 0.5 deg apart" in text and "no relations" in text
    traj = np.loadtxt(out / "slam_trajectory.txt", ndmin=2)
    np.testing.assert_allclose(traj[:, 1], stamps, atol=1e-6)
    assert int(traj[:, 5].sum()) == int(s["processed"])
    wall = float(re.search(r"processing ([\d.]+) s wall", text).group(1))
    if wall > 0.05:  # printed with two decimals
        assert float(s["real_time_factor"]) == pytest.approx((stamps[-1] - stamps[0]) / wall,
                                                             rel=0.15)
    assert (out / "slam_map.png").stat().st_size > 0
    # the override flags reach the runner
    assert main(["--log", str(log), "--particles", "1", "--out-dir", str(out),
                 "--angle-min-deg", "-90", "--angle-increment-deg", "0.25"]) == 0
    assert "361 beams from -90 deg, 0.25 deg apart" in capsys.readouterr().out


def test_slam_benchmark_sim_world_names_the_unreachable_room(tmp_path, capsys):
    from active_object_search.slam_eval.benchmark import main
    world = tmp_path / "tiny.yaml"
    world.write_text(TINY_WORLD)
    out = tmp_path / "out"
    assert main(["--sim-world", str(world), "--particles", "3", "--out-dir", str(out)]) == 0
    text = capsys.readouterr().out
    s = summary(text)
    assert set(s) == {"iou_free", "iou_occupied", "iou_occupied_tol1",
                      "occupied_precision_tol1", "free_precision", "coverage",
                      "final_pose_err_m", "final_yaw_err_deg", "odom_final_err_m",
                      "path_length_m", "path_err_mean_m", "path_err_aligned_mean_m",
                      "scan_precision_aligned_tol1", "rooms_visited", "drive_completed",
                      "particles"}
    # the rigid alignment can only lower the mean path error
    assert float(s["path_err_aligned_mean_m"]) <= float(s["path_err_mean_m"]) + 1e-4
    # from the true poses every endpoint lies within a cell of a true obstacle
    assert "100.0 % from the true poses" in text
    # den and nook are visited; the closed room has no doorway and is named
    assert s["rooms_visited"] == "2/3" and s["drive_completed"] == "1"
    assert "unreachable: closed" in text
    m = re.search(r"scripted drive of ([\d.]+) m in (\d+) s simulated \((\d+) scans\)", text)
    assert float(s["path_length_m"]) == pytest.approx(float(m.group(1)), abs=0.051)
    # start (0.8, 0.8) -> den -> start -> nook (x about 4) -> start: at least 2 x 3 m
    # minus the corners pure pursuit cuts, and at most the planned 7.7 m
    assert 5.0 < float(s["path_length_m"]) < 7.8
    assert 0 <= float(s["final_pose_err_m"]) < float(s["odom_final_err_m"])
    assert (out / "slam_sim_map.png").stat().st_size > 0


def test_slam_sim_map_frame_starts_at_the_first_scans_true_pose(tmp_path, monkeypatch):
    """The filter's map frame is laid at the true pose of the first scan, not at the
    odometry's, which the simulator's noise has already moved (the figures compare the map
    with the world frame)."""
    from active_object_search.slam_eval import sim_drive
    from active_object_search.slam_eval.benchmark import find_runner
    world = tmp_path / "tiny.yaml"
    world.write_text(TINY_WORLD)
    logs, cmds = [], []
    real_drive, real_run = sim_drive.drive, sim_drive.subprocess.run

    def drive(*a, **kw):
        logs.append(real_drive(*a, **kw))
        return logs[-1]

    def run(cmd, *a, **kw):
        cmds.append(list(cmd))
        return real_run(cmd, *a, **kw)

    monkeypatch.setattr(sim_drive, "drive", drive)
    monkeypatch.setattr(sim_drive.subprocess, "run", run)
    f = sim_drive.run(str(world), find_runner(None), 3, 0, tmp_path / "out", {})
    assert f["rooms_visited"] == 2
    (log,), (cmd,) = logs, cmds
    start = [float(cmd[cmd.index(f"--initial-{k}") + 1]) for k in ("x", "y", "theta")]
    assert start == pytest.approx(list(log.truth[0]), abs=1e-9)
    # the odometry is off by the first scan already, so the choice matters
    assert abs(log.odometry[0, 2] - log.truth[0, 2]) > 1e-3


def test_slam_sim_tour_ends_standing_and_a_temporal_update_processes_a_scan_at_rest(
        tmp_path, monkeypatch):
    """The tour ends with the robot standing sim_drive.STAND_S (5 s: 50 scans at 10 Hz)
    and the filter runs with temporalUpdate 4 s, so a scan of the robot at rest is
    processed; the final pose (the last processed pose plus the odometry since, as
    slam_node publishes it) is then that processed pose itself: at rest the odometry does
    not move. A --param temporalUpdate overrides the benchmark's value."""
    from active_object_search.slam_eval import sim_drive
    from active_object_search.slam_eval.benchmark import find_runner
    assert (sim_drive.STAND_S, sim_drive.TEMPORAL_UPDATE_S) == (5.0, 4.0)
    world = tmp_path / "tiny.yaml"
    world.write_text(TINY_WORLD)
    logs, cmds, trajs = [], [], []
    real_drive, real_run = sim_drive.drive, sim_drive.subprocess.run

    def drive(*a, **kw):
        logs.append(real_drive(*a, **kw))
        return logs[-1]

    def run(cmd, *a, **kw):
        proc = real_run(cmd, *a, **kw)
        if isinstance(cmd, list) and "--trajectory" in cmd:   # the runner, not a helper's call
            cmds.append(list(cmd))
            trajs.append(np.loadtxt(cmd[cmd.index("--trajectory") + 1], ndmin=2))
        return proc

    monkeypatch.setattr(sim_drive, "drive", drive)
    monkeypatch.setattr(sim_drive.subprocess, "run", run)
    f = sim_drive.run(str(world), find_runner(None), 3, 0, tmp_path / "out", {})
    (log,), (cmd,), (traj,) = logs, cmds, trajs
    assert cmd[cmd.index("--temporalUpdate") + 1] == "4.0"
    assert log.completed
    # the last 46 scans (0.4 s after the stop on) are the robot at rest
    n = len(log.stamps)
    rest = log.truth[n - 46:]
    np.testing.assert_array_equal(rest, np.repeat(log.truth[-1:], 46, axis=0))
    np.testing.assert_array_equal(log.odometry[n - 46:], np.repeat(log.odometry[-1:], 46, axis=0))
    # 4 s without an update, with the stand 5 s long: the last processed scan is one of
    # the robot at rest, and the final pose is its processed pose
    i_last = int(traj[-1, 0])
    assert i_last >= n - 46
    assert f["final_pose_err_m"] == pytest.approx(
        math.hypot(traj[-1, 2] - log.truth[-1, 0], traj[-1, 3] - log.truth[-1, 1]), abs=1e-9)
    # a --param wins (here turning the temporal update off: at rest no motion adds up
    # towards linearUpdate or angularUpdate, so no scan of the robot at rest is processed)
    logs.clear(), cmds.clear(), trajs.clear()
    sim_drive.run(str(world), find_runner(None), 3, 0, tmp_path / "out2", {"temporalUpdate": "-1"})
    (cmd,), (traj,) = cmds, trajs
    assert cmd.count("--temporalUpdate") == 1 and cmd[cmd.index("--temporalUpdate") + 1] == "-1"
    assert int(traj[-1, 0]) < len(logs[0].stamps) - 46


def test_slam_benchmark_homes_runs_every_world_and_counts_a_bad_one(tmp_path, capsys):
    from active_object_search.slam_eval.benchmark import main
    homes = tmp_path / "homes"
    homes.mkdir()
    (homes / "a_tiny.yaml").write_text(TINY_WORLD)
    (homes / "b_broken.yaml").write_text("name: broken\nrooms: [1]\n")
    (homes / "c_later.yaml").write_text(TINY_WORLD)
    (homes / "summary.yaml").write_text("imported: 2\n")  # import_floorplans' own file
    out = tmp_path / "out"
    rc = main(["--homes", str(homes), "--limit", "2", "--particles", "3",
               "--out-dir", str(out)])
    text = capsys.readouterr().out
    assert rc == 1  # one home failed
    assert re.search(r"world b_broken: failed: .*rooms", text)
    assert "c_later" not in text  # --limit 2
    s = summary(text)
    assert s["homes"] == "1" and s["failed"] == "1" and s["rooms_visited"] == "2/3"
    err = float(re.search(r"final pose error: SLAM ([\d.]+) m", text).group(1))
    assert float(s["final_pose_err_max_m"]) == pytest.approx(err, abs=6e-4)
    assert (out / "slam_sim_map_a_tiny.png").exists()


def test_slam_benchmark_errors_are_one_line(tmp_path, capsys):
    from active_object_search.slam_eval.benchmark import main
    assert_one_line_error(rosrun("slam_benchmark", "--sim-world", "no_such_world"),
                          "slam_benchmark", "no_such_world")
    assert_main_error(main, ["--homes", "/nonexistent/homes"], capsys, "slam_benchmark",
                      "/nonexistent/homes")
    assert_main_error(main, ["--homes", str(tmp_path)], capsys, "slam_benchmark",
                      str(tmp_path), "no world files")
    assert_main_error(main, ["--log", "/nonexistent/x.clf", "--relations", "/nonexistent/r"],
                      capsys, "slam_benchmark", "/nonexistent/x.clf")
    bad_rel = tmp_path / "bad.relations"
    bad_rel.write_text("1 2 3\n")
    log, _, _, _ = write_tiny_log(tmp_path, n=3)
    assert_main_error(main, ["--log", str(log), "--relations", str(bad_rel)], capsys,
                      "slam_benchmark", str(bad_rel), "8 columns")


def test_slam_benchmark_unreachable_start_is_one_line(tmp_path, capsys):
    # the start stands in a 0.3 m gap between two boxes closed by a third and the wall:
    # no cell there is the robot's radius + 0.05 m (0.227 m) clear, and the nearest one
    # that is (x >= 1.48 m) is more than max_snap = 0.5 m away
    world = tmp_path / "boxed.yaml"
    world.write_text(TINY_WORLD.replace(
        "furniture:\n", "furniture:\n"
        "  - {name: left, kind: box, center: [0.5, 0.8], size: [0.3, 1.6, 0.8]}\n"
        "  - {name: right, kind: box, center: [1.1, 0.8], size: [0.3, 1.6, 0.8]}\n"
        "  - {name: top, kind: box, center: [0.8, 1.75], size: [1.3, 0.3, 0.8]}\n"))
    from active_object_search.slam_eval.benchmark import main
    assert_main_error(main, ["--sim-world", str(world), "--particles", "3"], capsys,
                      "slam_benchmark", "tiny", "no room reachable")


# ------------------------------------------------------------------ vision_benchmark
def test_vision_benchmark_prints_the_configured_sample_count(tmp_path, capsys):
    from active_object_search import config_path
    from active_object_search.perception.vision_benchmark import main
    text = Path(config_path("perception.yaml")).read_text()
    cfg = tmp_path / "perception.yaml"
    cfg.write_text(re.sub(r"(\n  samples:) *\d+", r"\1 37", text))
    assert main(["--skip-yolo", "--skip-vgg", "--repeats", "1", "--threads", "1",
                 "--config", str(cfg)]) == 0
    out = capsys.readouterr().out
    assert "post-processing (37 samples, 30 boxes)" in out
    s = summary(out)
    assert set(s) == {"resnet18_places365_ms", "sim_detector_ms", "postprocess_ms",
                      "postprocess_samples"}
    assert s["postprocess_samples"] == "37"
    for key, label in (("resnet18_places365_ms", "ResNet-18 Places365 224x224: "),
                       ("sim_detector_ms", "places\\): "), ("postprocess_ms", "boxes\\): ")):
        printed = float(re.search(label + r"([\d.]+) ms", out).group(1))
        assert float(s[key]) == pytest.approx(printed, abs=0.51)  # same figure, rounded
        assert float(s[key]) > 0


def test_vision_benchmark_bad_config_is_one_line(tmp_path, capsys):
    from active_object_search.perception.vision_benchmark import main
    assert_one_line_error(rosrun("vision_benchmark", "--config", "/nonexistent/p.yaml"),
                          "vision_benchmark", "/nonexistent/p.yaml")
    bad = tmp_path / "p.yaml"
    bad.write_text("postprocess: {samples: 0}\n")
    assert_main_error(main, ["--config", str(bad)], capsys, "vision_benchmark", str(bad),
                      "samples")


# ------------------------------------------------------------------ import_floorplans
def test_import_floorplans_errors_are_one_line(tmp_path, capsys):
    from active_object_search.sim.importer.cli import main
    assert_one_line_error(rosrun("import_floorplans", "--r2v", "/nonexistent/plans.tar.gz",
                                 "--out", str(tmp_path / "out")),
                          "import_floorplans", "/nonexistent/plans.tar.gz")
    plan = tmp_path / "plan.txt"
    plan.write_text("0 0 100 0 wall\n")
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    assert_main_error(main, ["--r2v", str(plan), "--out", str(blocker / "out")], capsys,
                      "import_floorplans", str(blocker / "out"))
    # an archive cut short: the plans before the cut are read, then one line naming it
    import io
    import tarfile
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:gz") as tar:
        for i in range(3):
            data = os.urandom(20000)  # incompressible, so the cut falls inside the data
            info = tarfile.TarInfo(f"plans/{i}/plan.txt")
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    cut = tmp_path / "cut.tar.gz"
    cut.write_bytes(buf.getvalue()[:30000])
    assert_main_error(main, ["--r2v", str(cut), "--out", str(tmp_path / "out2")], capsys,
                      "import_floorplans", str(cut))
