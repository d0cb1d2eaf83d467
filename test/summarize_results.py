#!/usr/bin/env python3
"""Summarise JUnit XML results per suite (pytest, gtest, rostest) for `make test`.

Prints one line per suite and an overall ``N passed, N failed`` line; exits 1 when a test
failed or errored, when a suite ran no test, or when an expected result file is missing
(a test binary that crashed before writing its XML counts as a failure).

With ``--expect-from PACKAGE_ROOT`` the result files the package declares are expected by
name, derived from its sources so that a newly added suite is expected without editing
this script: ``pytest.xml``; ``gtest-<target>.xml`` for every ``catkin_add_gtest(<target>``
in ``CMakeLists.txt`` and ``cmake/*.cmake``; ``roslaunch-check_<path>.xml`` for every
``roslaunch_add_file_check(<path>)``; for every ``test/rostest/<name>.test``,
``rostest-test_rostest_<name>.xml`` and ``rosunit-<test-name>.xml`` for each of its
``<test test-name=...>`` nodes. Each expected file must exist and hold at least one test
case (a suite that is declared but never built or run, or that ran zero tests, fails the
verdict); one line per expected file names it with its counts.
"""
import argparse
import glob
import os
import re
import sys
import xml.etree.ElementTree as ET


def count(path):
    """(passed, failed, skipped, failed_names, cases) of one JUnit XML file; a case with a
    ``<failure>`` or an ``<error>`` element is a failed one."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        return 0, 1, 0, ["%s: unreadable XML (%s)" % (os.path.basename(path), err)], 0
    cases = list(root.iter("testcase"))
    passed = failed = skipped = 0
    names = []
    for case in cases:
        tags = {child.tag for child in case}
        if "failure" in tags or "error" in tags:
            failed += 1
            names.append("%s.%s" % (case.get("classname", ""), case.get("name", "")))
        elif "skipped" in tags:
            skipped += 1
        else:
            passed += 1
    if not cases:
        # rosunit writes suite-level errors (e.g. a test node that never started) as
        # attributes without testcases
        suites = [root] if root.tag == "testsuite" else list(root.iter("testsuite"))
        errors = sum(int(s.get("errors", 0) or 0) + int(s.get("failures", 0) or 0)
                     for s in suites)
        if errors:
            failed += errors
            names.append("%s: %d suite-level error(s)" % (os.path.basename(path), errors))
    return passed, failed, skipped, names, len(cases)


def suite_of(name):
    if name == "pytest.xml":
        return "pytest"
    if name.startswith("gtest-"):
        return "gtest"
    if name.startswith("rosunit-"):
        return "rostest"          # the test cases inside a rostest's test nodes
    if name.startswith("roslaunch-check"):
        return "rostest"          # roslaunch_add_file_check: every launch file resolves
    if name.startswith("rostest-"):
        return "rostest-nodes"    # one case per test node: counted for its failures
    return "other"


def _cmake_calls(text, command):
    """First arguments of every uncommented ``command(`` call in CMake source text."""
    text = re.sub(r"#[^\n]*", "", text)   # CMake line comments
    return re.findall(r"\b%s\s*\(\s*([^\s)]+)" % re.escape(command), text, re.IGNORECASE)


def expected_results(root):
    """Result file names the package at ``root`` declares (see the module docstring)."""
    expected = ["pytest.xml"]
    cmake_files = [os.path.join(root, "CMakeLists.txt")]
    cmake_files += sorted(glob.glob(os.path.join(root, "cmake", "*.cmake")))
    for path in cmake_files:
        if not os.path.isfile(path):
            continue
        with open(path, errors="replace") as handle:
            text = handle.read()
        for target in _cmake_calls(text, "catkin_add_gtest"):
            if "${" in target:
                raise ValueError("%s: catkin_add_gtest(%s ...): a target name from a "
                                 "variable cannot be expected by name" % (path, target))
            expected.append("gtest-%s.xml" % target)
        for checked in _cmake_calls(text, "roslaunch_add_file_check"):
            expected.append("roslaunch-check_%s.xml"
                            % checked.strip("\"").replace(":", "_").replace("/", "_"))
    for path in sorted(glob.glob(os.path.join(root, "test", "rostest", "*.test"))):
        name = os.path.splitext(os.path.basename(path))[0]
        expected.append("rostest-test_rostest_%s.xml" % name)
        try:
            launch = ET.parse(path).getroot()
        except ET.ParseError as err:
            raise ValueError("%s: not valid XML (%s)" % (path, err)) from None
        for test in launch.iter("test"):
            if test.get("test-name"):
                expected.append("rosunit-%s.xml" % test.get("test-name"))
    return list(dict.fromkeys(expected))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results")
    parser.add_argument("--log", help="catkin run_tests log, scanned for missing results")
    parser.add_argument("--expect-from", metavar="PACKAGE_ROOT",
                        help="expect the result files this package's sources declare")
    args = parser.parse_args()
    totals = {"pytest": [0, 0, 0], "gtest": [0, 0, 0], "rostest": [0, 0, 0]}
    failures = []
    per_file = {}
    for path in sorted(glob.glob(os.path.join(args.results, "*.xml"))):
        name = os.path.basename(path)
        suite = suite_of(name)
        p, f, s, names, cases = count(path)
        per_file[name] = (p, f, s, cases)
        if suite == "rostest-nodes":
            # a node that crashed or timed out shows only here; its passes are already
            # counted case by case from its rosunit file
            suite, p, s = "rostest", 0, 0
        t = totals.setdefault(suite, [0, 0, 0])
        t[0] += p
        t[1] += f
        t[2] += s
        failures += ["%s: %s" % (suite, n) for n in names]
    expected_lines = []
    if args.expect_from:
        try:
            expected = expected_results(args.expect_from)
        except ValueError as err:
            expected = []
            failures.append("expected suites: %s" % err)
        for name in expected:
            if name not in per_file:
                expected_lines.append("  MISSING  %s (declared, no result file)" % name)
                failures.append("missing results: %s" % name)
                continue
            p, f, s, cases = per_file[name]
            if cases == 0 and f == 0:
                expected_lines.append("  EMPTY    %s (ran zero tests)" % name)
                failures.append("ran zero tests: %s" % name)
                continue
            expected_lines.append("  %-8s %s (%d passed, %d failed, %d skipped)"
                                  % ("FAILED" if f else "ok", name, p, f, s))
    if args.log and os.path.exists(args.log):
        with open(args.log, errors="replace") as handle:
            log = handle.read()
        for missing in sorted(set(re.findall(r"Cannot find results, writing failure results to '([^']+)'", log))):
            failures.append("missing results: %s" % missing)
        if re.search(r"make(\[\d+\])?: \*\*\* .*Error", log) and "run_tests" in log:
            failures.append("catkin run_tests: make reported an error (see log)")
    ok = True
    for suite in ("pytest", "gtest", "rostest"):
        p, f, s = totals[suite]
        note = ""
        if p + f == 0:
            note = "  <- ran no test"
            ok = False
        if f:
            ok = False
        print("suite %-8s %d passed, %d failed, %d skipped%s" % (suite, p, f, s, note))
    if args.expect_from:
        print("expected result files (%d, from the package's sources):"
              % len(expected_lines))
        for line in expected_lines:
            print(line)
    for line in failures:
        print("  FAILED " + line)
    if failures:
        ok = False
    passed = sum(t[0] for t in totals.values())
    failed = sum(t[1] for t in totals.values())
    if not ok and failed == 0:
        failed = 1  # a suite that ran nothing or a missing result file is a failure too
    print("%d passed, %d failed" % (passed, failed))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
