"""The demonstrator's side of the experiment (thesis §4.1), free of ROS.

It holds an emotional state, shows it by the state's gesture, perceives the learner's reaction (by vision, or by an
oracle for ablations) and decides the colour of its LEDs. The learner is never told the mapping."""
import dataclasses
import random
from typing import Dict, List, Optional


class ExperimentConfigError(ValueError):
    """A malformed experiment configuration; the message names the field."""


@dataclasses.dataclass(frozen=True)
class EmotionalState:
    name: str
    gesture: str
    reactions: tuple  # every reaction that earns green


def gesture_set(config: dict, name: str) -> List[EmotionalState]:
    """The states of gesture set `name` from config/experiment.yaml's `gesture_sets`."""
    sets = config.get('gesture_sets')
    if not isinstance(sets, dict) or name not in sets:
        known = ', '.join(sorted(sets)) if isinstance(sets, dict) else 'none'
        raise ExperimentConfigError(f"gesture_sets.{name}: no such gesture set (known: {known})")
    states = []
    for state, spec in sets[name].items():
        where = f'gesture_sets.{name}.{state}'
        if not isinstance(spec, dict) or not isinstance(spec.get('gesture'), str):
            raise ExperimentConfigError(f'{where}: needs a gesture name')
        reactions = spec.get('reactions')
        if not isinstance(reactions, list) or not reactions or not all(isinstance(r, str) for r in reactions):
            raise ExperimentConfigError(f'{where}.reactions: needs a non-empty list of reaction names')
        states.append(EmotionalState(state, spec['gesture'], tuple(reactions)))
    gestures = [s.gesture for s in states]
    if len(set(gestures)) != len(gestures):
        raise ExperimentConfigError(f'gesture_sets.{name}: two states show the same gesture ({gestures})')
    if len(states) < 2:
        raise ExperimentConfigError(f'gesture_sets.{name}: needs at least two states')
    return states


def parse_reaction_perception(spec: str):
    """'vision' | 'oracle' | 'noisy:P' -> (mode, P)."""
    if spec in ('vision', 'oracle'):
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

    def __init__(self, states: List[EmotionalState], seed: int, reaction_perception: str = 'vision'):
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
