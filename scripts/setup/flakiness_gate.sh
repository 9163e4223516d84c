#!/bin/bash
# The flakiness gate: runs `make test` in N fresh clones of the committed HEAD, one after another (never in
# parallel: load is what makes a timing-dependent test fail, and two suites at once would be load we made), and
# reports every test that failed in any run. Exits 1 when any run failed or a test failed anywhere.
#   scripts/setup/flakiness_gate.sh [N] [OUT]   (N = 5; OUT = build/flakiness_gate)
# Each run takes a full build plus the suite (about 10 min on 2 cores); OUT/run-K/ keeps each run's output and
# results, OUT/summary.txt the per-run closing lines and the failures.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
runs=${1:-5}
out=${2:-$root/build/flakiness_gate}
case $runs in ''|*[!0-9]*|0) echo "usage: $0 [N >= 1] [OUT]" >&2; exit 2;; esac
if ! git -C "$root" diff --quiet HEAD; then
  echo "[gate] note: uncommitted changes are not tested; the clones hold HEAD $(git -C "$root" rev-parse --short HEAD)"
fi
rm -rf "$out"
mkdir -p "$out"
summary="$out/summary.txt"
: > "$summary"
failed_runs=0
for k in $(seq 1 "$runs"); do
  run="$out/run-$k"
  mkdir -p "$run"
  clone=$(mktemp -d "${TMPDIR:-/tmp}/gl_gate_XXXXXX")
  git clone -q "$root" "$clone/gesture_learning"
  echo "[gate] run $k of $runs: make test in $clone/gesture_learning ($(date +%H:%M:%S), load $(cut -d' ' -f1-3 /proc/loadavg))"
  start=$(date +%s)
  (cd "$clone/gesture_learning" && CI=true make test) > "$run/make_test.log" 2>&1 < /dev/null
  rc=$?
  secs=$(( $(date +%s) - start ))
  cp -r "$clone/gesture_learning/build/.ws/build/test_results" "$run/" 2>/dev/null
  cp "$clone/gesture_learning/build/.ws/test.log" "$run/" 2>/dev/null
  line=$(tail -1 "$clone/gesture_learning/build/.ws/test_summary.txt" 2>/dev/null || echo "no summary")
  echo "run $k: rc $rc, ${secs} s: $line" | tee -a "$summary"
  grep '^FAILED ' "$clone/gesture_learning/build/.ws/test_summary.txt" 2>/dev/null | sed "s/^/run $k: /" | tee -a "$summary"
  [ "$rc" -ne 0 ] && failed_runs=$((failed_runs + 1))
  rm -rf "$clone"
done
echo "[gate] failures by test, over $runs runs:"
grep -h '^run [0-9]*: FAILED ' "$summary" | sed 's/^run [0-9]*: FAILED //' | sort | uniq -c | sort -rn || true
echo "[gate] $((runs - failed_runs)) of $runs runs passed (details: $out)"
[ "$failed_runs" -eq 0 ]
