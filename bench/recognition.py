#!/usr/bin/python3
"""Recognition latency: from a finished segment (its feature graphs buffered) to class probabilities.

Runs the C++ tool recognition_bench (src/tools/recognition_bench.cpp): affinity matrix of a 60-frame synthetic
gesture + INTER_AREA resize + minmax + 50 detectors + a 50-20-4 classifier, median over repeats, for S = 10 and
S = 32. Writes recognition.ms_per_classification (value = the S = 10 median, the target's case), then for every
classifier kind (classifier.h; --kind of the tool) recognition.ms_per_classification.<kind>: the same chain, S = 10,
with that kind's classifier (rprop_mlp: 50-20-4, lda: a 4 x 50 linear function, dtw_kernel: 200 prototypes of 20
frames). Measured, not asserted.
Then (unless --no-nodelet) the same through the Recognition nodelet: its processing_ms per segment
(recognition.nodelet_processing_ms), from receiving the ENDED segment to publishing the classification."""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_file import merge, metric  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KINDS = ('rprop_mlp', 'lda', 'dtw_kernel')   # the kinds recognition_bench --kind builds (makeClassifier's table)
# dtw_kernel's shape (issue 22): 200 training sequences as prototypes, resampled to classifier.dtw_frames' default
DTW_PROTOTYPES, DTW_FRAMES = 200, 20
TOOL = os.path.join(os.environ.get('GL_WS', os.path.join(ROOT, 'build', '.ws')), 'devel', 'lib', 'gesture_learning', 'recognition_bench')


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--repeats', type=int, default=500)
    ap.add_argument('--frames', type=int, default=60, help='feature graphs per segment (2 s at 30 Hz)')
    ap.add_argument('--detectors', type=int, default=50)
    ap.add_argument('--no-write', action='store_true', help='do not update bench/results.json')
    ap.add_argument('--no-nodelet', action='store_true', help='skip the nodelet stage (needs roslaunch)')
    ap.add_argument('--segments', type=int, default=30, help='segments sent to the nodelet per substrate size')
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
    per_kind = {}
    for kind in KINDS:
        run = subprocess.run([TOOL, '--sizes', '10', '--detectors', str(a.detectors), '--frames', str(a.frames),
                              '--repeats', str(a.repeats), '--kind', kind, '--prototypes', str(DTW_PROTOTYPES),
                              '--dtw-frames', str(DTW_FRAMES)], capture_output=True, text=True)
        if run.returncode:
            print(f'[recognition] recognition_bench --kind {kind} failed: {run.stderr}', file=sys.stderr)
            return 1
        per_kind[kind] = json.loads(run.stdout.strip().splitlines()[-1])
        print(f'[recognition] kind {kind}, S = 10: median {per_kind[kind]["median_ms"]:.3f} ms per classification '
              f'(p90 {per_kind[kind]["p90_ms"]:.3f} ms)')
    for s, r in sorted(rows.items()):
        print(f'[recognition] S = {s}: median {r["median_ms"]:.3f} ms per classification '
              f'(affinity matrix alone {r["affinity_median_ms"]:.3f} ms, p90 {r["p90_ms"]:.3f} ms; '
              f'{r["frames"]} frames, {r["detectors"]} detectors, {r["repeats"]} repeats)')
    nodelet = {}
    if not a.no_nodelet:
        for s in (10, 32):
            run = subprocess.run([sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                               'recognition_nodelet.py'), '--size', str(s),
                                  '--detectors', str(a.detectors), '--frames', str(a.frames),
                                  '--segments', str(a.segments)], capture_output=True, text=True)
            last = (run.stdout.strip().splitlines() or ['{}'])[-1]
            r = json.loads(last) if last.startswith('{') else {}
            nodelet[s] = (r.get('median_ms'), r.get('segments', 0))
            print(f'[recognition] nodelet S = {s}: median processing_ms {nodelet[s][0]} over {nodelet[s][1]} segments')
            if nodelet[s][0] is None:
                print(run.stdout[-2000:], run.stderr[-2000:], file=sys.stderr)
    if not a.no_write:
        if nodelet and nodelet[10][0] is not None:
            merge({'recognition.nodelet_processing_ms': metric(
                nodelet[10][0], 'ms (median GestureClassification.processing_ms, S = 10)',
                'target < 1 ms at S = 10 (issue 5); core alone: recognition.ms_per_classification',
                s32_ms=nodelet[32][0], segments=nodelet[10][1], frames=a.frames, detectors=a.detectors,
                measured_by='bench/recognition_nodelet.py (Recognition nodelet, models written by yaml.safe_dump)')})
        merge({'recognition.ms_per_classification': metric(
            rows[10]['median_ms'], 'ms (median, segment end to class probabilities, S = 10)',
            'target < 1 ms at S = 10 (issue 5)',
            s32_ms=rows[32]['median_ms'], s10_affinity_ms=rows[10]['affinity_median_ms'],
            s32_affinity_ms=rows[32]['affinity_median_ms'], frames=a.frames, detectors=a.detectors,
            repeats=a.repeats, measured_by='src/tools/recognition_bench.cpp (core, no ROS transport)')})
        merge({f'recognition.ms_per_classification.{kind}': metric(
            r['median_ms'], f'ms (median, segment end to class probabilities, S = 10, classifier kind {kind})',
            'issue 22: every kind < 1 ms (measured, not asserted)', p90_ms=r['p90_ms'],
            affinity_ms=r['affinity_median_ms'], frames=a.frames, detectors=a.detectors, repeats=a.repeats,
            classes=4, measured_by=f'src/tools/recognition_bench.cpp --kind {kind} (core, no ROS transport)',
            **({'prototypes': r['prototypes'], 'dtw_frames': r['dtw_frames'], 'dtw_band': r['dtw_band']}
               if kind == 'dtw_kernel' else {}))
            for kind, r in per_kind.items()})
    if nodelet and any(v[0] is None for v in nodelet.values()):
        return 1
    return 0  # non-zero only when nothing could be measured (run_benchmarks.py convention)


if __name__ == '__main__':
    sys.exit(main())
