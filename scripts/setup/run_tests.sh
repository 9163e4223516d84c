#!/bin/bash
# Runs every test: gtest and rostest through catkin, then pytest; prints one closing line
# "N passed, N failed" that counts all of them, and exits non-zero when anything failed.
set -o pipefail
source "$(dirname "$0")/env.sh"
results="$GL_WS/build/test_results"
rm -rf "$results"
mkdir -p "$results/gesture_learning"
cd "$GL_WS" || exit 1
echo "[test] gtest + rostest (catkin_make run_tests)"
catkin_make -j"${GL_JOBS:-2}" run_tests > "$GL_WS/test.log" 2>&1
grep -E "^\[ *(RUN|  FAILED|       OK) *\]|FAILURE|\[ROSTEST\]|Ran [0-9]+ test" "$GL_WS/test.log" | grep -vE "^\[ RUN" | tail -80
cd "$GL_ROOT" || exit 1
echo "[test] pytest"
# A test that hangs dumps every thread's stack after GL_PYTEST_STACKS_S, and the whole suite (about 2 min) is
# stopped after GL_PYTEST_LIMIT_S, so `make test` always ends and says why.
timeout -k 30 "${GL_PYTEST_LIMIT_S:-600}" /usr/bin/python3 -m pytest -q -p no:cacheprovider \
  -o faulthandler_timeout="${GL_PYTEST_STACKS_S:-300}" test/python --junitxml="$results/gesture_learning/pytest.xml"
pytest_rc=$?
[ $pytest_rc -eq 5 ] && echo "[test] pytest collected no tests"
echo "[test] catkin_test_results"
catkin_test_results "$results" | tail -3
/usr/bin/python3 "$GL_ROOT/scripts/setup/summarise_tests.py" "$results" | tee "$GL_WS/test_summary.txt"
summary_rc=${PIPESTATUS[0]}
# A pytest that was killed or crashed wrote no results: the summary above cannot count what never ran.
case $pytest_rc in
  0|1|5) exit "$summary_rc";;
  124|137) echo "[test] pytest stopped after ${GL_PYTEST_LIMIT_S:-600} s: its tests are missing from the count above"; exit 1;;
  *) echo "[test] pytest did not finish (exit $pytest_rc): its tests are missing from the count above"; exit 1;;
esac
