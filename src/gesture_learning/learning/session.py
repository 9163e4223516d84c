"""One live learner (batch of 1) with names, persistence and resume: what the learner node drives (ROS-free).

The node turns messages into calls: `react(label, class_names, probabilities)` when a classification arrives,
`feedback(green)` when the light is seen. Every feedback updates the learner and saves the state before it
returns, so a kill between two interactions loses nothing, and a kill during one loses at most that one.
"""
import os

import numpy as np

from .learners import make_learner
from .persistence import StateStore
from .settings import LEARNING
from gesture_learning import settings
from gesture_learning.settings import SettingsError
from gesture_learning.tuning import TUNING_NAMESPACE


class ConfigError(SettingsError):
    """A bad learning configuration; the message names the file (or parameter namespace) and the field."""


def expand_path(path):
    """Expands ~ and $VARS; ${ROS_HOME} defaults to ~/.ros like ROS itself."""
    env = dict(os.environ)
    env.setdefault('ROS_HOME', os.path.expanduser('~/.ros'))
    out = path
    for k, v in env.items():
        out = out.replace('${' + k + '}', v)
    return os.path.abspath(os.path.expanduser(os.path.expandvars(out)))


def validate_config(cfg, source):
    """The learning configuration (config/learning.yaml or the node's ROS parameters) with the declared defaults
    filled in (learning.settings.LEARNING), or ConfigError naming `source` and the field."""
    try:
        # ~tuning holds the dynamic_reconfigure server's copy of the live values (a node's, or a previous run's)
        cfg = LEARNING.read(cfg, source, ignore=(TUNING_NAMESPACE,))
    except SettingsError as e:
        raise ConfigError(str(e)) from None

    def need(cond, field, why):
        if not cond:
            raise ConfigError(f"{source}: field '{field}' {why}")
    g, r = cfg['gestures'], cfg['reactions']
    need(len(g) >= 1, 'gestures', 'must be a non-empty list of names')
    need(len(r) >= 2, 'reactions', 'must be a list of >= 2 names')
    need(len(set(g)) == len(g), 'gestures', 'has duplicate names')
    need(len(set(r)) == len(r), 'reactions', 'has duplicate names')
    lc = cfg['learner']
    try:
        make_learner(lc['kind'], len(g), len(r), batch=1, seed=0, **lc[lc['kind']])
    except ValueError as e:
        raise ConfigError(f'{source}: learner.{lc["kind"]}: {e}') from None
    return cfg


def _merged(base, over):
    """`over` loaded over `base` as rosparam loads a second file into the same namespace: mappings merge, other
    values replace."""
    out = dict(base)
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def load_config(path, gesture_set=None):
    """Reads and checks a learning YAML file, with the gesture set's file `gesture_set` (a path) loaded over it as
    the launch files do; the result is what the node would run with. Without a gesture set, only the settings are
    checked (the rows and columns are the set's). Typed as rosparam types them (launch files load both with
    <rosparam>), so the emulator accepts exactly what the node accepts."""
    try:
        cfg = settings.load_yaml(path, rosparam=True)
        if cfg is None:   # no keys at all (comments only): every setting as declared, as rosparam loads it
            cfg = {}
        if gesture_set is None:
            return LEARNING.read(cfg, path)
        spec = settings.load_yaml(gesture_set, rosparam=True)
    except SettingsError as e:
        raise ConfigError(str(e)) from None
    if not isinstance(cfg, dict) or not isinstance(spec, dict):
        raise ConfigError(f'{path if not isinstance(cfg, dict) else gesture_set}: the file must be a mapping')
    return validate_config(_merged(cfg, spec), f'{path} with {gesture_set}')


class LearnerSession:
    def __init__(self, cfg, source='learning config', state_path=None):
        cfg = validate_config(cfg, source)
        self.settings = cfg   # every setting of the group, defaults filled in (the node reads node.* here)
        self.gestures = list(cfg['gestures'])
        self.reactions = list(cfg['reactions'])
        lc = cfg['learner']
        self.kind = lc['kind']
        self.params = dict(lc[self.kind])
        self.seed = lc['seed']
        path = state_path or cfg['persistence']['path']
        self.store = StateStore(expand_path(path))
        self.learner = self._fresh()
        self.pending = None   # (row, reaction, probs) of the reaction awaiting its light
        self.last_feedback = None
        self.messages = []    # what happened on load, for the node to log
        self.problems = []    # those of them that are errors (a state file set aside or left alone)

    def _fresh(self):
        return make_learner(self.kind, len(self.gestures), len(self.reactions), batch=1, seed=self.seed,
                            **self.params)

    def _payload(self):
        return {'gestures': self.gestures, 'reactions': self.reactions, 'learner': self.learner.state_dict(),
                'last_feedback': self.last_feedback}

    def resume(self):
        """Loads the saved state if there is one. A corrupt file, or one made for other gestures, reactions or
        learner, is moved aside and reported (self.messages); the session then starts afresh. Returns True if
        the saved state was resumed."""
        payload, problem = self.store.load()
        if problem:
            self.messages.append(problem)
            self.problems.append(problem)
            return False
        if payload is None:
            self.messages.append(f'no saved state at {self.store.path}; starting afresh')
            return False
        why = None
        if payload.get('gestures') != self.gestures or payload.get('reactions') != self.reactions:
            why = 'it was saved for other gestures or reactions'
        else:
            # The checksum only says the file is as it was written, not that a writer (an older version, a user's
            # script) wrote a learner state: every field is checked here or in load_state_dict (ValueError).
            learner = self._fresh()
            saved = payload.get('learner')
            try:
                if not isinstance(saved, dict):
                    raise ValueError(f'its "learner" is {type(saved).__name__} {saved!r:.60}, not a mapping')
                if saved.get('params') != learner.params():
                    raise ValueError(f'its learner parameters {saved.get("params")} differ from the '
                                     f'configured {learner.params()}')
                learner.load_state_dict(saved)
                if payload.get('last_feedback') not in (None, True, False):
                    raise ValueError(f'its "last_feedback" is {payload.get("last_feedback")!r:.60}, not true, '
                                     f'false or null')
            except ValueError as e:
                why = f'it does not fit the configured learner ({e})'
        if why:
            try:
                aside = self.store.set_aside('mismatch')
                self.messages.append(f'{self.store.path}: {why}; moved it to {aside} and starting afresh')
            except OSError as e:   # a read-only folder: keep the file, and never save over it
                self.store.blocked = f'{self.store.path}: {why}; could not move it aside ({e.strerror or e})'
                self.messages.append(f'{self.store.blocked}; starting afresh, and the state will not be saved '
                                     f'over it')
            self.problems.append(self.messages[-1])
            return False
        self.learner = learner
        self.last_feedback = payload.get('last_feedback')
        self.messages.append(f'resumed {self.kind} from {self.store.path} after {learner.updates} updates')
        return True

    def probabilities_over_gestures(self, class_names, probabilities):
        """The recogniser's probabilities re-ordered to this session's gestures (classes it does not know get
        0; if none of ours is present, None)."""
        if not class_names or len(class_names) != len(probabilities):
            return None
        lookup = dict(zip(class_names, probabilities))
        p = np.array([float(lookup.get(g, 0.0)) for g in self.gestures])
        return p / p.sum() if p.sum() > 0 else None

    def react(self, label, class_names=(), probabilities=()):
        """Chooses the reaction for a recognised gesture; remembers it until its feedback arrives.
        Raises KeyError for a label that is not one of the gestures."""
        if label not in self.gestures:
            raise KeyError(f'gesture {label!r} is not one of {self.gestures}')
        row = self.gestures.index(label)
        probs = self.probabilities_over_gestures(list(class_names), list(probabilities))
        p = None if probs is None else probs[None, :]
        reaction = int(self.learner.choose(np.array([row]), p)[0])
        self.pending = (row, reaction, p)
        return self.reactions[reaction]

    def cancel(self):
        self.pending = None

    def retune(self, changes, source):
        """Applies live settings {key: value} (LEARNING's live=True ones) between two interactions; ConfigError
        naming `source` and the key for another setting, a wrong type or a value out of range, and nothing changes.
        The running learner's parameter changes in place (its state is kept), so the saved state records it: a
        restart with the old value in the config files sets that state aside as made for another learner."""
        checked = {}
        for key, value in changes.items():
            s = LEARNING.by_key.get(key)
            if s is None or not s.live:
                raise ConfigError(f"{source}: field '{key}' cannot change while the learner runs")
            try:
                checked[key] = settings.check(s, value, source)
            except SettingsError as e:
                raise ConfigError(str(e)) from None
        for key, value in checked.items():
            settings.put(self.settings, key, value)
            section, *rest = key.split('.')
            if section == 'learner' and rest[0] == self.kind:
                # the constructor's keyword is the learner's attribute and its params() entry (checked here)
                setattr(self.learner, rest[1], value)
                self.params[rest[1]] = value
                if self.learner.params()[rest[1]] != value:
                    raise AssertionError(f'{self.kind} does not keep {rest[1]} as an attribute')

    def feedback(self, green):
        """Applies the light to the pending reaction and saves the state (before returning). When the save fails
        (persistence.StateSaveError, an OSError naming the path) the update is kept in memory and the next
        feedback tries to save again."""
        if self.pending is None:
            raise RuntimeError('feedback without a pending reaction')
        row, reaction, p = self.pending
        self.learner.update(np.array([row]), np.array([reaction]), np.array([bool(green)]), p)
        self.pending = None
        self.last_feedback = bool(green)
        self.store.save(self._payload())

    def table(self):
        """(values (K, R), best (K,), updates) for the ConfidenceTable message."""
        return self.learner.values()[0], self.learner.best()[0], self.learner.updates
