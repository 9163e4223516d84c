"""The sweep of closed-loop experiments (gesture_learning.experiment.sweep, scripts/sweep): its plan and table, and
two runs as Dask tasks on a real dask-scheduler with two dask-worker processes, each run with its own ROS master and
results folder."""
import json
import os
import subprocess
import sys

import pytest

from gesture_learning.experiment import sweep
from package_tools import dask_cluster, find_tool

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEP = os.path.join(ROOT, 'scripts', 'sweep')


def test_plan_is_every_combination_in_order():
    runs = sweep.plan(['two', 'five'], ['bayes', 'thompson'], [1, 2], 5)
    assert len(runs) == 8
    assert [r.name for r in runs[:3]] == ['two-bayes-seed1', 'two-bayes-seed2', 'two-thompson-seed1']
    assert runs[-1].name == 'five-thompson-seed2' and runs[-1].interactions == 5
    with pytest.raises(ValueError):
        sweep.plan(['two'], [], [1], 5)
    with pytest.raises(ValueError):
        sweep.plan(['two'], ['bayes'], [1], 0)


def test_table_counts_learnt_runs():
    def result(learner, first):
        return {'run': {'gesture_set': 'two', 'learner': learner, 'seed': 1, 'interactions': 10},
                'report': {'summary': {'first_stable_full_mapping': first}}}
    rows = sweep.table([result('bayes', 3), result('bayes', None), result('bayes', 12), result('thompson', 9)], 10)
    assert '| two | bayes | 1/3 | 3, never, 12 |' in rows
    assert '| two | thompson | 1/1 | 9 |' in rows
    assert not sweep.learnt_within({'report': None}, 10)


@pytest.mark.parametrize('args, message', [(['--learners', 'nope'], 'unknown learner'),
                                           (['--gesture-sets', 'six'], 'unknown gesture set'),
                                           (['--seeds', 'a-b'], '--seeds wants'),
                                           (['--workers', '2', '--scheduler', 'tcp://x:1'], 'not allowed with')])
def test_bad_arguments_exit_2(tmp_path, args, message):
    r = subprocess.run(['/usr/bin/python3', SWEEP, '--out', str(tmp_path), *args], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2 and message in r.stderr, r.stderr


def test_two_seeds_as_dask_tasks_on_two_workers(tmp_path):
    """Each run a Dask task: its own ROS master (ports differ), its own folder, its report back to the client."""
    pytest.importorskip('distributed')
    if find_tool('extract_dataset') is None:   # the nodelets are built with the tools
        pytest.skip('the package is not built (make build)')
    env = dict(os.environ)   # the sourced workspace, as a user starts workers (src/ first would hide its messages)
    out = tmp_path / 'sweep'
    with dask_cluster(tmp_path / 'dask.log', 120.0, env, workers=2, threads=1) as (address, _):
        r = subprocess.run(['/usr/bin/python3', SWEEP, '--seeds', '1-2', '--interactions', '2', '--within', '2',
                            '--out', str(out), '--scheduler', address], capture_output=True, text=True, env=env,
                           timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:] + (tmp_path / 'dask.log').read_text()[-2000:]
    results = json.loads((out / 'sweep.json').read_text())['runs']
    assert [x['name'] for x in results] == ['two-bayes-seed1', 'two-bayes-seed2']
    for x in results:
        assert x['error'] is None, x
        summary = x['report']['summary']
        assert summary['interactions'] == 2, summary
        with open(os.path.join(x['folder'], 'interactions.jsonl')) as f:
            assert len(f.read().splitlines()) == 2
    assert (out / 'sweep.md').read_text().startswith('| gesture set | learner |')
