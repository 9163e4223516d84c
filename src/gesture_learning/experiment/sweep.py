"""Sweeps of closed-loop experiments: gesture sets x learners x seeds. Each run is one `roslaunch gesture_learning
experiment.launch` with a ROS master of its own on a free port and a results folder of its own, so runs share
nothing and any number can go at once: one after another, in local processes (`workers`), or as Dask tasks on a
cluster (`scheduler`: the address of a running dask-scheduler; its workers need the package sourced). The runs go
through evolution.parallel.run_tasks, the one task runner of the package (local pool or Dask, results in task
order). Every run's report comes back to the caller (summary.json's content), so the runs' folders may stay on the
machines that made them.

ROS-free: roslaunch is a subprocess here, never rospy."""
import argparse
import dataclasses
import json
import os
import socket
import subprocess
import sys
import time
from typing import Dict, List, Optional, Sequence

from gesture_learning.evolution.parallel import run_tasks

# Wall seconds a run may take per interaction before it is stopped and counted as not learnt (a loaded machine
# runs the loop slower; 60 s is more than 10x a quiet 2-core machine's time per interaction).
TIMEOUT_PER_INTERACTION_S = 60.0


@dataclasses.dataclass(frozen=True)
class Run:
    gesture_set: str
    learner: str
    seed: int
    interactions: int

    @property
    def name(self) -> str:
        return f'{self.gesture_set}-{self.learner}-seed{self.seed}'


def plan(gesture_sets: Sequence[str], learners: Sequence[str], seeds: Sequence[int], interactions: int) -> List[Run]:
    """Every combination, gesture set slowest, seed fastest."""
    if interactions < 1:
        raise ValueError(f'interactions must be >= 1, got {interactions}')
    if not gesture_sets or not learners or not seeds:
        raise ValueError('a sweep needs at least one gesture set, one learner and one seed')
    return [Run(g, l, int(s), interactions) for g in gesture_sets for l in learners for s in seeds]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def run_experiment(shared: Dict, spec: Dict) -> Dict:
    """One run (a task of run_tasks): spec = Run fields; shared = {'folder': results root, 'launch_args': [...]}.
    Returns {'run': spec, 'name', 'folder', 'host', 'process' (of the worker), 'ros_master_port', 'wall_s',
    'report': summary.json's content or None, 'error': why there is no report, or None}."""
    run = Run(**spec)
    folder = os.path.abspath(shared['folder'])   # roslaunch runs the monitor in ROS_HOME: never a relative path
    os.makedirs(folder, exist_ok=True)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f'http://127.0.0.1:{port}')
    state = os.path.join(folder, f'state-{run.name}.json')
    t0 = time.time()
    error = None
    log_path = os.path.join(folder, f'{run.name}.roslaunch.log')   # why a run gave no report
    with open(log_path, 'w') as log:
        try:
            subprocess.run(['roslaunch', '-p', str(port), 'gesture_learning', 'experiment.launch',
                            f'gesture_set:={run.gesture_set}', f'learner:={run.learner}', f'seed:={run.seed}',
                            f'interactions:={run.interactions}', 'real_time_factor:=0', f'results_dir:={folder}',
                            f'run:={run.name}', f'state_file:={state}', *shared.get('launch_args', [])],
                           env=env, stdout=log, stderr=subprocess.STDOUT,
                           timeout=TIMEOUT_PER_INTERACTION_S * run.interactions + 120)
        except subprocess.TimeoutExpired:
            error = f'stopped after {time.time() - t0:.0f} s (wall)'
    report = None
    try:
        with open(os.path.join(folder, run.name, 'summary.json')) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        with open(log_path, errors='replace') as f:
            tail = ''.join(f.readlines()[-15:])
        error = f'{error or "no report"} ({e}); the end of {log_path}:\n{tail}'
    return {'run': dataclasses.asdict(run), 'name': run.name, 'folder': os.path.join(folder, run.name), 'log': log_path,
            'host': socket.gethostname(), 'process': os.getpid(), 'ros_master_port': port,
            'wall_s': time.time() - t0, 'report': report, 'error': error}


def sweep(runs: Sequence[Run], folder: str, workers: int = 1, scheduler: Optional[str] = None,
          launch_args: Sequence[str] = (), progress: bool = True) -> List[Dict]:
    """run_experiment for every run, in the order given, whichever finishes first."""
    return run_tasks(run_experiment, {'folder': os.path.abspath(folder), 'launch_args': list(launch_args)},
                     [dataclasses.asdict(r) for r in runs], workers=workers, scheduler=scheduler, progress=progress,
                     desc='experiments')


def learnt_within(result: Dict, within: int) -> bool:
    """Whether the run learnt the whole mapping within `within` interactions and kept it to the end."""
    first = ((result.get('report') or {}).get('summary') or {}).get('first_stable_full_mapping')
    return first is not None and first <= within


def table(results: Sequence[Dict], within: int) -> str:
    """Markdown: per gesture set and learner, seeds learnt within `within`, and the median first interaction."""
    groups: Dict = {}
    for r in results:
        groups.setdefault((r['run']['gesture_set'], r['run']['learner']), []).append(r)
    lines = [f'| gesture set | learner | learnt within {within} | first stable full mapping (per seed) |',
             '|---|---|---|---|']
    for (g, l), rs in groups.items():
        firsts = [((r.get('report') or {}).get('summary') or {}).get('first_stable_full_mapping') for r in rs]
        ok = sum(learnt_within(r, within) for r in rs)
        lines.append(f'| {g} | {l} | {ok}/{len(rs)} | {", ".join("never" if f is None else str(f) for f in firsts)} |')
    return '\n'.join(lines) + '\n'


USAGE = """sweep: closed-loop experiments over gesture sets x learners x seeds, each with its own ROS master and results
folder, on local processes or a Dask cluster.

  sweep --gesture-sets two,five --learners bayes,thompson --seeds 1-10 --interactions 40 --out DIR
        [--within N] [--workers N | --scheduler ADDRESS]

Writes DIR/sweep.json (every run's report) and DIR/sweep.md (learnt within N per gesture set and learner); exits 1
when a run gave no report. Start a cluster as usual: `dask-scheduler` on one machine, `dask-worker ADDRESS` on each
(with the package's workspace sourced), then pass --scheduler ADDRESS."""


def _seeds(text):
    """'1-10' or '1,3,5' or '7'."""
    out = []
    for part in text.split(','):
        lo, sep, hi = part.partition('-')
        try:
            out.extend(range(int(lo), int(hi) + 1) if sep else [int(lo)])
        except ValueError:
            raise argparse.ArgumentTypeError(f'--seeds wants e.g. 1-10 or 1,3,5, got {text!r}') from None
    if not out:
        raise argparse.ArgumentTypeError(f'--seeds {text!r} names no seed')
    return out


def _names(known, what):
    def parse(text):
        values = [v for v in text.split(',') if v]
        unknown = [v for v in values if v not in known]
        if unknown or not values:
            raise argparse.ArgumentTypeError(f'unknown {what} {unknown or text!r}; known: {", ".join(sorted(known))}')
        return values
    return parse


def main(argv=None):
    """The `sweep` tool (scripts/sweep)."""
    from gesture_learning import gesture_sets
    from gesture_learning.learning.learners import LEARNERS
    from gesture_learning.learning.settings import LEARNING
    ap = argparse.ArgumentParser(description=USAGE, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--gesture-sets', type=_names(gesture_sets.names(), 'gesture set'), default=['two'])
    ap.add_argument('--learners', type=_names(LEARNERS, 'learner'), default=[LEARNING.default('learner.kind')],
                    help='learner kinds (default: the declared learner.kind)')
    ap.add_argument('--seeds', type=_seeds, default=list(range(1, 11)), help='e.g. 1-10 (default) or 1,3,5')
    ap.add_argument('--interactions', type=int, default=14)
    ap.add_argument('--within', type=int, default=10, help='learnt (and kept) within this many interactions')
    ap.add_argument('--out', required=True, help='results folder (each run in a subfolder)')
    where = ap.add_mutually_exclusive_group()
    where.add_argument('--workers', type=int, default=1, help='runs at once on this machine (each loop uses a core)')
    where.add_argument('--scheduler', default=None, help='address of a dask-scheduler: every run is a Dask task')
    a = ap.parse_args(argv)
    try:
        runs = plan(a.gesture_sets, a.learners, a.seeds, a.interactions)
    except ValueError as e:
        ap.error(str(e))
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    print(f'[sweep] {len(runs)} runs into {out}' + (f' on {a.scheduler}' if a.scheduler else f', {a.workers} at once'),
          flush=True)
    results = sweep(runs, out, workers=a.workers, scheduler=a.scheduler)
    with open(os.path.join(out, 'sweep.json'), 'w') as f:
        json.dump({'within': a.within, 'runs': results}, f, indent=1)
    md = table(results, a.within)
    with open(os.path.join(out, 'sweep.md'), 'w') as f:
        f.write(md)
    print(md, end='')
    failed = [r for r in results if r['report'] is None]
    for r in failed:
        print(f'[sweep] {r["name"]} on {r["host"]}: {r["error"]}', file=sys.stderr)
    return 1 if failed else 0
