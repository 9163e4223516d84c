#!/usr/bin/python3
"""Recognition latency: from a finished segment (its feature graphs buffered) to class probabilities.

Runs the C++ tool recognition_bench (src/tools/recognition_bench.cpp): affinity matrix of a 60-frame synthetic
gesture + INTER_AREA resize + minmax + 50 detectors + a 50-20-4 classifier, median over repeats, for S = 10 and
S = 32. Writes recognition.ms_per_classification (value = the S = 10 median, the target's case)."""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_file import merge, metric  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOOL = os.path.join(ROOT, '.ws', 'devel', 'lib', 'gesture_learning', 'recognition_bench')


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--repeats', type=int, default=500)
    ap.add_argument('--frames', type=int, default=60, help='feature graphs per segment (2 s at 30 Hz)')
    ap.add_argument('--detectors', type=int, default=50)
    ap.add_argument('--no-write', action='store_true', help='do not update bench/results.json')
    a = ap.parse_args()
    if not os.path.exists(TOOL):
        print(f'[recognition] {TOOL} missing: run make build first', file=sys.stderr)
        return 1
    out = subprocess.run([TOOL, '--sizes', '10,32', '--detectors', str(a.detectors), '--frames', str(a.frames),
                          '--repeats', str(a.repeats)], capture_output=True, text=True)
    if out.returncode:
        print(f'[recognition] recognition_bench failed: {out.stderr}', file=sys.stderr)
        return 1
    rows = {r['S']: r for r in map(json.loads, out.stdout.strip().splitlines())}
    for s, r in sorted(rows.items()):
        print(f'[recognition] S = {s}: median {r["median_ms"]:.3f} ms per classification '
              f'(affinity matrix alone {r["affinity_median_ms"]:.3f} ms, p90 {r["p90_ms"]:.3f} ms; '
              f'{r["frames"]} frames, {r["detectors"]} detectors, {r["repeats"]} repeats)')
    if not a.no_write:
        merge({'recognition.ms_per_classification': metric(
            rows[10]['median_ms'], 'ms (median, segment end to class probabilities, S = 10)',
            'target < 1 ms at S = 10 (issue 5)',
            s32_ms=rows[32]['median_ms'], s10_affinity_ms=rows[10]['affinity_median_ms'],
            s32_affinity_ms=rows[32]['affinity_median_ms'], frames=a.frames, detectors=a.detectors,
            repeats=a.repeats, measured_by='src/tools/recognition_bench.cpp (core, no ROS transport)')})
    return 0  # non-zero only when nothing could be measured (run_benchmarks.py convention)


if __name__ == '__main__':
    sys.exit(main())
