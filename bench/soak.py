#!/usr/bin/python3
"""Soak benchmark (issue #20, point 5): one long closed-loop experiment (default: two gestures, 500 interactions,
real_time_factor:=0) while the memory (VmRSS) and the open file descriptors of every process of the launch are
sampled after each interaction. Per process: the RSS growth in MB per 100 interactions (Theil-Sen slope over the
samples after the warm-up) and the fd growth. Merges soak.* into bench/results.json, writes the per-process
details to bench/soak_processes.json, and the samples (CSV) and a picture of RSS and fds over the interactions
into the run's folder (--out).

Target: <= 2 MB per 100 interactions for every process, no fd growth, no problem reported by the experiment
monitor, and the mapping learnt and kept to the end."""
import argparse
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from ros_launch import free_port  # noqa: E402
from results_file import RESULTS, merge, metric  # noqa: E402
from gesture_learning import gesture_sets  # noqa: E402

DETAILS = os.path.join(HERE, 'soak_processes.json')
TARGET_MB_PER_100 = 2.0
# The experiment monitor prints one line per finished interaction, "[ 12] shown hit ...": the soak follows the
# run through roslaunch's output instead of joining the ROS graph, so that it adds no node (and no memory) to
# the very graph it measures.
INTERACTION_LINE = re.compile(r'^\[\s*(\d+)\] shown ')
PROGRESS_S = 30.0
# No new interaction for this long (wall) means the run hangs beyond what the monitor itself catches (it aborts
# on 30 s of stalled perception and 120 s simulated without an interaction): the soak stops it.
HANG_S = 600.0


# --- /proc readers. psutil would do the same, but it is not among the package's dependencies (package.xml,
# install_deps.sh), so a fresh machine set up by `make setup` need not have it; /proc is all Linux needs.

def _children_map():
    """pid -> list of child pids, over every process of the machine."""
    children = {}
    for entry in os.listdir('/proc'):
        if not entry.isdigit():
            continue
        try:
            with open(f'/proc/{entry}/stat') as f:
                stat = f.read()
        except OSError:
            continue  # it ended meanwhile
        # the command name (field 2) may hold spaces and ')': the fields after the last ')' are safe to split
        ppid = int(stat.rsplit(')', 1)[1].split()[1])
        children.setdefault(ppid, []).append(int(entry))
    return children


def descendants(root):
    """root and every process below it (children of children too)."""
    children, out, todo = _children_map(), [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo.extend(children.get(pid, []))
    return out


def process_name(pid):
    """The ROS name of a process of the launch (namespace/name from its __name:= argument and ROS_NAMESPACE),
    'rosmaster' or 'roslaunch'; None when it is gone. Two nodes may share a name in different namespaces
    (learner/recognition, demonstrator/recognition), hence the namespace."""
    try:
        with open(f'/proc/{pid}/cmdline', 'rb') as f:
            argv = [a.decode(errors='replace') for a in f.read().split(b'\0') if a]
        with open(f'/proc/{pid}/environ', 'rb') as f:
            env = dict(kv.decode(errors='replace').split('=', 1) for kv in f.read().split(b'\0') if b'=' in kv)
    except OSError:
        return None
    name = next((a.split(':=', 1)[1] for a in argv if a.startswith('__name:=')), None)
    if name is None:
        tools = [os.path.basename(a) for a in argv[:2]]
        name = next((t for t in ('rosmaster', 'roslaunch') if t in tools), os.path.basename(argv[0]) if argv else '?')
    ns = env.get('ROS_NAMESPACE', '').strip('/')
    return f'{ns}/{name}' if ns else name


def rss_and_fds(pid):
    """(VmRSS in MB, number of open file descriptors), or None when the process is gone."""
    try:
        with open(f'/proc/{pid}/status') as f:
            rss_kb = next((int(line.split()[1]) for line in f if line.startswith('VmRSS:')), None)
        fds = len(os.listdir(f'/proc/{pid}/fd'))
    except OSError:
        return None
    if rss_kb is None:
        return None  # a zombie: no memory any more
    return rss_kb / 1024.0, fds


# --- the fit

def theil_sen(x, y):
    """Theil-Sen slope (median of the pairwise slopes) and the least-squares slope of y over x.
    Theil-Sen is the headline: a process's RSS moves in steps (malloc arenas, a vector doubling its capacity, a
    burst of messages in a queue) that a least-squares line follows as if they were growth when they fall near
    one end; the median of pairwise slopes is not pulled by a minority of such points. The other side of that: a
    few steps early in the fitted span and flat after them read as ~0 to Theil-Sen (most pairs lie on the flat
    part), so least squares is kept beside it and the target is checked on the larger of the two."""
    from scipy.stats import theilslopes  # python3-scipy is a dependency of the package (package.xml)
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 2 or np.ptp(x) == 0:
        return float('nan'), float('nan')
    return float(theilslopes(y, x).slope), float(np.polyfit(x, y, 1)[0])


def fit(samples, warmup):
    """Per process: slopes after the warm-up and the figures around them. `samples`: dicts of one sampling each.
    A process that restarted (new pid under the same name, e.g. the respawned learner) is fitted on the samples of
    its last pid: its memory starts from scratch there."""
    per = {}
    for s in samples:
        per.setdefault(s['process'], []).append(s)
    out = {}
    for name, rows in sorted(per.items()):
        pids = list(dict.fromkeys(r['pid'] for r in rows))
        last = [r for r in rows if r['pid'] == pids[-1]]
        # The first `warmup` interactions are left out: caches, allocator pools, ROS connections and queues fill
        # there (the first gestures of each kind, the first images through each publisher), and that one-off growth
        # is not what a soak looks for.
        kept = [r for r in last if r['interaction'] > warmup]
        x = [r['interaction'] for r in kept]
        rss_ts, rss_ls = theil_sen(x, [r['rss_mb'] for r in kept])
        fd_ts, fd_ls = theil_sen(x, [r['fds'] for r in kept])
        out[name] = {
            'rss_growth_mb_per_100': round(100 * rss_ts, 3) if np.isfinite(rss_ts) else None,
            'rss_growth_mb_per_100_least_squares': round(100 * rss_ls, 3) if np.isfinite(rss_ls) else None,
            'fd_growth_per_100': round(100 * fd_ts, 3) if np.isfinite(fd_ts) else None,
            'fd_growth_per_100_least_squares': round(100 * fd_ls, 3) if np.isfinite(fd_ls) else None,
            'rss_mb_first': round(rows[0]['rss_mb'], 1),
            'rss_mb_after_warmup': round(kept[0]['rss_mb'], 2) if kept else None,
            'rss_mb_change_after_warmup': round(kept[-1]['rss_mb'] - kept[0]['rss_mb'], 2) if kept else None,
            'rss_mb_last': round(rows[-1]['rss_mb'], 1), 'rss_mb_max': round(max(r['rss_mb'] for r in rows), 1),
            'fds_first': rows[0]['fds'], 'fds_after_warmup': kept[0]['fds'] if kept else None,
            'fds_last': rows[-1]['fds'], 'fds_max': max(r['fds'] for r in rows),
            'samples': len(rows), 'samples_fitted': len(kept),
            'fitted_interactions': [x[0], x[-1]] if x else None, 'pids': pids,
        }
    return out


def draw(samples, details, warmup, path):
    """RSS and fds over the interactions, one line per process (the picture of the soak's folder): the RSS itself,
    its change since the end of the warm-up (the growth the slope measures, which the absolute scale hides), and
    the open fds."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, (top, middle, bottom) = plt.subplots(3, 1, figsize=(9, 9), sharex=True,
                                              gridspec_kw={'height_ratios': [2, 2, 1]})
    # biggest first, so the legend reads like the table; tab20, since a launch has more than tab10's 10 processes
    colours = plt.get_cmap('tab20').colors
    for k, name in enumerate(sorted(details, key=lambda n: -details[n]['rss_mb_max'])):
        rows = [s for s in samples if s['process'] == name]
        x = [r['interaction'] for r in rows]
        slope = details[name]['rss_growth_mb_per_100']
        label = f'{name} ({"n/a" if slope is None else format(slope, "+.2f")} MB/100)'
        line, = top.plot(x, [r['rss_mb'] for r in rows], '-', lw=1.2, label=label, color=colours[k % len(colours)])
        base = details[name]['rss_mb_after_warmup']
        if base is not None:
            middle.plot(x, [r['rss_mb'] - base for r in rows], '-', lw=1.2, color=line.get_color())
        bottom.plot(x, [r['fds'] for r in rows], '-', lw=1.2, color=line.get_color())
    for ax in (top, middle, bottom):
        ax.axvspan(0, warmup, color='0.9', zorder=0)
        ax.grid(alpha=0.3)
    top.set_yscale('log')  # the nodelet manager holds hundreds of MB, a loader a few: one scale for both
    top.set_ylabel('VmRSS (MB, log scale)')
    top.set_title(f'soak: every process of experiment.launch (grey: warm-up, first {warmup} interactions, not fitted)',
                  fontsize=9)
    top.legend(fontsize=7, loc='center left', bbox_to_anchor=(1.01, 0.5))
    middle.set_ylabel(f'VmRSS change since\ninteraction {warmup + 1} (MB)')
    bottom.set_ylabel('open fds')
    bottom.set_xlabel('interaction')
    fig.tight_layout()
    fig.savefig(path, dpi=100, bbox_inches='tight')
    plt.close(fig)


def load_average():
    with open('/proc/loadavg') as f:
        return ' '.join(f.read().split()[:3])


def busiest_processes(n=8):
    """The processes of the machine using >= 1 % CPU right now, busiest first, to say what else ran beside the
    soak. top's second iteration (-n2): its first one has no interval to measure %CPU over."""
    try:
        out = subprocess.run(['top', '-bn2', '-d1', '-o', '%CPU', '-w', '160'], capture_output=True, text=True,
                             timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired) as e:
        return [f'top failed: {e}']
    lines = out.splitlines()
    starts = [i for i, l in enumerate(lines) if l.startswith('top -')]
    lines = lines[starts[-1]:] if starts else lines
    head = next((i for i, l in enumerate(lines) if l.lstrip().startswith('PID')), None)
    if head is None:
        return lines[:1]
    busy = []
    for l in lines[head + 1:]:
        fields = l.split()
        try:
            if len(fields) > 8 and float(fields[8]) >= 1.0:
                busy.append(l.rstrip())
        except ValueError:
            continue
    return [lines[0].strip(), lines[head].rstrip(), *busy[:n]]


def sample_all(root, interaction, t0, samples):
    for pid in descendants(root):
        name, m = process_name(pid), rss_and_fds(pid)
        if name is None or m is None:
            continue  # ended between the listing and the reading
        samples.append({'interaction': interaction, 'wall_s': round(time.time() - t0, 1), 'process': name,
                        'pid': pid, 'rss_mb': round(m[0], 3), 'fds': m[1]})


def soak(a, folder, name):
    """Runs the experiment and samples it; returns (samples, wall_s, interactions seen, how it ended)."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f'http://127.0.0.1:{port}')
    state = os.path.join(folder, f'state-{name}.json')
    if os.path.exists(state):
        os.remove(state)  # the learner resumes from its state file: a soak starts from an empty table
    log_path = os.path.join(folder, f'{name}.log')
    cmd = ['roslaunch', '-p', str(port), 'gesture_learning', 'experiment.launch', f'gesture_set:={a.gesture_set}',
           f'seed:={a.seed}', f'interactions:={a.interactions}', 'real_time_factor:=0', f'results_dir:={folder}',
           f'run:={name}', f'state_file:={state}']
    samples, seen, last_sampled, partial = [], 0, 0, ''
    t0 = last_progress = last_new = time.time()
    ended = 'finished'
    with open(log_path, 'w') as log, open(log_path) as follow:
        # own session: at the end (or on Ctrl-C) the whole launch is stopped through its process group
        proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        print(f'[soak] roslaunch pid {proc.pid}, port {port}, log {log_path}', flush=True)
        try:
            while True:
                running = proc.poll() is None
                partial += follow.read()
                *lines, partial = partial.split('\n')  # a line roslaunch is still writing waits for its end
                for line in lines:
                    m = INTERACTION_LINE.match(line)
                    if m:
                        seen = max(seen, int(m.group(1)))
                        last_new = time.time()
                # Not after the last interaction: the monitor then draws its report (matplotlib) and the launch
                # shuts down, so that sample would measure the ending, not the soak.
                if running and seen - last_sampled >= a.every and seen < a.interactions:
                    sample_all(proc.pid, seen, t0, samples)
                    last_sampled = seen
                now = time.time()
                if now - last_progress >= PROGRESS_S or not running:
                    last_progress = now
                    latest = [s for s in samples if s['interaction'] == last_sampled]
                    big = max(latest, key=lambda s: s['rss_mb'], default=None)
                    print(f'[soak] {seen}/{a.interactions} interactions, {now - t0:.0f} s wall, '
                          + (f'biggest {big["process"]} {big["rss_mb"]:.1f} MB, all {len(latest)} processes '
                             f'{sum(s["rss_mb"] for s in latest):.0f} MB, {sum(s["fds"] for s in latest)} fds'
                             if big else 'no sample yet') + f', load {load_average()}', flush=True)
                if not running:
                    break
                if now - last_new > HANG_S:
                    ended = f'stopped by the soak: no interaction for {HANG_S:.0f} s of wall time'
                    print(f'[soak] {ended}', flush=True)
                    break
                time.sleep(0.5)
        except KeyboardInterrupt:
            ended = 'interrupted (Ctrl-C)'
            raise
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGINT)  # roslaunch's own clean shutdown first
                try:
                    proc.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
    return samples, time.time() - t0, seen, ended


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--gesture-set', default='two', choices=gesture_sets.names(),
                    help='gesture set (config/gesture_sets/<name>.yaml, models/<name>/)')
    ap.add_argument('--seed', type=int, default=1, help='simulator seed (it seeds every random choice of the run)')
    ap.add_argument('--interactions', type=int, default=500, help='interactions of the run (default 500)')
    ap.add_argument('--warmup', type=int, default=50, help='first interactions left out of the fit (default 50)')
    ap.add_argument('--every', type=int, default=1, help='sample every N interactions (default 1)')
    ap.add_argument('--out', default=None,
                    help='existing folder to keep the run in (log, report, samples, picture); default: a temporary folder')
    ap.add_argument('--no-write', action='store_true', help='do not touch bench/results.json or bench/soak_processes.json')
    a = ap.parse_args()
    if a.interactions <= 0:
        ap.error(f'--interactions must be > 0 (got {a.interactions})')
    if a.warmup < 0:
        ap.error(f'--warmup must be >= 0 (got {a.warmup})')
    if a.every <= 0:
        ap.error(f'--every must be > 0 (got {a.every})')
    # a slope needs samples after the warm-up: at least 10 of them
    if a.interactions < a.warmup + 10 * a.every:
        ap.error(f'--interactions {a.interactions} leaves fewer than 10 samples after the warm-up of {a.warmup} '
                 f'(sampling every {a.every}): give at least {a.warmup + 10 * a.every}')
    for path in (os.path.join(ROOT, 'config', 'gesture_sets', f'{a.gesture_set}.yaml'),
                 os.path.join(ROOT, 'models', a.gesture_set),
                 os.path.join(ROOT, 'models', f'{a.gesture_set}_reactions')):
        if not os.path.exists(path):
            ap.error(f'gesture set {a.gesture_set!r}: {path} does not exist')
    if a.out is not None and not os.path.isdir(a.out):
        ap.error(f'--out {a.out}: no such folder (create it first)')
    if shutil.which('roslaunch') is None:
        ap.error('roslaunch is not on PATH: run `source scripts/setup/env.sh` first (after `make build`)')
    # absolute: roslaunch runs the monitor in ROS_HOME, where a relative folder would end up
    folder = os.path.abspath(a.out) if a.out else tempfile.mkdtemp(prefix='gl_bench_soak_')
    name = f'soak-{a.gesture_set}-seed{a.seed}'
    started = {'at': time.strftime('%Y-%m-%dT%H:%M:%S'), 'load': load_average(), 'top': busiest_processes()}
    print(f'[soak] {a.gesture_set}, seed {a.seed}, {a.interactions} interactions, warm-up {a.warmup}, in {folder}; '
          f'load average at start {started["load"]} on {os.cpu_count()} cores', flush=True)
    for line in started['top']:
        print(f'[soak]   {line}', flush=True)
    try:
        samples, wall_s, seen, ended = soak(a, folder, name)
    except KeyboardInterrupt:
        print('[soak] interrupted: nothing written', file=sys.stderr)
        return 130
    finished = {'at': time.strftime('%Y-%m-%dT%H:%M:%S'), 'load': load_average(), 'top': busiest_processes()}
    print(f'[soak] ended ({ended}) after {wall_s:.0f} s wall ({wall_s / 60:.1f} min), {seen} interactions seen; '
          f'load average {finished["load"]}', flush=True)
    for line in finished['top']:
        print(f'[soak]   {line}', flush=True)

    with open(os.path.join(folder, f'{name}_samples.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=['interaction', 'wall_s', 'process', 'pid', 'rss_mb', 'fds'])
        w.writeheader()
        w.writerows(samples)
    try:
        with open(os.path.join(folder, name, 'summary.json')) as f:
            data = json.load(f)
        summary = data['summary']
        problems = list(data.get('health', {}).get('problems', []))
    except (OSError, ValueError, KeyError) as e:
        summary, problems = {}, [f'no report: {e}']
    if ended != 'finished':
        problems.append(ended)
    learnt_from = summary.get('first_stable_full_mapping')
    interactions = int(summary.get('interactions', seen))
    details = fit(samples, a.warmup)
    fitted = {n: d for n, d in details.items() if d['samples_fitted'] >= 10}
    if not fitted:
        print(f'[soak] no process has 10 samples after the warm-up ({seen} interactions seen): nothing to fit; '
              f'see {os.path.join(folder, name + ".log")}', file=sys.stderr)
        return 1

    print(f'[soak] per process, after interaction {a.warmup} (Theil-Sen; least squares in brackets):')
    print(f'[soak] {"process":<28} {"RSS MB first/last/max":>22} {"MB/100":>16} {"fds first/last":>15} {"fds/100":>8}')
    for n, d in sorted(details.items(), key=lambda kv: -kv[1]['rss_mb_max']):
        slope = 'n/a' if d['rss_growth_mb_per_100'] is None else \
            f'{d["rss_growth_mb_per_100"]:+.2f} ({d["rss_growth_mb_per_100_least_squares"]:+.2f})'
        fd = 'n/a' if d['fd_growth_per_100'] is None else f'{d["fd_growth_per_100"]:+.2f}'
        restarts = f'  (restarted: pids {d["pids"]})' if len(d['pids']) > 1 else ''
        print(f'[soak] {n:<28} {d["rss_mb_first"]:>7.1f}/{d["rss_mb_last"]:>6.1f}/{d["rss_mb_max"]:>6.1f} '
              f'{slope:>16} {d["fds_first"]:>7}/{d["fds_last"]:<7} {fd:>8}{restarts}')
    worst_rss = max(fitted, key=lambda n: fitted[n]['rss_growth_mb_per_100'])
    worst_ls = max(fitted, key=lambda n: fitted[n]['rss_growth_mb_per_100_least_squares'])
    worst_fd = max(fitted, key=lambda n: fitted[n]['fd_growth_per_100'])
    rss_value, fd_value = fitted[worst_rss]['rss_growth_mb_per_100'], fitted[worst_fd]['fd_growth_per_100']
    ls_value = fitted[worst_ls]['rss_growth_mb_per_100_least_squares']
    fd_process = worst_fd if fd_value > 0 else None  # no process gained fds: naming one would mislead
    over = [n for n, d in fitted.items()
            if max(d['rss_growth_mb_per_100'], d['rss_growth_mb_per_100_least_squares']) > TARGET_MB_PER_100]
    kept = learnt_from is not None
    print(f'[soak] worst RSS growth: {worst_rss} {rss_value:+.2f} MB per 100 interactions '
          f'(least squares: {worst_ls} {ls_value:+.2f}; target <= {TARGET_MB_PER_100} by both fits: '
          f'{"met" if not over else "NOT met by " + ", ".join(over)})')
    print(f'[soak] worst fd growth: ' + (f'{worst_fd} {fd_value:+.2f} per 100 interactions' if fd_process else
                                          f'none (no process gained fds; largest slope {fd_value:+.2f})'))
    print(f'[soak] {interactions} interactions; mapping learnt from {learnt_from or "never"}'
          f'{" and kept to the end" if kept else ", not kept to the end"}; problems: '
          f'{"; ".join(problems) if problems else "none"}')

    picture = os.path.join(folder, f'{name}_rss.png')
    draw(samples, details, a.warmup, picture)
    run = {'gesture_set': a.gesture_set, 'seed': a.seed, 'interactions_planned': a.interactions, 'warmup': a.warmup,
           'every': a.every, 'wall_s': round(wall_s), 'ended': ended, 'folder': folder, 'picture': picture,
           'started': started, 'finished': finished,
           'fit': 'Theil-Sen slope of VmRSS (MB) and open fds over the interaction index, samples after the warm-up, '
                  'last pid of each process'}
    with open(os.path.join(folder, f'{name}_processes.json'), 'w') as f:
        json.dump({'run': run, 'processes': details}, f, indent=2)
    print(f'[soak] samples, per-process details and picture in {folder}', flush=True)
    if a.no_write:
        return 0
    with open(DETAILS, 'w') as f:
        json.dump({'run': run, 'processes': details}, f, indent=2)
        f.write('\n')
    where = f'{a.gesture_set} gestures, seed {a.seed}, {interactions} interactions, warm-up {a.warmup}, ' \
            f'{wall_s / 60:.0f} min wall, load average {started["load"]} at start and {finished["load"]} at the end'
    merge({
        'soak.rss_growth_mb_per_100': metric(
            rss_value, 'MB per 100 interactions (Theil-Sen, worst process)',
            f'target <= {TARGET_MB_PER_100} for every process (by Theil-Sen and by least squares)', process=worst_rss,
            least_squares_worst={'process': worst_ls, 'value': ls_value}, target_met=not over, run=where,
            per_process={n: d['rss_growth_mb_per_100'] for n, d in details.items()},
            details=os.path.relpath(DETAILS, HERE)),
        'soak.fd_growth_per_100': metric(
            fd_value, 'open fds per 100 interactions (Theil-Sen, worst process)', 'target 0 (no fd leak)',
            process=fd_process, run=where, per_process={n: d['fd_growth_per_100'] for n, d in details.items()}),
        'soak.interactions': metric(interactions, 'interactions in the report', f'planned {a.interactions}',
                                    wall_s=round(wall_s), run=where),
        'soak.problems': metric(problems, "the experiment monitor's health problems of the run", 'target: none',
                                run=where),
        'soak.mapping_kept': metric(kept, 'mapping learnt and kept to the end of the run', 'target: true',
                                    first_stable_full_mapping=learnt_from, run=where),
    })
    print(f'[soak] merged soak.* into {RESULTS}; per-process details in {DETAILS}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
