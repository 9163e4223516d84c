#!/bin/bash
# Runs every test: gtest and rostest through catkin, then pytest, then the install-space check (check_install.py),
# and prints one closing line
# "N passed, N failed[, N skipped]" that counts all of them, as the last line. It cannot say "0 failed" for tests
# that did not run: a failed `catkin_make run_tests` (a test target that did not build, make killed) and a pytest
# that ended with anything but 0 or 1 are recorded as failed cases, and every result file the tree promises (one per
# gtest file, per .test, and pytest's) that is missing counts as a failure (summarise_tests.py --expect-from).
set -o pipefail
# the whole suite on a loopback of its own: nothing outside can reach its ROS nodes (loopback_only.sh says why)
[ -z "${GL_IN_LOOPBACK_NS:-}" ] && exec bash "$(dirname "$0")/loopback_only.sh" bash "$0" "$@"
source "$(dirname "$0")/env.sh"
results="$GL_WS/build/test_results"
rm -rf "$results"
mkdir -p "$results/gesture_learning"
summarise=("/usr/bin/python3" "$GL_ROOT/scripts/setup/summarise_tests.py")
record_failure() { "${summarise[@]}" --record-failure "$results/gesture_learning/$1" "$2" "$3"; }

cd "$GL_WS" || exit 1
echo "[test] gtest + rostest (catkin_make run_tests_gesture_learning_{gtest,rostest})"
# Not the whole run_tests: it also holds pytest (cmake/python_tests.cmake, for plain `catkin_make run_tests`), which
# runs below with its own time limit, so that it runs and counts once.
catkin_make -j"${GL_JOBS:-2}" run_tests_gesture_learning_gtest run_tests_gesture_learning_rostest > "$GL_WS/test.log" 2>&1
catkin_rc=$?
grep -E "^\[ *(RUN|  FAILED|       OK) *\]|FAILURE|\[ROSTEST\]|Ran [0-9]+ test" "$GL_WS/test.log" | grep -vE "^\[ RUN" | tail -80
# run_tests exits 0 when tests fail (their XML says so), and non-zero only when make itself failed: then the targets
# after the failing one never ran. Recorded as a failure; the missing result files are counted below as well.
[ $catkin_rc -ne 0 ] && record_failure catkin_run_tests.xml catkin_make_run_tests \
  "catkin_make run_tests exited $catkin_rc (see $GL_WS/test.log)"

cd "$GL_ROOT" || exit 1
echo "[test] pytest"
# A test that hangs dumps every thread's stack after GL_PYTEST_STACKS_S, and the whole suite is stopped after
# GL_PYTEST_LIMIT_S, so `make test` always ends and says why. The limit is a hang guard, not a speed target: the
# suite takes about 4 min on an idle 2-core machine and went past 10 min at a load of 15 (2026-12-18).
timeout -k 30 "${GL_PYTEST_LIMIT_S:-1500}" /usr/bin/python3 -m pytest -q -p no:cacheprovider \
  -o faulthandler_timeout="${GL_PYTEST_STACKS_S:-300}" test/python --junitxml="$results/gesture_learning/pytest.xml"
pytest_rc=$?
case $pytest_rc in
  0|1) ;;  # its XML holds every case, passed or failed
  5) record_failure pytest_exit.xml pytest "pytest collected no tests (exit 5)";;
  124|137) record_failure pytest_exit.xml pytest \
    "pytest stopped after ${GL_PYTEST_LIMIT_S:-1500} s: the tests after the one running then are not counted";;
  *) record_failure pytest_exit.xml pytest "pytest did not finish (exit $pytest_rc): some tests are not counted";;
esac

echo "[test] install space (check_install.py)"
# catkin_make install into a fresh prefix, then the simulator, an experiment and evaluate_dataset from there alone.
# It writes its own JUnit file (install_check.xml); a check that ended without one is recorded as failed.
/usr/bin/python3 "$GL_ROOT/scripts/setup/check_install.py" --junit "$results/gesture_learning/install_check.xml"
install_rc=$?
[ -f "$results/gesture_learning/install_check.xml" ] || record_failure install_check.xml install_check \
  "check_install.py ended (exit $install_rc) without writing its results"

echo "[test] catkin_test_results"
catkin_test_results "$results" | tail -3
# The closing line comes last: every explanation (FAILED ..., missing results) is printed before it.
"${summarise[@]}" "$results" --expect-from "$GL_ROOT" > "$GL_WS/test_summary.txt"
summary_rc=$?
cat "$GL_WS/test_summary.txt"
exit $summary_rc
