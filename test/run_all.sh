#!/usr/bin/env bash
# Runs every test suite of the package and prints one summary line per suite plus an
# overall "N passed, N failed" line. Exit status is non-zero when any test failed or
# errored, when a suite ran no test at all, or when a suite the sources declare (see
# test/summarize_results.py) left no result or ran zero tests. Called by `make test`.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
# ROS logs of the test runs stay in the workspace (and work where HOME is unset)
export ROS_HOME="${ROS_HOME:-$root/.ws/ros_home}"
results="$root/.ws/test_results_all"
rm -rf "$results" "$root/.ws/build/test_results"
mkdir -p "$results"

echo "=== pytest (ROS-free cores and node adapters) ==="
scripts/ros_env python -m pytest -q -p no:cacheprovider --junitxml="$results/pytest.xml"
echo "pytest exit status: $?"

echo "=== gtest + rostest (catkin run_tests) ==="
# catkin_make run_tests exits 0 even when tests fail: the verdict comes from the XML.
(cd "$root/.ws" && "$root/scripts/ros_env" catkin_make run_tests -j1 \
   -DPYTHON_EXECUTABLE=/usr/bin/python3 > "$root/.ws/run_tests.log" 2>&1)
echo "catkin run_tests exit status: $? (log: .ws/run_tests.log)"
if [ -d "$root/.ws/build/test_results/active_object_search" ]; then
  cp "$root/.ws/build/test_results/active_object_search/"*.xml "$results/" 2>/dev/null
fi

# the verdict expects, by name, every suite the sources declare (pytest, each gtest
# target, the launch check, each rostest file and each of its test nodes)
scripts/ros_env python test/summarize_results.py "$results" --log "$root/.ws/run_tests.log" \
  --expect-from "$root"
