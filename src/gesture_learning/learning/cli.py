"""emulate_learning: command line of the emulator (one configuration) and of the full report (every experiment
of docs/LEARNING.md with its figures)."""
import argparse
import json
import os
import sys
import time

import numpy as np
from tqdm import tqdm

from .emulator import EmulationConfig, emulate, summarise
from .learners import LEARNERS, PRESETS
from gesture_learning import yaml_text

THESIS_ACCURACIES = [1.0, 0.8, 0.6, 0.4, 0.2]
SWEEP_ACCURACIES = [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2]
SWEEP_LEARNERS = ['confidence_table', 'thompson', 'elimination', 'bayes_independent', 'bayes_thompson', 'bayes',
                  'switching_bayes']
TARGETS = [  # (K, accuracy, minimum rows_correct_mean of the best learner), from issue #7
    (5, 0.6, 0.95), (5, 0.5, 0.85), (2, 0.7, 0.95)]


def _param(text):
    if '=' not in text:
        raise argparse.ArgumentTypeError(f'--param wants key=value, got {text!r}')
    k, v = text.split('=', 1)
    return k, yaml_text.load(v)


def parse_args(argv):
    ap = argparse.ArgumentParser(prog='emulate_learning', description=__doc__)
    ap.add_argument('--gestures', type=int, default=5, help='K gestures = K reactions (default 5)')
    ap.add_argument('--accuracy', type=float, default=0.8, help='recognition accuracy P, 0..1 (default 0.8)')
    ap.add_argument('--iterations', type=int, default=500, help='interactions per run (default 500)')
    ap.add_argument('--learner', default='confidence_table',
                    help=f'learner kind or preset: {", ".join(sorted(set(LEARNERS) | set(PRESETS)))}')
    ap.add_argument('--param', type=_param, action='append', default=[], metavar='KEY=VALUE',
                    help='learner parameter (YAML value), repeatable, e.g. --param c=0.5')
    ap.add_argument('--config', help='take the learner parameters from this learning YAML (learner.<kind>)')
    ap.add_argument('--seeds', type=int, default=200, help='independent runs (default 200)')
    ap.add_argument('--seed', type=int, default=0, help='base seed of the batch (default 0)')
    ap.add_argument('--noise', default='thesis', choices=['thesis', 'soft', 'pairwise', 'original'],
                    help='thesis = Algorithm 1; soft = probabilistic recogniser; pairwise = each gesture confused '
                    'with one other; original = the original code')
    ap.add_argument('--reaction-accuracy', type=float, help='demonstrator perceives the reaction (default = P)')
    ap.add_argument('--feedback-error', type=float, default=0.0, help='P(light misread) (default 0)')
    ap.add_argument('--drift-at', type=int, help='the demonstrator changes its mapping after this interaction')
    ap.add_argument('--json', help='write the metrics here')
    ap.add_argument('--plot', help='PNG of the first run\'s values over the interactions')
    ap.add_argument('--report', metavar='DIR', help='run every experiment of docs/LEARNING.md; results JSON here')
    ap.add_argument('--images', default=None, help='with --report: figures directory (default DIR)')
    return ap.parse_args(argv)


def run_one(a):
    params = {}
    if a.config:
        from .session import load_config
        kind = PRESETS[a.learner][0] if a.learner in PRESETS else a.learner
        params.update(load_config(a.config)['learner'].get(kind, {}) or {})
    params.update(dict(a.param))
    cfg = EmulationConfig(gestures=a.gestures, accuracy=a.accuracy, iterations=a.iterations, seeds=a.seeds,
                          seed=a.seed, noise=a.noise, reaction_accuracy=a.reaction_accuracy,
                          feedback_error=a.feedback_error, drift_at=a.drift_at, trace=bool(a.plot))
    res = emulate(cfg, a.learner, params)
    out = summarise(res)
    out['learner_params'] = params
    print(json.dumps({k: v for k, v in out.items() if k != 'rows_correct_curve_every_50'}, indent=1))
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(out, f, indent=1)
    if a.plot:
        from .figures import confidence_traces
        confidence_traces([(a.learner, f'P = {a.accuracy}', res.trace, res.mapping[0])],
                          f'K = {a.gestures}, {a.noise} noise, seed {a.seed}', a.plot)
    return 0


DRIFT_LEARNERS = ['confidence_table', 'thompson', 'discounted_thompson', 'elimination', 'bayes',
                  'discounted_bayes', 'switching_bayes']


def report_runs():
    """How many emulations report() makes, section by section, for its progress bar (test_learners checks that
    the bar ends exactly full, so this cannot drift from report()'s body unnoticed)."""
    return (2 * len(THESIS_ACCURACIES) * 2                     # 1. thesis figures, two noises
            + 2 * len(SWEEP_ACCURACIES) * (len(SWEEP_LEARNERS) + 1)  # 2. sweep + original-code table
            + 4                                                 # 3. other base seeds
            + len(SWEEP_LEARNERS)                               # 4. learning curves
            + 3 * len(DRIFT_LEARNERS)                           # 5. drift
            + 4 * 4 + 3 * 4 + 3 * 4 + 6 + 2 * 4)                # 6-9


def report(out_dir, images, seeds=200, iterations=500, seed=0, progress=True):
    """Every experiment of docs/LEARNING.md: returns and writes learning_results.json, draws the figures. A
    progress bar on stderr counts the emulations (minutes at the default 200 seeds)."""
    from . import figures
    bar = tqdm(total=report_runs(), desc='emulate_learning --report', unit='run', disable=not progress,
               file=sys.stderr)

    def emulate_counted(cfg, learner, params=None):
        res = emulate(cfg, learner, params)
        bar.update(1)
        return res
    os.makedirs(out_dir, exist_ok=True)
    os.makedirs(images, exist_ok=True)
    t0 = time.perf_counter()
    out = {'seeds': seeds, 'iterations': iterations, 'seed': seed}

    def run(K, P, learner, params=None, **kw):
        cfg = EmulationConfig(gestures=K, accuracy=P, iterations=kw.pop('iterations', iterations), seeds=seeds,
                              seed=seed, **kw)
        res = emulate_counted(cfg, learner, params)
        s = summarise(res)
        s['learner'] = learner
        return res, s

    # 1. the thesis' figures 27-28: one run of the table per accuracy, Algorithm 1 beside the original code
    for K, fig in ((2, 27), (5, 28)):
        panels = []
        for P in THESIS_ACCURACIES:
            for noise, col in (('thesis', 'Algorithm 1 noise'), ('original', 'original code')):
                cfg = EmulationConfig(gestures=K, accuracy=P, iterations=iterations, seeds=1, seed=seed,
                                      noise=noise, trace=True)
                r = emulate_counted(cfg, 'confidence_table')
                panels.append((col, f'{int(P * 100)} %', r.trace, r.mapping[0]))
        figures.confidence_traces(panels, f'Confidence table, {K} gestures x {K} reactions (thesis Fig. {fig}): '
                                  'right mappings green, wrong red',
                                  os.path.join(images, f'learning_fig{fig}_k{K}.png'))

    # 2. accuracy sweep: every learner, thesis noise; plus the table under the original code's noise
    sweep = []
    for K in (2, 5):
        for P in SWEEP_ACCURACIES:
            for learner in SWEEP_LEARNERS:
                sweep.append(run(K, P, learner)[1])
            s = run(K, P, 'confidence_table', noise='original')[1]
            s['learner'] = 'confidence_table (original code)'
            sweep.append(s)
    out['sweep'] = sweep
    for K in (2, 5):
        table = {}
        for s in sweep:
            if s['gestures'] == K:
                table.setdefault(s['learner'], []).append((s['accuracy'], s['rows_correct_mean']))
        figures.accuracy_sweep(table, f'{K} gestures x {K} reactions, {seeds} seeds, {iterations} interactions',
                               os.path.join(images, f'learning_sweep_k{K}.png'))

    # 3. the targets, from the sweep (same seeds for every learner)
    def find(K, P, learner):
        return next(s for s in sweep
                    if s['gestures'] == K and abs(s['accuracy'] - P) < 1e-9 and s['learner'] == learner)
    targets = []
    for K, P, need in TARGETS:  # measured on the default learner (bayes); the others alongside
        s = find(K, P, 'bayes')
        se = s['rows_correct_std'] / np.sqrt(s['seeds'])
        targets.append({'gestures': K, 'accuracy': P, 'metric': 'rows_correct_mean', 'target': need,
                        'learner': 'bayes', 'value': s['rows_correct_mean'], 'standard_error': se,
                        'met': s['rows_correct_mean'] >= need,
                        'others': {L: find(K, P, L)['rows_correct_mean'] for L in SWEEP_LEARNERS}})
    el, by = find(5, 1.0, 'elimination'), find(5, 1.0, 'bayes')
    ratio = by['first_full_mapping_median'] / el['first_full_mapping_median']
    targets.append({'gestures': 5, 'accuracy': 1.0, 'metric': 'first_full_mapping_median bayes / elimination',
                    'target': 1.1, 'bayes': by['first_full_mapping_median'],
                    'elimination': el['first_full_mapping_median'], 'value': ratio, 'met': ratio <= 1.1})
    # the tightest target (K = 5, P = 0.5) again on other base seeds: how much is luck of the batch
    other = [summarise(emulate_counted(EmulationConfig(gestures=5, accuracy=0.5, iterations=iterations, seeds=seeds,
                                               seed=seed + k), 'bayes'))['rows_correct_mean'] for k in range(1, 5)]
    targets[1]['other_base_seeds'] = other
    targets[1]['mean_over_base_seeds'] = float(np.mean([targets[1]['value']] + other))
    out['targets'] = targets

    # 4. learning curves at K = 5, P = 0.6
    series = [(L, run(5, 0.6, L)[0].rows_correct_curve) for L in SWEEP_LEARNERS]
    figures.curves(series, f'5 gestures, accuracy 60 %: mean fraction of rows right ({seeds} seeds)',
                   os.path.join(images, 'learning_curves_k5_p60.png'))

    # 5. concept drift: the mapping changes after half the run (every gesture expects another reaction)
    drift = []
    series = []
    for P in (0.9, 0.8, 0.7):
        for L in DRIFT_LEARNERS:
            res, s = run(5, P, L, iterations=2 * iterations, drift_at=iterations)
            drift.append(s)
            if P == 0.8:
                series.append((L, res.rows_correct_curve))
    out['drift'] = drift
    figures.curves(series, f'Concept drift: 5 gestures, accuracy 80 %, new mapping after {iterations} interactions',
                   os.path.join(images, 'learning_drift_k5_p80.png'), vline=iterations)

    # 6. noisy feedback: the learner misreads the light
    noisy = []
    for e in (0.0, 0.1, 0.2, 0.3):
        for L in ('confidence_table', 'thompson', 'bayes'):
            noisy.append(run(5, 0.8, L, feedback_error=e)[1])
        s = run(5, 0.8, 'bayes', {'feedback_error': 0.0}, feedback_error=e)[1]
        s['learner'] = 'bayes (assumes no light errors)'
        noisy.append(s)
    out['noisy_feedback'] = noisy

    # 7. a probabilistic recogniser: class probabilities instead of a hard label
    soft = []
    for P in (0.6, 0.5, 0.4):
        for L in ('confidence_table', 'thompson', 'bayes_hard_labels', 'bayes'):
            soft.append(run(5, P, L, noise='soft')[1])
    out['soft_recogniser'] = soft

    # 7b. a non-uniform confusion matrix (each gesture taken for the next one), known to the bayes learner
    pair = []
    for P in (0.6, 0.5, 0.4):
        for L in ('confidence_table', 'thompson', 'bayes_uniform_confusion', 'bayes'):
            pair.append(run(5, P, L, noise='pairwise')[1])
    out['pairwise_confusion'] = pair

    # 8. a wrong idea of the accuracy (the bayes learner's model is misspecified)
    mis = []
    for assumed in (0.4, 0.5, 0.6, 0.7, 0.8, 0.9):
        s = run(5, 0.6, 'bayes', {'accuracy': assumed, 'reaction_accuracy': assumed})[1]
        s['assumed_accuracy'] = assumed
        mis.append(s)
    out['misspecified_accuracy'] = mis

    # 9. how the Bayesian learner chooses: greedy vs exploring policies (same posterior)
    out['policies'] = [run(K, P, L)[1] for K, P in ((5, 0.6), (5, 0.5))
                       for L in ('bayes', 'bayes_thompson', 'bayes_top_two', 'bayes_ids')]

    bar.close()
    out['runs'] = bar.n
    out['seconds'] = time.perf_counter() - t0
    with open(os.path.join(out_dir, 'learning_results.json'), 'w') as f:
        json.dump(out, f, indent=1)
    with open(os.path.join(out_dir, 'learning_tables.md'), 'w') as f:
        f.write(markdown_tables(out))
    return out


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    np.seterr(invalid='ignore')
    try:
        if a.report:
            out = report(a.report, a.images or a.report, a.seeds, a.iterations, a.seed)
            for t in out['targets']:
                print(json.dumps(t))
            print(f'[emulate_learning] report in {a.report} ({out["seconds"]:.1f} s)')
            return 0
        return run_one(a)
    except ValueError as e:
        print(f'emulate_learning: {e}', file=sys.stderr)
        return 2


THESIS_SAYS = {  # thesis §7.3-7.4, read off Figs. 27-28 (qualitative: the thesis gives no numbers)
    (2, 1.0): 'learnt from the first iteration', (2, 0.8): 'learnt', (2, 0.6): 'learnt (noisy)',
    (2, 0.4): 'not learnt (signs flip)', (2, 0.2): 'not learnt (signs flip)',
    (5, 1.0): 'learnt, ~50 iterations', (5, 0.8): 'learnt', (5, 0.6): 'not learnt (wrong ones positive)',
    (5, 0.4): 'not learnt', (5, 0.2): 'not learnt'}


def markdown_tables(out):
    """The result tables of docs/LEARNING.md, from a report's results."""
    lines = []
    sweep = out['sweep']
    learners = ['confidence_table (original code)', 'confidence_table', 'thompson', 'elimination',
                'bayes_independent', 'bayes_thompson', 'bayes', 'switching_bayes']

    def cell(s):
        return f'{s["rows_correct_mean"]:.3f} / {s["full_mapping_rate"]:.2f}'
    lines.append('| K | P | thesis (Figs. 27-28) | ' + ' | '.join(learners) + ' |')
    lines.append('|---|---|---|' + '---|' * len(learners))
    for K in (2, 5):
        for P in SWEEP_ACCURACIES:
            row = {s['learner']: s for s in sweep if s['gestures'] == K and abs(s['accuracy'] - P) < 1e-9}
            lines.append(f'| {K} | {P:.1f} | {THESIS_SAYS.get((K, P), "")} | '
                         + ' | '.join(cell(row[L]) for L in learners) + ' |')
    lines.append('')
    lines.append('Learnability rules of thesis §7.4 on the confidence table (fraction of runs: rule 1 clusters '
                 'separated by >= c / rule 2 right positive and wrong negative / both):')
    lines.append('')
    lines.append('| K | P | Algorithm 1 noise | original code |')
    lines.append('|---|---|---|---|')
    for K in (2, 5):
        for P in SWEEP_ACCURACIES:
            row = {s['learner']: s for s in sweep if s['gestures'] == K and abs(s['accuracy'] - P) < 1e-9}
            a, o = row['confidence_table'], row['confidence_table (original code)']
            lines.append(f'| {K} | {P:.1f} | {a["rule1_separated_rate"]:.2f} / {a["rule2_signs_rate"]:.2f} / '
                         f'{a["learnable_rate"]:.2f} | {o["rule1_separated_rate"]:.2f} / '
                         f'{o["rule2_signs_rate"]:.2f} / {o["learnable_rate"]:.2f} |')
    lines.append('')
    lines.append('Median interaction after which the whole mapping is right and stays right (inf = not in half '
                 'the runs), and greens per interaction:')
    lines.append('')
    lines.append('| K | P | ' + ' | '.join(learners[1:]) + ' |')
    lines.append('|---|---|' + '---|' * (len(learners) - 1))
    for K in (2, 5):
        for P in (1.0, 0.8, 0.6, 0.5):
            row = {s['learner']: s for s in sweep if s['gestures'] == K and abs(s['accuracy'] - P) < 1e-9}
            f = lambda s: ('inf' if s['first_full_mapping_median'] is None  # noqa: E731
                           else f'{s["first_full_mapping_median"]:.0f}') + f' / {s["green_rate"]:.3f}'
            lines.append(f'| {K} | {P:.1f} | ' + ' | '.join(f(row[L]) for L in learners[1:]) + ' |')
    for title, key, extra in (('Concept drift (K = 5, mapping replaced after interaction %d of %d)' % (
            out['iterations'], 2 * out['iterations']), 'drift', 'recovery'),
            ('Noisy feedback (K = 5, P = 0.8)', 'noisy_feedback', 'feedback_error'),
            ('Probabilistic recogniser (K = 5, noise "soft")', 'soft_recogniser', None),
            ('Non-uniform confusion (K = 5, noise "pairwise"; bayes knows the matrix, bayes_uniform_confusion '
             'assumes uniform errors)', 'pairwise_confusion', None),
            ('Bayes learner told the wrong accuracy (K = 5, true P = 0.6)', 'misspecified_accuracy', 'assumed'),
            ('Bayes learner policies (same posterior)', 'policies', None)):
        lines += ['', f'**{title}**', '']
        if extra == 'recovery':
            lines.append('| P | learner | rows right at end | whole mapping right at end | median interactions '
                         'to recover | greens |')
            lines.append('|---|---|---|---|---|---|')
            for s in out[key]:
                rec = 'inf' if s['recovery_median'] is None else f'{s["recovery_median"]:.0f}'
                lines.append(f'| {s["accuracy"]} | {s["learner"]} | {s["rows_correct_mean"]:.3f} | '
                             f'{s["full_mapping_rate"]:.2f} | {rec} | {s["green_rate"]:.3f} |')
            continue
        lines.append('| K | P | condition | learner | rows right | whole mapping | greens |')
        lines.append('|---|---|---|---|---|---|---|')
        for s in out[key]:
            cond = {'feedback_error': f'light misread {s["feedback_error"]:.0%}',
                    'assumed': f'assumes P = {s.get("assumed_accuracy")}'}.get(extra, s['noise'])
            lines.append(f'| {s["gestures"]} | {s["accuracy"]} | {cond} | {s["learner"]} | '
                         f'{s["rows_correct_mean"]:.3f} | {s["full_mapping_rate"]:.2f} | {s["green_rate"]:.3f} |')
    lines += ['', '**Targets of issue #7**', '', '| target | measured | met |', '|---|---|---|']
    for t in out['targets']:
        if 'bayes' in t:
            lines.append(f'| K = 5, P = 1.0: bayes median to full mapping <= 1.1 x elimination | '
                         f'{t["bayes"]:.0f} vs {t["elimination"]:.0f} = {t["value"]:.2f} x | {t["met"]} |')
        else:
            more = ''
            if 'other_base_seeds' in t:
                more = (f'; base seeds +1..+4: {", ".join(f"{v:.3f}" for v in t["other_base_seeds"])}, mean of '
                        f'all five {t["mean_over_base_seeds"]:.3f}')
            lines.append(f'| K = {t["gestures"]}, P = {t["accuracy"]}: rows right >= {t["target"]} | '
                         f'{t["value"]:.3f} ± {t["standard_error"]:.3f} ({t["learner"]}){more} | {t["met"]} |')
    return '\n'.join(lines) + '\n'
