"""search_benchmark's ROS-free parts: setting parsing, the table 7.3 episode list, the
ratios and worse settings on hand-made rows, the CSV and figures, and the Dask path with a
LocalCluster of two worker processes (a stand-in job instead of a whole search)."""
import csv
import math
import os

import pytest

from active_object_search.evaluation import summary
from active_object_search.evaluation.search_benchmark import (episode_jobs, parse_settings,
                                                              run_jobs)
from active_object_search.sim.world import load_world


def row(setting, strategy, t, p, found=1, rf=2.0):
    return {"world": "home", "setting": setting, "object": "spoon", "start": "1",
            "strategy": strategy, "run": 0, "seed": 0, "found": found, "search_s": t,
            "path_m": p, "rooms_visited": 1, "realtime_factor": rf, "outcome": "found"}


ROWS = [row("1", "intelligent", 100.0, 10.0), row("1", "intelligent", 200.0, 20.0),
        row("1", "uninformed", 100.0, 30.0),
        row("2", "intelligent", 60.0, 6.0), row("2", "uninformed", 300.0, 40.0, rf=4.0)]


def test_ratios_by_hand():
    # intelligent mean time (100 + 200 + 60) / 3 = 120, uninformed (100 + 300) / 2 = 200
    # -> 0.6; paths (10 + 20 + 6) / 3 = 12 over (30 + 40) / 2 = 35
    r = summary.ratios(ROWS)
    assert r["time_ratio"] == pytest.approx(0.6)
    assert r["path_ratio"] == pytest.approx(12.0 / 35.0)
    # setting 1: intelligent 150 s > uninformed 100 s; setting 2: 60 < 300
    assert summary.worse_settings(ROWS) == ["1"]
    # realtime factor mean (2 * 4 + 4) / 5 = 2.4
    assert summary.summary_line(ROWS) == ("episodes=5 found=5 time_ratio=0.600 "
                                          "path_ratio=0.343 worse_settings=1 "
                                          "realtime_factor=2.40")


def test_a_failed_episode_counts_with_its_time():
    rows = [row("1", "intelligent", 1800.0, 50.0, found=0), row("1", "uninformed", 900.0, 25.0)]
    assert summary.ratios(rows)["time_ratio"] == pytest.approx(2.0)
    assert summary.summary_line(rows).startswith("episodes=2 found=1 ")


def test_ratio_is_nan_without_a_baseline():
    assert math.isnan(summary.ratios([row("1", "intelligent", 10.0, 1.0)])["time_ratio"])


def test_parse_settings():
    names = [str(i) for i in range(1, 9)]
    assert parse_settings("1-8", names) == names
    assert parse_settings("2-3,7,3", names) == ["2", "3", "7"]
    with pytest.raises(ValueError, match="no setting '9'"):
        parse_settings("7-9", names)
    with pytest.raises(ValueError, match="not a range"):
        parse_settings("a-b", names)


def test_table_7_3_episode_list():
    world = load_world("home")
    jobs = episode_jobs("home", world, parse_settings("1-8", list(world.settings)),
                        ["intelligent", "uninformed"], 3, 10, 1800.0, 1500.0, 0.0)
    assert len(jobs) == 48  # the thesis' 48 runs
    assert len({j["name"] for j in jobs}) == 48
    s8 = [j for j in jobs if j["setting"] == "8"]
    assert {(j["object"], j["start"]) for j in s8} == {("spoon", "2")}
    assert sorted({j["seed"] for j in s8}) == [10, 11, 12]


def test_csv_and_figures(tmp_path):
    summary.write_csv(ROWS, tmp_path / "e.csv")
    with open(tmp_path / "e.csv") as f:
        back = list(csv.DictReader(f))
    assert len(back) == 5 and back[4]["search_s"] == "300.0"
    paths = summary.plot_figures(ROWS, tmp_path)
    assert [p.name for p in paths] == ["search_means.png", "search_settings.png"]
    assert all(p.stat().st_size > 5000 for p in paths)
    table = summary.summary_table(ROWS)
    assert "| 1 | spoon | 1 | intelligent | 2/2 | 150.0 | 15.0 | 100, 200 |" in table


def stand_in_job(job):
    """A job that returns a row made from its input and the worker's process id."""
    r = row(job["setting"], job["strategy"], 10.0 * (job["run"] + 1), 1.0)
    r["message"] = str(os.getpid())
    if job["setting"] == "3":
        raise RuntimeError("simulated worker failure")
    return r, {"result.json": b"{}"}


def test_dask_local_cluster_with_two_workers():
    distributed = pytest.importorskip("distributed")
    world = load_world("home")
    jobs = episode_jobs("home", world, ["1", "3"], ["intelligent"], 3, 0, 10.0, 10.0, 0.0)
    seen = []
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        rows = run_jobs(jobs, client, job_fn=stand_in_job,
                        on_done=lambda r, files, n, t: seen.append(n))
    assert seen == list(range(1, 7))
    assert [r["name"] for r in rows] == [j["name"] for j in jobs]   # in job order
    ok = [r for r in rows if r["setting"] == "1"]
    assert [r["search_s"] for r in ok] == [10.0, 20.0, 30.0]
    assert all(r["message"] != str(os.getpid()) for r in ok)        # ran in workers
    failed = [r for r in rows if r["setting"] == "3"]
    assert len(failed) == 3 and all(r["outcome"] == "crashed" for r in failed)
    assert all("simulated worker failure" in r["message"] for r in failed)
