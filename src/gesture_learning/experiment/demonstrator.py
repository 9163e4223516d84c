"""The demonstrator's side of the experiment (thesis §4.1), free of ROS.

It holds an emotional state, shows it by the state's gesture, perceives the learner's reaction (by vision, or by an
oracle for ablations) and decides the colour of its LEDs. The learner is never told the mapping."""
import dataclasses
import random
from typing import Dict, List, Optional
from gesture_learning import yaml_text
from gesture_learning.experiment.settings import EXPERIMENT


class ExperimentConfigError(ValueError):
    """A malformed experiment configuration; the message names the field."""


@dataclasses.dataclass(frozen=True)
class EmotionalState:
    name: str
    gesture: str
    reactions: tuple  # every reaction that earns green


def read_states(spec: dict, source: str) -> List[EmotionalState]:
    """The demonstrator's states from a gesture-set file's contents (config/gesture_sets/<name>.yaml).

    `source` names the file (or parameter namespace) in error messages."""
    states_spec = spec.get('states') if isinstance(spec, dict) else None
    if not isinstance(states_spec, dict) or not states_spec:
        raise ExperimentConfigError(f"{source}: 'states' must map emotional states to a gesture and reactions")
    reactions_known = spec.get('reactions')
    states = []
    for state, s in states_spec.items():
        where = f'{source}: states.{state}'
        if not isinstance(s, dict) or not isinstance(s.get('gesture'), str):
            raise ExperimentConfigError(f'{where}: needs a gesture name')
        reactions = s.get('reactions')
        if not isinstance(reactions, list) or not reactions or not all(isinstance(r, str) for r in reactions):
            raise ExperimentConfigError(f'{where}.reactions: needs a non-empty list of reaction names')
        if isinstance(reactions_known, list) and not set(reactions) <= set(reactions_known):
            raise ExperimentConfigError(f"{where}.reactions: {sorted(set(reactions) - set(reactions_known))} not in "
                                        f"'reactions' {reactions_known}")
        states.append(EmotionalState(state, s['gesture'], tuple(reactions)))
    gestures = [s.gesture for s in states]
    if len(set(gestures)) != len(gestures):
        raise ExperimentConfigError(f'{source}: two states show the same gesture ({gestures})')
    if len(states) < 2:
        raise ExperimentConfigError(f'{source}: needs at least two states')
    return states


def load_gesture_set(path: str) -> dict:
    """Reads config/gesture_sets/<name>.yaml (YAML, safe loader); raises ExperimentConfigError naming the file."""
    import yaml
    try:
        with open(path) as f:
            spec = yaml_text.load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ExperimentConfigError(f'{path}: cannot read gesture set: {e}') from None
    if not isinstance(spec, dict) or not isinstance(spec.get('gestures'), list):
        raise ExperimentConfigError(f"{path}: a gesture set needs a 'gestures' list")
    return spec


def parse_reaction_perception(spec: str):
    """'vision' | 'oracle' | 'noisy:P' -> (mode, P)."""
    if spec in ("vision", "oracle"):
        return spec, 1.0
    if spec.startswith('noisy:'):
        try:
            p = float(spec.split(':', 1)[1])
        except ValueError:
            p = -1.0
        if 0.0 <= p <= 1.0:
            return 'noisy', p
    raise ExperimentConfigError(f"reaction_perception: '{spec}' is not vision, oracle or noisy:P with 0 <= P <= 1")


class Demonstrator:
    """Chooses states, judges reactions. Uniform random choice of state, seeded (thesis Algorithm 1)."""

    def __init__(self, states: List[EmotionalState], seed: int,
                 reaction_perception: str = EXPERIMENT.default('experiment.reaction_perception')):
        self.states = list(states)
        self.mode, self.p_correct = parse_reaction_perception(reaction_perception)
        self._rng = random.Random(seed)
        self.reactions = sorted({r for s in states for r in s.reactions})

    def next_state(self) -> EmotionalState:
        return self._rng.choice(self.states)

    def perceived_reaction(self, executed: str, recognised: Optional[str]) -> Optional[str]:
        """What the demonstrator takes the learner's reaction to be.

        vision: what its own recogniser said (None when it could not tell); oracle: the executed reaction;
        noisy:P: the executed reaction with probability P, otherwise another known reaction uniformly."""
        if self.mode == 'vision':
            return recognised
        if self.mode == 'oracle' or self._rng.random() < self.p_correct:
            return executed
        others = [r for r in self.reactions if r != executed] or [executed]
        return self._rng.choice(others)

    @staticmethod
    def is_right(state: EmotionalState, perceived_reaction: Optional[str]) -> bool:
        """Green iff the reaction it saw is one that fits its state (an unrecognised reaction earns red)."""
        return perceived_reaction is not None and perceived_reaction in state.reactions

    def expected_mapping(self) -> Dict[str, tuple]:
        return {s.gesture: s.reactions for s in self.states}
