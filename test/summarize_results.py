#!/usr/bin/env python3
"""Summarise JUnit XML results per suite (pytest, gtest, rostest) for `make test`.

Prints one line per suite and an overall ``N passed, N failed`` line; exits 1 when a test
failed or errored, when a suite ran no test, or when an expected result file is missing
(a test binary that crashed before writing its XML counts as a failure).
"""
import argparse
import glob
import os
import re
import sys
import xml.etree.ElementTree as ET


def count(path):
    """(passed, failed, skipped, failed_names) of one JUnit XML file."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as err:
        return 0, 1, 0, ["%s: unreadable XML (%s)" % (os.path.basename(path), err)]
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
    return passed, failed, skipped, names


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


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("results")
    parser.add_argument("--log", help="catkin run_tests log, scanned for missing results")
    args = parser.parse_args()
    totals = {"pytest": [0, 0, 0], "gtest": [0, 0, 0], "rostest": [0, 0, 0]}
    failures = []
    for path in sorted(glob.glob(os.path.join(args.results, "*.xml"))):
        suite = suite_of(os.path.basename(path))
        p, f, s, names = count(path)
        if suite == "rostest-nodes":
            # a node that crashed or timed out shows only here; its passes are already
            # counted case by case from its rosunit file
            suite, p, s = "rostest", 0, 0
        t = totals.setdefault(suite, [0, 0, 0])
        t[0] += p
        t[1] += f
        t[2] += s
        failures += ["%s: %s" % (suite, n) for n in names]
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
