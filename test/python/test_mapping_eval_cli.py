"""mapping_benchmark's command line: one-line errors for a missing runner, a bad world and
a failing runner; a stand-in runner's figures reach the last line."""
import os
import pkgutil
import stat
import sys
import textwrap

import pytest

import active_object_search

pytest.importorskip("rosbag")
active_object_search.__path__ = pkgutil.extend_path(active_object_search.__path__,
                                                    "active_object_search")
pytest.importorskip("active_object_search.msg")

from active_object_search.mapping_eval.benchmark import main  # noqa: E402

# A stand-in for mapping_offline: checks it got the bag, writes an output directory in
# the contract's format (a free 10 m x 10 m map around the start, two mapped doorways:
# the true home doorways at world (1.35, 5.0) and (3.4, 5.0) seen from start 1 at
# (3.6, 3.05, 0 deg), i.e. at map (-2.25, 1.95) and (-0.2, 1.95)) and its summary line.
FAKE_RUNNER = textwrap.dedent("""\
    #!{python}
    import os, sys
    import numpy as np
    args = dict(zip(sys.argv[1::2], sys.argv[2::2]))
    if not os.path.getsize(args["--bag"]):
        sys.exit("empty bag")
    out = args["--out"]
    h = w = 40
    pix = np.full((h, w), 254, np.uint8)
    for stem in ("navigation_map", "slam_map"):
        open(os.path.join(out, stem + ".pgm"), "wb").write(
            b"P5\\n%d %d\\n255\\n" % (w, h) + pix.tobytes())
        open(os.path.join(out, stem + ".yaml"), "w").write(
            "image: %s.pgm\\nresolution: 0.25\\norigin: [-5.0, -5.0, 0.0]\\nnegate: 0\\n"
            "occupied_thresh: 0.65\\nfree_thresh: 0.196\\n" % stem)
    np.save(os.path.join(out, "room_types.npy"), np.full((h, w, 60), 1 / 60, np.float32))
    np.save(os.path.join(out, "room_types_seen.npy"), np.zeros((h, w), np.uint8))
    np.save(os.path.join(out, "object_cells.npy"), np.zeros((0, 5), np.float32))
    np.save(os.path.join(out, "occupied_voxels.npy"), np.zeros((0, 4), np.float32))
    open(os.path.join(out, "doorways.yaml"), "w").write(
        "doorways:\\n- {{id: 0, x: -2.25, y: 1.95, yaw: 0.0}}\\n"
        "- {{id: 1, x: -0.2, y: 1.95, yaw: 0.0}}\\n")
    open(os.path.join(out, "trajectory.csv"), "w").write("stamp,x,y,yaw\\n1.1,0,0,0\\n")
    if os.environ.get("FAKE_ROOMS"):  # the hybrid map: room 0 visited, the current room
        import shutil
        shutil.copytree(out, os.path.join(out, "rooms", "room_0"))
        open(os.path.join(out, "rooms", "rooms.yaml"), "w").write(
            "current_room: 0\\nvisited_rooms:\\n  - 0\\n")
    print("particles=%s scans=10 clouds=5 vision_results=2 doorway_msgs=3 sim_s=1.5 "
          "wall_s=0.5 realtime_factor=3.0 peak_rss_mb=42.5" % args.get("--particles", "12"))
    if "--rooms-out" in args:  # one visited room, free, every cell in it, seen as type 3
        room = os.path.join(args["--rooms-out"], "room_0")
        os.makedirs(room)
        open(os.path.join(room, "navigation_map.pgm"), "wb").write(
            b"P5\\n%d %d\\n255\\n" % (w, h) + pix.tobytes())
        open(os.path.join(room, "navigation_map.yaml"), "w").write(
            "image: navigation_map.pgm\\nresolution: 0.25\\norigin: [-5.0, -5.0, 0.0]\\n"
            "negate: 0\\noccupied_thresh: 0.65\\nfree_thresh: 0.196\\n")
        np.save(os.path.join(room, "region.npy"), np.ones((h, w), np.uint8))
        np.save(os.path.join(room, "room_type_best.npy"), np.full((h, w), 3, np.uint8))
        ids = [int(i) for i in args.get("--rooms-objects", "25").split(",")]
        objs = ""
        for i in ids:
            np.save(os.path.join(room, "opm_%d.npy" % i), np.full((20, 20), 1e-3, np.float32))
            objs += ("  - {{id: %d, file: opm_%d.npy, object_probability: 0.5, search_time: 300, "
                     "expected_search_time: 100, voxels: {{resolution: 0.5, origin: [-5, -5, 0], "
                     "size: [20, 20, 3]}}}}\\n" % (i, i))
        open(os.path.join(room, "room.yaml"), "w").write(
            "room: 0\\ncurrent: true\\nexplored: false\\nrobot_pose: [0, 0, 0]\\n"
            "navigation: {{resolution: 0.25, origin: [-5.0, -5.0], width: 40, height: 40}}\\n"
            "doorways:\\n  - {{id: 0, pose: [-2.25, 1.95, 1.57], other_room: 1}}\\n"
            "camera_cells: 1600\\naverage_room_type: [%s]\\nobjects:\\n%s"
            % (", ".join(["0.9" if r == 3 else "0.001" for r in range(60)]), objs))
        print("rooms_out: objects %s" % ",".join(map(str, ids)))
    if "--hybrid-report" in args:
        print("hybrid_map: topo_calls=%s" % args["--hybrid-report"])
        print("rooms=3 doorways=2 switches=4 topo_srv_ms_p95=12.50 opm_srv_ms_p95=3.25 "
              "save_load_identical=1")
""")


def executable(path, text):
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR)
    return str(path)


def one_error_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_missing_runner(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("AOS_MAPPING_OFFLINE", raising=False)
    assert main(["--world", "home", "--runner", str(tmp_path / "none"),
                 "--out", str(tmp_path / "o")]) == 1
    assert one_error_line(capsys) == \
        "mapping_benchmark: runner %s is not an executable file" % (tmp_path / "none")


def test_bad_world(tmp_path, capsys):
    runner = executable(tmp_path / "r", "#!/bin/sh\nexit 0\n")
    assert main(["--world", "nowhere", "--runner", runner, "--out", str(tmp_path)]) == 1
    assert one_error_line(capsys).startswith("mapping_benchmark: bad world 'nowhere'")


def test_unknown_figure_class(tmp_path, capsys):
    runner = executable(tmp_path / "r", "#!/bin/sh\nexit 0\n")
    assert main(["--figure-class", "unicorn", "--runner", runner, "--out", str(tmp_path)]) == 1
    assert one_error_line(capsys) == "mapping_benchmark: --figure-class: unknown class 'unicorn'"


def test_failing_runner(tmp_path, capsys):
    runner = executable(tmp_path / "r", "#!/bin/sh\necho 'cannot open bag X' >&2\nexit 3\n")
    assert main(["--world", "home", "--runner", runner, "--out", str(tmp_path / "o"),
                 "--max-time", "1.2"]) == 1
    assert one_error_line(capsys) == \
        "mapping_benchmark: mapping_offline failed (exit 3): cannot open bag X"


def test_crashing_runner(tmp_path, capsys):
    runner = executable(tmp_path / "r", "#!/bin/sh\nkill -SEGV $$\n")
    assert main(["--world", "home", "--runner", runner, "--out", str(tmp_path / "o"),
                 "--max-time", "1.2"]) == 1
    assert one_error_line(capsys) == \
        "mapping_benchmark: mapping_offline was killed by signal 11 (SIGSEGV)"


def test_runner_output_off_contract(tmp_path, capsys):
    runner = executable(tmp_path / "r", "#!/bin/sh\necho 'particles=1 realtime_factor=1 "
                        "peak_rss_mb=1'\n")
    assert main(["--world", "home", "--runner", runner, "--out", str(tmp_path / "o"),
                 "--max-time", "1.2"]) == 1
    line = one_error_line(capsys)
    assert line.startswith("mapping_benchmark: mapping_offline output does not match the "
                           "contract: cannot read ") and "navigation_map.yaml" in line


def test_summary_line_from_a_stand_in_runner(tmp_path, capsys):
    runner = executable(tmp_path / "r", FAKE_RUNNER.format(python=sys.executable))
    assert main(["--world", "home", "--runner", runner, "--out", str(tmp_path / "o"),
                 "--max-time", "1.2", "--particles", "7",
                 "--figures", str(tmp_path / "fig")]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert not (tmp_path / "o" / "mapping_input.bag").exists()
    assert (tmp_path / "o" / "mapping_input.bag.json").exists()
    # the stand-in's map is free everywhere, the camera saw nothing and no voxel is
    # occupied: recall 0, no AUC, no room-type cell; both doorways found
    assert last == ("table_top_recall=0.000 object_auc=nan room_type_accuracy=nan "
                    "doorways=2/2 particles=7 realtime_factor=3.0 peak_rss_mb=42.5")
    assert sorted(os.listdir(tmp_path / "fig")) == [
        "mapping_home_home1.png", "mapping_home_home2.png", "mapping_home_home3.png"]


def test_rooms_are_scored_on_their_own_maps(tmp_path, capsys, monkeypatch):
    # the same stand-in with its output also as visited room 0: the robot stood still
    # at the start, so room 0's frame fits the start pose and holds home1
    monkeypatch.setenv("FAKE_ROOMS", "1")
    runner = executable(tmp_path / "r", FAKE_RUNNER.format(python=sys.executable))
    assert main(["--world", "home", "--runner", runner, "--out", str(tmp_path / "o"),
                 "--max-time", "1.2", "--figures", str(tmp_path / "fig")]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert ("mapped room 0: frame +0.000 m, +0.000 m, +0.00 deg from the start pose "
            "(fitted to its trajectory's true poses)") in out
    assert any(ln.startswith("mapped room 0 holds home1: table tops 0.000 of ") for ln in out)
    assert out[-1] == ("table_top_recall=0.000 object_auc=nan room_type_accuracy=nan "
                       "doorways=2/2 particles=12 realtime_factor=3.0 peak_rss_mb=42.5")


def test_bag_is_recorded_once_then_reused(tmp_path, capsys):
    runner = executable(tmp_path / "r", FAKE_RUNNER.format(python=sys.executable))
    args = ["--world", "home", "--runner", runner, "--out", str(tmp_path / "o"),
            "--max-time", "1.2", "--bag", str(tmp_path / "b.bag")]
    assert main(args) == 0
    first = capsys.readouterr().out
    assert "recorded in" in first and (tmp_path / "b.bag").exists()
    assert main(args) == 0
    second = capsys.readouterr().out
    assert "reusing the recording %s" % (tmp_path / "b.bag") in second
    # the same drive (from the summary) and the same scores
    assert first.strip().splitlines()[-1] == second.strip().splitlines()[-1]
    drive = [ln for ln in first.splitlines() if ln.startswith("world home: drove")]
    assert drive and drive[0] in second
    # a recording of another world is refused
    assert main(["--world", "lab"] + args[2:]) == 1
    assert "was recorded in world home, not lab" in capsys.readouterr().err


def test_tour_ends_with_the_hybrid_map_line(tmp_path, capsys):
    runner = executable(tmp_path / "r", FAKE_RUNNER.format(python=sys.executable))
    assert main(["--world", "home", "--runner", runner, "--out", str(tmp_path / "o"),
                 "--max-time", "1.2", "--tour"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert out[-1] == ("rooms=3 doorways=2 switches=4 topo_srv_ms_p95=12.50 "
                       "opm_srv_ms_p95=3.25 save_load_identical=1")
    assert out[-2].startswith("table_top_recall=")
    assert "  mapping_offline: hybrid_map: topo_calls=20" in out
    # 1.2 s standing at the start: no room but the first entered, nothing crossed
    assert "tour: crossings none" in out
    assert any(ln.startswith("tour: WARNING rooms not entered: ") for ln in out)
    assert "tour: world home has rooms=3 doorways=2 loops=0 (the true counts)" in out
    # the per-room Object-Probability-Map figure of the settings' classes (remote, mouse,
    # knife, spoon)
    assert "  mapping_offline: rooms_out: objects 46,45,24,25" in out
    png = tmp_path / "o" / "figures" / "opm_home_room0.png"
    assert "figure room 0 (Object-Probability-Maps): %s" % png in out
    assert png.stat().st_size > 10000


def test_tour_without_the_runners_line_fails(tmp_path, capsys):
    runner = executable(tmp_path / "r", FAKE_RUNNER.format(python=sys.executable).replace(
        'if "--hybrid-report" in args:', "if False:"))
    assert main(["--world", "home", "--runner", runner, "--out", str(tmp_path / "o"),
                 "--max-time", "1.2", "--tour"]) == 1
    assert one_error_line(capsys).startswith(
        "mapping_benchmark: mapping_offline --hybrid-report printed no line with rooms, ")
