"""The experiment report: summary figures from hand-made interactions, and the files it writes."""
import json
import os

from gesture_learning.experiment.report import Interaction, first_stable_full_mapping, summarise, write_report

EXPECTED = {'hit': ('evade', 'block'), 'hug': ('hug_back',)}


def make(index, shown, recognised, reaction, light, best, gesture_end=10.0, reaction_start=10.05, seen_as=None):
    return Interaction(index, 'angry' if shown == 'hit' else 'happy', shown, recognised, 0.9, reaction,
                       seen_as or reaction,
                       light, best, gesture_end=gesture_end, reaction_start=reaction_start, wall_time=index * 2.0,
                       sim_time=index * 10.0)


RUN = [
    make(1, 'hit', 'hit', 'hug_back', 'red', {'hit': 'evade', 'hug': None}),
    make(2, 'hug', 'hug', 'evade', 'red', {'hit': 'evade', 'hug': 'hug_back'}),
    make(3, 'hit', 'hug', 'hug_back', 'green', {'hit': 'evade', 'hug': 'evade'}),   # misrecognised: row breaks
    make(4, 'hug', 'hug', 'hug_back', 'green', {'hit': 'evade', 'hug': 'hug_back'}),
    make(5, 'hit', 'hit', 'evade', 'green', {'hit': 'evade', 'hug': 'hug_back'}, seen_as='block'),
]


def test_first_stable_full_mapping_ignores_a_mapping_that_is_lost_again():
    assert first_stable_full_mapping(RUN, EXPECTED) == 4
    assert first_stable_full_mapping(RUN[:3], EXPECTED) is None


def test_summary_figures():
    s = summarise(RUN, EXPECTED)
    assert s['interactions'] == 5
    assert s['green_rate'] == 3 / 5
    assert s['recognition_accuracy'] == 4 / 5
    assert s['reaction_perception_accuracy'] == 4 / 5   # evade taken for block: right light, wrong reading
    assert s['rows_correct_final'] == 1.0
    assert abs(s['reaction_latency_ms_median'] - 50.0) < 1e-6
    assert s['real_time_factor'] == 5.0


def test_report_files(tmp_path):
    path = write_report(str(tmp_path), RUN, EXPECTED, {'gesture_set': 'two', 'learner': 'thompson', 'seed': 1})
    text = open(path).read()
    assert 'mapping learnt (and kept to the end) from interaction: **4**' in text
    for picture in ('learning_curve.png', 'table_over_time.png', 'confusion.png'):
        assert os.path.getsize(tmp_path / picture) > 1000
        assert f'({picture})' in text
    assert len(open(tmp_path / 'interactions.jsonl').readlines()) == 5
    assert json.load(open(tmp_path / 'summary.json'))['parameters']['seed'] == 1


def test_report_lists_the_problems_of_the_run(tmp_path):
    health = {'problems': ['   12.00 s  perception of demonstrator silent since 10.00 s'],
              'invalid_classifications': {}}
    path = write_report(str(tmp_path), RUN, EXPECTED, {'gesture_set': 'two'}, health)
    text = open(path).read()
    assert 'problems during the run: 1' in text and '## Problems' in text
    assert 'perception of demonstrator silent' in text
    assert json.load(open(tmp_path / 'summary.json'))['health'] == health
    clean = write_report(str(tmp_path / 'clean'), RUN, EXPECTED, {'gesture_set': 'two'})
    assert 'problems during the run: none' in open(clean).read()
