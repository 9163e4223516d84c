#!/usr/bin/python3
"""Learning benchmark: emulator speed with the thesis' confidence table (K = 5, 200 seeds x 500 interactions),
in seed-interactions per second (one interaction of one run = one iteration), plus the Bayesian learner's."""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_file import merge, metric  # noqa: E402

from gesture_learning.learning.emulator import EmulationConfig, emulate  # noqa: E402


def rate(learner, seeds, iterations, repeats):
    best = 0.0
    for r in range(repeats):
        res = emulate(EmulationConfig(gestures=5, accuracy=0.6, iterations=iterations, seeds=seeds, seed=r), learner)
        best = max(best, seeds * iterations / res.seconds)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seeds', type=int, default=200)
    ap.add_argument('--iterations', type=int, default=500)
    ap.add_argument('--repeats', type=int, default=3, help='best of this many runs')
    ap.add_argument('--no-write', action='store_true', help='do not update bench/results.json')
    a = ap.parse_args()
    table = rate('confidence_table', a.seeds, a.iterations, a.repeats)
    bayes = rate('bayes', a.seeds, a.iterations, a.repeats)
    single = rate('confidence_table', 1, a.iterations, a.repeats)
    print(f'[learning] emulator, K = 5, {a.seeds} seeds x {a.iterations} interactions: confidence table '
          f'{table:,.0f} it/s, bayes (120 permutations) {bayes:,.0f} it/s; one seed alone {single:,.0f} it/s')
    if not a.no_write:
        merge({
            'learning.emulator_iterations_per_s': metric(
                table, 'seed-interactions per second', 'issue #7: 200 seeds x 500 iterations x all configs in '
                'seconds; one seed at a time (no vectorisation) measured alongside', learner='confidence_table',
                gestures=5, seeds=a.seeds, iterations=a.iterations, single_seed_iterations_per_s=single),
            'learning.emulator_bayes_iterations_per_s': metric(
                bayes, 'seed-interactions per second', 'confidence table rate (same run)', learner='bayes',
                gestures=5, seeds=a.seeds, iterations=a.iterations),
        })
    return 0 if table > 0 else 1


if __name__ == '__main__':
    sys.exit(main())
