"""Crash-safe persistence of the learner's state, and the session the learner node drives."""
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from gesture_learning.learning.persistence import CorruptStateError, StateStore, load_state, save_state
from gesture_learning.learning.session import ConfigError, LearnerSession, load_config

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CFG = {'gestures': ['hit', 'hug'], 'reactions': ['evade', 'hug_back'], 'learner': {'kind': 'confidence_table'}}


def test_round_trip_and_missing_file(tmp_path):
    p = str(tmp_path / 'sub' / 'state.json')
    assert load_state(p) is None
    save_state(p, {'a': [1, 2.5, None], 'b': 'x'})
    assert load_state(p) == {'a': [1, 2.5, None], 'b': 'x'}
    assert os.listdir(tmp_path / 'sub') == ['state.json'], 'no temporary file left behind'


@pytest.mark.parametrize('damage', ['truncate', 'edit', 'garbage', 'other_json'])
def test_corrupt_file_is_reported_and_set_aside_never_replaced(tmp_path, damage):
    p = str(tmp_path / 'state.json')
    save_state(p, {'updates': 3, 'values': [1, 2, 3]})
    text = open(p).read()
    bad = {'truncate': text[:len(text) // 2], 'edit': text.replace('"updates":3', '"updates":4'),
           'garbage': '\x00\x01binary', 'other_json': '{"hello": 1}'}[damage]
    with open(p, 'w') as f:
        f.write(bad)
    with pytest.raises(CorruptStateError):
        load_state(p)
    store = StateStore(p)
    payload, problem = store.load()
    assert payload is None and 'moved it to' in problem
    assert not os.path.exists(p)
    aside = [n for n in os.listdir(tmp_path) if n.startswith('state.json.corrupt-')]
    assert len(aside) == 1
    assert open(tmp_path / aside[0]).read() == bad, 'the corrupt file is kept as it was'


def test_session_react_feedback_resume(tmp_path):
    p = str(tmp_path / 'state.json')
    s = LearnerSession(CFG, state_path=p)
    assert not s.resume() and 'no saved state' in s.messages[0]
    r = s.react('hit')
    assert r in CFG['reactions']
    s.feedback(r == 'evade')
    s.react('hug', ['hug', 'hit', 'other'], [0.7, 0.2, 0.1])
    s.feedback(False)
    values, best, updates = s.table()
    s2 = LearnerSession(CFG, state_path=p)
    assert s2.resume() and 'resumed' in s2.messages[0]
    v2, b2, u2 = s2.table()
    np.testing.assert_array_equal(v2, values)
    assert u2 == updates == 2 and s2.last_feedback is False
    with pytest.raises(KeyError):
        s2.react('wave')
    with pytest.raises(RuntimeError):
        s2.feedback(True)


def test_session_state_for_other_gestures_is_set_aside(tmp_path):
    p = str(tmp_path / 'state.json')
    s = LearnerSession(CFG, state_path=p)
    s.react('hit')
    s.feedback(True)
    other = dict(CFG, gestures=['hit', 'wave'])
    s2 = LearnerSession(other, state_path=p)
    assert not s2.resume()
    assert 'other gestures' in s2.messages[0] and 'moved it to' in s2.messages[0]
    assert [n for n in os.listdir(tmp_path) if '.mismatch-' in n]
    # learner parameters that differ are refused too (a table with another c)
    s3 = LearnerSession(CFG, state_path=p)
    s3.react('hit')
    s3.feedback(True)
    s4 = LearnerSession(dict(CFG, learner={'kind': 'confidence_table', 'confidence_table': {'c': 2.0}}),
                        state_path=p)
    assert not s4.resume() and 'parameters' in s4.messages[0]


def test_class_probabilities_are_reordered_to_the_gestures():
    s = LearnerSession(CFG, state_path='/nonexistent/never-written.json')
    np.testing.assert_allclose(s.probabilities_over_gestures(['hug', 'x', 'hit'], [0.5, 0.3, 0.2]),
                               [0.2 / 0.7, 0.5 / 0.7])
    assert s.probabilities_over_gestures([], []) is None
    assert s.probabilities_over_gestures(['x'], [1.0]) is None


def test_shipped_config_loads_and_bad_configs_name_the_field(tmp_path):
    cfg = load_config(os.path.join(ROOT, 'config', 'learning.yaml'))
    assert cfg['learner']['kind'] in ('confidence_table', 'thompson', 'elimination', 'bayes')
    for bad, field in [({**CFG, 'gestures': []}, 'gestures'),
                       ({**CFG, 'reactions': ['a', 'a']}, 'reactions'),
                       ({**CFG, 'learner': {'kind': 'magic'}}, 'learner.kind'),
                       ({**CFG, 'learner': {'kind': 'thompson', 'thompson': {'discount': 2}}}, 'learner.thompson')]:
        with pytest.raises(ConfigError, match=field.replace('.', r'\.')):
            LearnerSession(bad, 'test.yaml', state_path=str(tmp_path / 's.json'))
    p = tmp_path / 'broken.yaml'
    p.write_text('gestures: [a\n')
    with pytest.raises(ConfigError, match='broken.yaml'):
        load_config(str(p))


def test_kill_at_random_points_loses_at_most_the_last_update(tmp_path):
    """A writer saves after every update and is SIGKILLed at random instants, 20 times; it resumes each time.
    After every kill the file loads, and it holds either the last update the writer reported as saved or the
    one after it (saved, but killed before it could report): at most the last update is lost, none twice.

    Load-independent: each kill comes after the writer has reported two saves in this run, at a random instant
    within three of its own save periods as measured in this run (the time between those two reports), so the
    kills land at random points of the save cycle however slow the disk or the machine is, and every run must
    have moved the file on by at least those two saves."""
    path = str(tmp_path / 'state.json')
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join([os.path.join(ROOT, 'src'), env.get('PYTHONPATH', '')])
    rng = np.random.default_rng(2016)
    saved_before = 0
    for trial in range(20):
        proc = subprocess.Popen([sys.executable, os.path.join(HERE, 'learning_state_writer.py'), path],
                                stdout=subprocess.PIPE, text=True, env=env)
        acked = {'start': None, 'last': None, 'times': []}

        def read():
            for line in proc.stdout:
                if line.startswith('start'):
                    acked['start'] = int(line.split()[1])
                else:
                    acked['last'] = int(line)
                    if len(acked['times']) < 2:
                        acked['times'].append(time.monotonic())
        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        deadline = time.monotonic() + 60   # the writer's start-up (numpy import) on a loaded machine
        while len(acked['times']) < 2 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.005)
        if len(acked['times']) < 2:
            proc.kill()
            proc.wait()
            pytest.fail(f'trial {trial}: the writer reported {len(acked["times"])} saves in 60 s (exit {proc.returncode})')
        period = acked['times'][1] - acked['times'][0]
        time.sleep(rng.uniform(0.0, 3.0 * period))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        reader.join(30)   # the pipe is closed: the reader ends once it has read what the writer printed
        assert not reader.is_alive(), 'the reader did not see the end of the writer\'s output'
        assert acked['start'] == saved_before, 'the writer resumed from the last saved update'
        payload = load_state(path)   # must never raise
        got = payload['learner']['updates']
        assert acked['last'] <= got <= acked['last'] + 1, (trial, acked, got)
        assert got >= saved_before + 2, (trial, saved_before, got)   # the two reported saves are in the file
        saved_before = got
        assert not [n for n in os.listdir(tmp_path) if 'corrupt' in n]


@pytest.mark.parametrize('kind', ['confidence_table', 'thompson', 'elimination', 'bayes'])
def test_every_learner_kind_resumes_where_it_stopped(tmp_path, kind):
    cfg = dict(CFG, learner={'kind': kind, 'seed': 3})
    p = str(tmp_path / 'state.json')
    a = LearnerSession(cfg, state_path=p)
    for i in range(7):
        r = a.react(['hit', 'hug'][i % 2], ['hit', 'hug'], [0.8, 0.2] if i % 2 == 0 else [0.3, 0.7])
        a.feedback(r == {'hit': 'evade', 'hug': 'hug_back'}[['hit', 'hug'][i % 2]])
    b = LearnerSession(cfg, state_path=p)
    assert b.resume()
    np.testing.assert_array_equal(b.table()[0], a.table()[0])
    assert [b.react('hit') for _ in range(5)] == [a.react('hit') for _ in range(5)], 'same RNG state'
