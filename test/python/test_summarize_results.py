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


def test_error_element_is_a_failure(tmp_path):
    # pytest and gtest write an exception outside the assertion as <error>, not <failure>
    files = dict(GOOD, **{"pytest.xml": xml(["", '<error message="boom"/>', "<skipped/>"])})
    rc, lines = run(tmp_path, files)
    assert rc == 1
    assert lines[0] == "suite pytest   1 passed, 1 failed, 1 skipped"
    assert "  FAILED pytest: c.t1" in lines
    assert lines[-1] == "4 passed, 1 failed"


def _package(root, gtests_main=("test_a",), gtests_cmake=("test_b",), rostests=None):
    """A fake package source tree declaring the given suites."""
    (root / "cmake").mkdir(parents=True)
    (root / "test" / "rostest").mkdir(parents=True)
    (root / "CMakeLists.txt").write_text(
        "roslaunch_add_file_check(launch)\n"
        + "".join("catkin_add_gtest(%s test/cpp/%s.cpp)\n" % (t, t) for t in gtests_main)
        + "# catkin_add_gtest(test_commented_out x.cpp)\n")
    (root / "cmake" / "part.cmake").write_text(
        "if(CATKIN_ENABLE_TESTING)\n"
        + "".join("  catkin_add_gtest(%s\n    test/cpp/%s.cpp)\n" % (t, t)
                  for t in gtests_cmake) + "endif()\n")
    for name, nodes in (rostests or {"drive": ["drive_check"]}).items():
        body = "".join('<test test-name="%s" pkg="p" type="%s.py"/>' % (n, n) for n in nodes)
        (root / "test" / "rostest" / ("%s.test" % name)).write_text(
            "<launch>%s</launch>" % body)


def _results(pkg_root, names, overrides=None):
    files = {n: xml([""]) for n in names}
    files.update(overrides or {})
    return files


ALL = ["pytest.xml", "gtest-test_a.xml", "gtest-test_b.xml", "roslaunch-check_launch.xml",
       "rostest-test_rostest_drive.xml", "rosunit-drive_check.xml"]


def run_expecting(tmp_path, files):
    pkg = tmp_path / "pkg"
    if not pkg.exists():
        _package(pkg)
    res = tmp_path / "results"
    res.mkdir()
    for name, text in files.items():
        (res / name).write_text(text)
    out = subprocess.run([sys.executable, SCRIPT, str(res), "--expect-from", str(pkg)],
                         capture_output=True, text=True)
    return out.returncode, out.stdout.strip().splitlines()


def test_expected_suites_listed_by_name(tmp_path):
    rc, lines = run_expecting(tmp_path, _results(tmp_path, ALL))
    assert rc == 0, lines
    assert "expected result files (6, from the package's sources):" in lines
    for name in ALL:
        assert any(line.startswith("  ok") and name in line for line in lines), name
    assert not any("test_commented_out" in line for line in lines)
    assert lines[-1] == "5 passed, 0 failed"   # the rostest- node case is not a pass


def test_declared_gtest_without_results_fails(tmp_path):
    # a gtest target in cmake/*.cmake that was never built leaves no file: the other
    # suites still ran tests, so only the expected list can tell
    rc, lines = run_expecting(tmp_path, _results(tmp_path, [n for n in ALL
                                                            if n != "gtest-test_b.xml"]))
    assert rc == 1
    assert "  MISSING  gtest-test_b.xml (declared, no result file)" in lines
    assert "  FAILED missing results: gtest-test_b.xml" in lines
    assert lines[-1] == "4 passed, 1 failed"


def test_rostest_file_that_ran_zero_tests_fails(tmp_path):
    _package(tmp_path / "pkg", rostests={"drive": ["drive_check"], "idle": []})
    files = _results(tmp_path, ALL, {"rostest-test_rostest_idle.xml": xml([])})
    rc, lines = run_expecting(tmp_path, files)
    assert rc == 1
    assert "  EMPTY    rostest-test_rostest_idle.xml (ran zero tests)" in lines
    assert "  FAILED ran zero tests: rostest-test_rostest_idle.xml" in lines


def test_rostest_node_without_cases_or_results_fails(tmp_path):
    _package(tmp_path / "pkg", rostests={"drive": ["drive_check", "second_check"]})
    # second_check's unittest held no test method; a third declared node left nothing
    files = _results(tmp_path, ALL, {"rosunit-second_check.xml": xml([])})
    rc, lines = run_expecting(tmp_path, files)
    assert rc == 1
    assert "  EMPTY    rosunit-second_check.xml (ran zero tests)" in lines
    (tmp_path / "results" / "rosunit-second_check.xml").unlink()
    out = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "results"),
                          "--expect-from", str(tmp_path / "pkg")],
                         capture_output=True, text=True)
    assert out.returncode == 1
    assert "  MISSING  rosunit-second_check.xml (declared, no result file)" in out.stdout


def test_expected_list_of_this_package():
    # the real sources: every rostest file and gtest target is expected
    sys.path.insert(0, os.path.dirname(SCRIPT))
    try:
        import summarize_results
    finally:
        sys.path.pop(0)
    expected = summarize_results.expected_results(PACKAGE_ROOT)
    rostests = sorted(f[:-5] for f in os.listdir(os.path.join(PACKAGE_ROOT, "test", "rostest"))
                      if f.endswith(".test"))
    assert rostests and all("rostest-test_rostest_%s.xml" % r in expected for r in rostests)
    assert "gtest-test_interfaces.xml" in expected and "gtest-test_slam_core.xml" in expected
    assert "rosunit-slam_node_bag.xml" in expected
    assert "roslaunch-check_launch.xml" in expected and expected[0] == "pytest.xml"
