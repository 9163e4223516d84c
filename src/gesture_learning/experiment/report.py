"""The experiment report: from the list of interactions of one run to results/<run>/report.md with pictures.

An interaction is one round of the thesis scenario: the demonstrator shows a gesture, the learner recognises it
and reacts, the demonstrator judges the reaction and lights green or red, the learner updates its table."""
import dataclasses
import json
import os
from typing import Dict, List, Optional, Sequence

import numpy as np


@dataclasses.dataclass
class Interaction:
    index: int                        # 1, 2, ...
    state: str                        # demonstrator's emotional state
    gesture_shown: str
    gesture_recognised: Optional[str]  # learner's recogniser label (None: could not classify)
    recognition_confidence: float
    reaction: Optional[str]           # reaction the learner executed
    reaction_perceived: Optional[str]  # what the demonstrator took it to be
    light: str                        # 'green' | 'red' | 'none' (no light seen)
    table_best: Dict[str, Optional[str]]  # learner's best reaction per gesture after its update
    gesture_end: float = float('nan')      # simulated s: end of the demonstrator's gesture
    reaction_start: float = float('nan')   # simulated s: start of the learner's reaction
    wall_time: float = float('nan')        # wall s since the run started, at the end of the interaction (not in
                                           # interactions.jsonl: it depends on the machine)
    sim_time: float = float('nan')         # simulated s from the first gesture's start to this interaction's light
    reaction_confidence: float = float('nan')  # the demonstrator's recogniser's probability for reaction_perceived

    @property
    def reaction_latency_ms(self) -> float:
        return 1000.0 * (self.reaction_start - self.gesture_end)


def mapping_correct(best: Dict[str, Optional[str]], expected: Dict[str, Sequence[str]]) -> int:
    """How many gestures' best reaction is a right one."""
    return sum(1 for g, rs in expected.items() if best.get(g) in rs)


def first_stable_full_mapping(interactions: List[Interaction], expected: Dict[str, Sequence[str]]) -> Optional[int]:
    """The interaction from which the whole mapping is right and stays right to the end (None: never)."""
    first = None
    for it in interactions:
        if mapping_correct(it.table_best, expected) == len(expected):
            first = it.index if first is None else first
        else:
            first = None
    return first


def confusion(pairs, labels):
    index = {l: i for i, l in enumerate(labels)}
    m = np.zeros((len(labels), len(labels) + 1), dtype=int)  # last column: not recognised / other
    for truth, seen in pairs:
        if truth in index:
            m[index[truth], index.get(seen, len(labels))] += 1
    return m


def summarise(interactions: List[Interaction], expected: Dict[str, Sequence[str]]) -> dict:
    n = len(interactions)
    greens = sum(1 for it in interactions if it.light == 'green')
    recog = [it for it in interactions if it.gesture_recognised is not None]
    reacted = [it for it in interactions if it.reaction is not None]
    latencies = [it.reaction_latency_ms for it in interactions if np.isfinite(it.reaction_latency_ms)]
    last = interactions[-1] if interactions else None
    rtf = (last.sim_time / last.wall_time) if last and last.wall_time > 0 and np.isfinite(last.sim_time) else None
    return {
        'interactions': n,
        'green_rate': greens / n if n else 0.0,
        'recognition_accuracy': (sum(1 for it in interactions if it.gesture_recognised == it.gesture_shown) / n
                                 if n else 0.0),
        'recognised_fraction': len(recog) / n if n else 0.0,
        # the demonstrator's reading of the reactions: its errors are wrong lights, the learner's only teacher
        'reaction_perception_accuracy': (sum(1 for it in reacted if it.reaction_perceived == it.reaction) /
                                         len(reacted) if reacted else None),
        'rows_correct_final': mapping_correct(last.table_best, expected) / len(expected) if last else 0.0,
        'first_stable_full_mapping': first_stable_full_mapping(interactions, expected),
        'reaction_latency_ms_median': float(np.median(latencies)) if latencies else None,
        'real_time_factor': rtf,
    }


def write_report(folder: str, interactions: List[Interaction], expected: Dict[str, Sequence[str]],
                 parameters: dict, health: Optional[dict] = None) -> str:
    """Writes report.md, summary.json, interactions.jsonl and the pictures into `folder`; returns report.md.
    `health`: RunHealth.summary() of the run (problems seen while it ran), if any."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    os.makedirs(folder, exist_ok=True)
    health = health or {}
    problems = health.get('problems', [])
    summary = summarise(interactions, expected)
    gestures = list(expected)
    # Simulated quantities only: the same seed gives the same bytes on any machine, however loaded (the wall
    # time of each interaction goes into summary.json's real-time factor instead).
    with open(os.path.join(folder, 'interactions.jsonl'), 'w') as f:
        for it in interactions:
            record = dataclasses.asdict(it)
            del record['wall_time']
            f.write(json.dumps(record) + '\n')
    with open(os.path.join(folder, 'summary.json'), 'w') as f:
        json.dump({'summary': summary, 'parameters': parameters, 'health': health}, f, indent=2)

    # learning curve: rows right after each interaction, and the running green rate
    idx = [it.index for it in interactions]
    rows = [mapping_correct(it.table_best, expected) / len(expected) for it in interactions]
    greens = np.cumsum([it.light == 'green' for it in interactions]) / np.maximum(1, np.arange(1, len(idx) + 1))
    fig, ax = plt.subplots(figsize=(6, 3.2))
    ax.plot(idx, rows, 'g-', label='rows whose best reaction is right')
    ax.plot(idx, greens, 'k--', label='green lights so far (rate)')
    ax.set_xlabel('interaction')
    ax.set_ylim(-0.05, 1.05)
    ax.legend(loc='lower right', fontsize=8)
    ax.set_title('learning curve')
    fig.tight_layout()
    fig.savefig(os.path.join(folder, 'learning_curve.png'), dpi=100)
    plt.close(fig)

    # best reaction per gesture over time (green = right, red = wrong, grey = undecided)
    grid = np.full((len(gestures), max(1, len(idx))), 0.5)
    for j, it in enumerate(interactions):
        for i, g in enumerate(gestures):
            b = it.table_best.get(g)
            grid[i, j] = 0.5 if b is None else (1.0 if b in expected[g] else 0.0)
    fig, ax = plt.subplots(figsize=(6, 0.5 + 0.4 * len(gestures)))
    ax.imshow(grid, aspect='auto', cmap='RdYlGn', vmin=0, vmax=1, interpolation='nearest',
              extent=(0.5, len(idx) + 0.5, len(gestures) - 0.5, -0.5))
    ax.set_yticks(range(len(gestures)))
    ax.set_yticklabels(gestures)
    ax.set_xlabel('interaction')
    ax.set_title("the learner's best reaction per gesture (green right, red wrong)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, 'table_over_time.png'), dpi=100)
    plt.close(fig)

    reactions = sorted({r for rs in expected.values() for r in rs} |
                       {it.reaction for it in interactions if it.reaction})
    conf_l = confusion([(it.gesture_shown, it.gesture_recognised) for it in interactions], gestures)
    conf_d = confusion([(it.reaction, it.reaction_perceived) for it in interactions if it.reaction], reactions)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, m, labels, title in ((axes[0], conf_l, gestures, 'learner: gesture shown → recognised'),
                                 (axes[1], conf_d, reactions, 'demonstrator: reaction done → seen')):
        ax.imshow(m, cmap='Blues')
        ax.set_xticks(range(len(labels) + 1))
        ax.set_xticklabels(labels + ['none'], rotation=45, ha='right', fontsize=8)
        ax.set_yticks(range(len(labels)))
        ax.set_yticklabels(labels, fontsize=8)
        for (r, c), v in np.ndenumerate(m):
            if v:
                ax.text(c, r, str(v), ha='center', va='center', fontsize=8,
                        color='white' if v > m.max() / 2 else 'black')
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, 'confusion.png'), dpi=100)
    plt.close(fig)

    s = summary
    latency = 'n/a' if s['reaction_latency_ms_median'] is None else f"{s['reaction_latency_ms_median']:.0f} ms"
    rtf = 'n/a' if s['real_time_factor'] is None else f"{s['real_time_factor']:.2f}"
    lines = [
        f"# Experiment report: {parameters.get('run', os.path.basename(folder))}", '',
        f"- gesture set **{parameters.get('gesture_set')}**, learner **{parameters.get('learner')}**, "
        f"seed **{parameters.get('seed')}**, {s['interactions']} interactions",
        f"- mapping learnt (and kept to the end) from interaction: **{s['first_stable_full_mapping'] or 'never'}**",
        f"- rows right at the end: {s['rows_correct_final']:.2f}; green lights: {s['green_rate']:.2f}; "
        f"learner's recognition accuracy: {s['recognition_accuracy']:.2f}; demonstrator's reading of the reactions: "
        f"{'n/a' if s['reaction_perception_accuracy'] is None else format(s['reaction_perception_accuracy'], '.2f')}",
        f"- reaction latency (end of gesture → start of reaction, simulated): {latency} median",
        f"- real-time factor: {rtf}",
        f"- problems during the run: {len(problems) or 'none'}" + (' (see Problems below)' if problems else ''),
        '', '![learning curve](learning_curve.png)', '', '![table over time](table_over_time.png)', '',
        '![confusion](confusion.png)', '', '## Interactions', '',
        '| # | state | shown | recognised | reaction | seen as | light |', '|---|---|---|---|---|---|---|']
    for it in interactions:
        lines.append(f'| {it.index} | {it.state} | {it.gesture_shown} | {it.gesture_recognised or "—"} '
                     f'({it.recognition_confidence:.2f}) | {it.reaction or "—"} | {it.reaction_perceived or "—"} | '
                     f'{it.light} |')
    if problems:
        lines += ['', '## Problems', '', '```', *problems, '```']
    lines += ['', '## Parameters', '', '```', json.dumps(parameters, indent=2), '```', '']
    path = os.path.join(folder, 'report.md')
    with open(path, 'w') as f:
        f.write('\n'.join(lines))
    return path
