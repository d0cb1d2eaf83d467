"""The `make test` verdict: per-suite counts from JUnit XML, and failure when a test
failed, a suite ran nothing, or a rostest node died without its own results."""
import os
import subprocess
import sys

from active_object_search import PACKAGE_ROOT

SCRIPT = os.path.join(PACKAGE_ROOT, "test", "summarize_results.py")


def xml(cases):
    body = "".join('<testcase classname="c" name="t%d">%s</testcase>' % (i, inner)
                   for i, inner in enumerate(cases))
    return '<testsuite tests="%d">%s</testsuite>' % (len(cases), body)


def run(tmp_path, files, log=None):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    args = [sys.executable, SCRIPT, str(tmp_path)]
    if log is not None:
        (tmp_path / "run.log").write_text(log)
        args += ["--log", str(tmp_path / "run.log")]
    out = subprocess.run(args, capture_output=True, text=True)
    return out.returncode, out.stdout.strip().splitlines()


GOOD = {"pytest.xml": xml(["", "", "<skipped/>"]),
        "gtest-a.xml": xml([""]),
        "rosunit-n.xml": xml(["", ""]),
        "rostest-test_n.xml": xml([""])}


def test_all_green(tmp_path):
    rc, lines = run(tmp_path, GOOD)
    assert rc == 0
    assert lines[0] == "suite pytest   2 passed, 0 failed, 1 skipped"
    assert lines[2] == "suite rostest  2 passed, 0 failed, 0 skipped"  # cases, not nodes
    assert lines[-1] == "5 passed, 0 failed"


def test_failure_is_counted_and_named(tmp_path):
    files = dict(GOOD, **{"gtest-a.xml": xml(["", '<failure message="x"/>'])})
    rc, lines = run(tmp_path, files)
    assert rc == 1
    assert "  FAILED gtest: c.t1" in lines
    assert lines[-1] == "5 passed, 1 failed"


def test_suite_without_tests_fails(tmp_path):
    files = {k: v for k, v in GOOD.items() if not k.startswith("gtest")}
    rc, lines = run(tmp_path, files)
    assert rc == 1
    assert lines[1] == "suite gtest    0 passed, 0 failed, 0 skipped  <- ran no test"
    assert lines[-1] == "4 passed, 1 failed"


def test_dead_rostest_node_fails(tmp_path):
    # a test node that crashed leaves no rosunit cases, only a failing node case
    files = dict(GOOD, **{"rostest-test_m.xml": xml(['<failure message="no results"/>'])})
    rc, lines = run(tmp_path, files)
    assert rc == 1 and lines[-1] == "5 passed, 1 failed"


def test_missing_results_in_log_fail(tmp_path):
    log = "Cannot find results, writing failure results to '/x/gtest-b.xml'\n"
    rc, lines = run(tmp_path, GOOD, log=log)
    assert rc == 1
    assert "  FAILED missing results: /x/gtest-b.xml" in lines
