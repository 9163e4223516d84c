#!/usr/bin/python3
"""Closed-loop benchmark (issue: the integrated experiment): the whole two-robot loop, vision on both sides,
over simulator seeds. Per run: was the mapping learnt within --within interactions and kept to the end; the
real-time factor of the whole loop (two cameras at 30 Hz); the reaction latency (end of the demonstrator's gesture
to the start of the learner's reaction, simulated time). Merges experiment.* into bench/results.json."""
import argparse
import math
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_file import merge, metric  # noqa: E402

from gesture_learning import gesture_sets  # noqa: E402
from gesture_learning.experiment import sweep  # noqa: E402
from gesture_learning.learning.learners import LEARNERS  # noqa: E402
from gesture_learning.learning.settings import LEARNING  # noqa: E402


def summary_of(result):
    """The per-run figures of a sweep result (gesture_learning.experiment.sweep); a run without a report counts as
    not learnt."""
    if result['report'] is None:
        print(f'[experiment] {result["name"]}: {result["error"]}; counted as not learnt', flush=True)
        summary = {'first_stable_full_mapping': None, 'green_rate': 0.0, 'recognition_accuracy': 0.0,
                   'reaction_perception_accuracy': None, 'real_time_factor': float('nan'),
                   'reaction_latency_ms_median': float('nan'), 'problems': [result['error']]}
    else:
        summary = dict(result['report']['summary'])
        summary['problems'] = result['report'].get('health', {}).get('problems', [])
    summary['wall_s'] = result['wall_s']
    return summary


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--gesture-set', default='two', choices=gesture_sets.names(),
                    help='gesture set (config/gesture_sets/<name>.yaml)')
    ap.add_argument('--seeds', type=int, default=10, help='simulator seeds 1..N')
    ap.add_argument('--interactions', type=int, default=14)
    ap.add_argument('--within', type=int, default=10, help='learnt (and kept) within this many interactions')
    ap.add_argument('--learner', default=LEARNING.default('learner.kind'), choices=sorted(LEARNERS))
    ap.add_argument('--out', default=None, help='keep the runs here (default: a temporary folder)')
    where = ap.add_mutually_exclusive_group()
    where.add_argument('--workers', type=int, default=1,
                       help='runs at once (each loop takes a core: more than 1 changes the real-time factor measured)')
    where.add_argument('--scheduler', default=None, help='address of a dask-scheduler: every run is a Dask task')
    a = ap.parse_args()
    # absolute: roslaunch runs the monitor in ROS_HOME, where a relative folder would end up
    folder = os.path.abspath(a.out) if a.out else tempfile.mkdtemp(prefix='gl_bench_experiment_')
    plan = sweep.plan([a.gesture_set], [a.learner], range(1, a.seeds + 1), a.interactions)
    runs = []
    for seed, result in zip(range(1, a.seeds + 1), sweep.sweep(plan, folder, workers=a.workers,
                                                                scheduler=a.scheduler)):
        s = summary_of(result)
        learnt = s['first_stable_full_mapping']
        runs.append(s)
        read_right = s['reaction_perception_accuracy']  # None: no reaction was shown
        print(f'[experiment] {a.gesture_set} seed {seed}: learnt from {learnt or "never"}, greens {s["green_rate"]:.2f}, '
              f'recognition {s["recognition_accuracy"]:.2f}, reactions read right '
              f'{"n/a" if read_right is None else format(read_right, ".2f")}, RTF {s["real_time_factor"]:.2f}, '
              f'latency {s["reaction_latency_ms_median"]:.0f} ms, {s["wall_s"]:.0f} s wall'
              + (f', problems: {"; ".join(s["problems"])}' if s['problems'] else ''), flush=True)
    ok = sum(1 for s in runs if s['first_stable_full_mapping'] and s['first_stable_full_mapping'] <= a.within)
    def median_of(key):  # over the runs that measured it
        values = [s[key] for s in runs if s.get(key) is not None and math.isfinite(s[key])]
        return statistics.median(values) if values else float('nan')
    rtf, latency = median_of('real_time_factor'), median_of('reaction_latency_ms_median')
    recognition = median_of('recognition_accuracy')
    reading = median_of('reaction_perception_accuracy')
    print(f'[experiment] {a.gesture_set}: learnt within {a.within} in {ok}/{len(runs)} seeds; median RTF {rtf:.2f}; '
          f'median reaction latency {latency:.0f} ms; median in-loop recognition {recognition:.2f}; '
          f'median reactions read right by the demonstrator {reading:.2f}')
    targets = {'two': '>= 9 of 10 seeds within 10 interactions', 'five': '>= 8 of 10 seeds within 40 interactions'}
    # the whole-loop speed and latency are headline figures of the two-gesture experiment; other sets get their own
    prefix = 'experiment.' if a.gesture_set == 'two' else f'experiment.{a.gesture_set}.'
    merge({
        f'experiment.{a.gesture_set}.seeds_learnt_within_{a.within}': metric(
            ok, f'seeds of {len(runs)}', f'target {targets.get(a.gesture_set, "none set")}; thesis never closed the loop',
            first_stable_full_mapping=[s['first_stable_full_mapping'] for s in runs], interactions=a.interactions),
        f'{prefix}real_time_factor': metric(
            rtf, 'simulated s per wall s (median over runs)', 'target >= 2 (whole loop, two cameras at 30 Hz, 2 cores)',
            per_run=[round(s['real_time_factor'], 3) for s in runs], gesture_set=a.gesture_set),
        f'{prefix}reaction_latency_ms': metric(
            latency, 'ms simulated (median of per-run medians)', 'target <= 100 ms: end of gesture to start of reaction',
            per_run=[round(s['reaction_latency_ms_median'], 1) for s in runs], gesture_set=a.gesture_set),
        f'experiment.{a.gesture_set}.in_loop_recognition_accuracy': metric(
            recognition, 'fraction of gestures recognised right (median over runs)', 'offline kfold accuracy of the model',
            per_run=[s['recognition_accuracy'] for s in runs]),
        f'experiment.{a.gesture_set}.reaction_perception_accuracy': metric(
            reading, "fraction of reactions the demonstrator read right (median over runs)",
            'its misreadings are wrong lights, the learner\'s only teacher',
            per_run=[s['reaction_perception_accuracy'] for s in runs]),
    })
    return 0


if __name__ == '__main__':
    sys.exit(main())
