#!/usr/bin/python3
"""Benchmark: decoding CPPN genomes into substrate weights, vectorised (gesture_learning.evolution.cppn) versus
neat-python's own FeedForwardNetwork queried once per substrate point, on the same grown genomes.
Merges evolution.genome_evals_per_s.S{10,32} and evolution.neat_python_feedforward_evals_per_s.S{10,32}."""
import argparse
import os
import random
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), 'src'))

import neat  # noqa: E402
from results_file import merge, metric  # noqa: E402
from gesture_learning.evolution import cppn  # noqa: E402
from gesture_learning.evolution.bank import load_settings  # noqa: E402
from gesture_learning.evolution.evolve import make_neat_config, private_random  # noqa: E402


def grown_genomes(n, mutations, seed):
    """n CPPNs, each grown by `mutations` rounds of neat-python mutation (as evolution grows them)."""
    config = make_neat_config(load_settings()['neat_ini'])
    with private_random(random.Random(seed)):
        pop = neat.Population(config)
        genomes = list(pop.population.values())[:n]
        for g in genomes:
            for _ in range(mutations):
                g.mutate(config.genome_config)
    return genomes, config


def rate(fn, count, seconds):
    """Evaluations per second of fn() that evaluates `count` genomes, repeated for >= `seconds`."""
    done, t0 = 0, time.perf_counter()
    while True:
        fn()
        done += count
        dt = time.perf_counter() - t0
        if dt >= seconds:
            return done / dt


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seconds', type=float, default=2.0, help='minimum time per measurement')
    ap.add_argument('--no-write', action='store_true')
    a = ap.parse_args()
    genomes, config = grown_genomes(50, 20, seed=1)
    sizes = np.array([g.size() for g in genomes])
    desc = (f'{len(genomes)} CPPNs grown by 20 neat-python mutation rounds (median {int(np.median(sizes[:, 0]))} '
            f'nodes, {int(np.median(sizes[:, 1]))} enabled connections)')
    out = {}
    for S in (10, 32):
        sub = cppn.Substrate(S, 0.2, 1.0)
        fast = rate(lambda: sub.decode_population(genomes, config), len(genomes), a.seconds)
        few = genomes[:10]
        slow = rate(lambda: [cppn.decode_one_query_at_a_time(g, config, sub) for g in few], len(few), a.seconds)
        print(f'S={S}: vectorised {fast:.0f} genomes/s, neat-python FeedForwardNetwork {slow:.0f} genomes/s, '
              f'{fast / slow:.1f}x')
        out[f'evolution.genome_evals_per_s.S{S}'] = metric(
            round(fast, 1), 'genomes/s', f'neat-python FeedForwardNetwork, one query per point: {slow:.0f}/s '
            f'(target >= 10x)', speedup=round(fast / slow, 2), substrate=f'{S}x{S} -> 1 (+ bias query)',
            genomes=desc, what='CPPN query at every substrate point + HyperNEAT weight expression, 1 core')
        out[f'evolution.neat_python_feedforward_evals_per_s.S{S}'] = metric(
            round(slow, 1), 'genomes/s', 'reference for evolution.genome_evals_per_s', substrate=f'{S}x{S}',
            genomes=desc)
    if not a.no_write:
        merge(out)
    return 0


if __name__ == '__main__':
    sys.exit(main())
