"""What went wrong during a run, in words a researcher can act on (ROS-free; the monitor feeds it).

Five kinds of trouble are told apart:
- a robot's perception falls silent (its nodelet died, or its camera stopped) while simulated time goes on;
- the demonstrator falls silent: no interaction for longer than any interaction takes (it is stuck or dead);
- a recogniser answers with invalid classifications (a broken or mismatched model file names itself there);
- the learner restarted: its table came back (resumed from its state file) or came back smaller (lost);
- everything stalls: simulated time stopped because the simulator's manager died (watched on the wall clock).
Each problem is reported once; silent perception once more when it comes back. `statuses` says the same as
diagnostic levels, for the monitor's /diagnostics."""
import dataclasses
from typing import Dict, List, Optional, Tuple

from gesture_learning.experiment.settings import EXPERIMENT


# diagnostic_msgs/DiagnosticStatus levels
OK, WARN, ERROR = 0, 1, 2


@dataclasses.dataclass
class Problem:
    sim_time: float
    what: str

    def line(self) -> str:
        return f'{self.sim_time:8.2f} s  {self.what}'


class RunHealth:
    def __init__(self, robots, silence_s: float = EXPERIMENT.default('silence_s'),
                 interaction_timeout_s: float = EXPERIMENT.default('interaction_timeout_s')):
        if silence_s <= 0:
            raise ValueError('run health: silence_s must be > 0 s')
        if interaction_timeout_s <= 0:
            raise ValueError('run health: interaction_timeout_s must be > 0 s')
        self.silence_s = float(silence_s)
        self.interaction_timeout_s = float(interaction_timeout_s)
        # Simulated time of the last interaction; before the first, of the moment every robot's perception was up.
        self.quiet_since: Optional[float] = None
        self.last_seen: Dict[str, Optional[float]] = {r: None for r in robots}
        self.silent: Dict[str, bool] = {r: False for r in robots}
        self.invalid_errors: Dict[str, Dict[str, int]] = {}
        self.learner_updates: Optional[int] = None
        self.learner_restarts = 0           # every new start of the learner node seen (its table published again)
        self.learner_lost: Optional[Problem] = None   # the last restart that lost the table
        self.learner_resumed: Optional[Problem] = None
        self.stuck: Optional[Problem] = None  # the demonstrator, once interaction_timeout_s passed without one
        self.last_interaction: Optional[float] = None
        self.problems: List[Problem] = []
        self.aborted = False

    def _report(self, t: float, what: str) -> Problem:
        p = Problem(t, what)
        self.problems.append(p)
        return p

    def perception_alive(self, robot: str, t: float) -> Optional[Problem]:
        """A perception output (feature graph) of `robot` stamped `t`."""
        self.last_seen[robot] = t
        if self.quiet_since is None and all(seen is not None for seen in self.last_seen.values()):
            self.quiet_since = t
        if self.silent.get(robot):
            self.silent[robot] = False
            return self._report(t, f'perception of {robot} is back')
        return None

    def tick(self, t: float) -> List[Problem]:
        """Simulated time is `t`: perception silent for longer than silence_s is a problem."""
        out = []
        for robot, seen in self.last_seen.items():
            if seen is not None and not self.silent[robot] and t - seen > self.silence_s:
                self.silent[robot] = True
                out.append(self._report(t, f'perception of {robot} silent since {seen:.2f} s (nodelet dead or camera '
                                           f'stopped?): no feature graphs for {t - seen:.1f} s'))
        return out

    def classification(self, robot: str, t: float, valid: bool, error: str) -> Optional[Problem]:
        """A GestureClassification of `robot`'s recogniser; an invalid one is reported once per distinct error."""
        if valid:
            return None
        errors = self.invalid_errors.setdefault(robot, {})
        errors[error] = errors.get(error, 0) + 1
        if errors[error] == 1:
            return self._report(t, f'{robot} recogniser: invalid classification: {error}')
        return None

    def learner_table(self, t: float, updates: int) -> Optional[Problem]:
        """A ConfidenceTable of the learner. The learner publishes it when it starts and after each update, so a
        table whose update count did not grow is a new start of the node."""
        previous, self.learner_updates = self.learner_updates, int(updates)
        if previous is None or updates > previous:
            return None
        self.learner_restarts += 1
        if updates == previous:
            self.learner_resumed = self._report(t, f'learner restarted; it resumed its table ({updates} updates)')
            return self.learner_resumed
        self.learner_lost = self._report(t, f'learner restarted and lost its table: {previous} updates before, '
                                            f'{updates} now')
        return self.learner_lost

    def interaction(self, t: float) -> None:
        """The demonstrator published an interaction at simulated time `t`."""
        self.quiet_since = t
        self.last_interaction = t

    def interaction_overdue(self, t: float) -> Optional[Problem]:
        """Simulated time is `t`: longer than interaction_timeout_s without an interaction (before the first,
        since every robot's perception came up) means the demonstrator is stuck or dead, and waiting on would only
        burn the benchmark's time. The run is over."""
        since, limit_s = self.quiet_since, self.interaction_timeout_s
        if since is None or t - since <= limit_s or self.aborted:
            return None
        self.aborted = True
        self.stuck = self._report(t, f'no interaction for {t - since:.0f} s (simulated) since {since:.2f} s, longer '
                                     f'than interaction_timeout_s ({limit_s:.0f} s): the demonstrator is stuck or '
                                     f'dead (its last log line says what it waits for); the run ends here')
        return self.stuck

    def ended_early(self, t: float, done: int, planned: int) -> Optional[Problem]:
        """The run ended after `done` of `planned` interactions. If no problem ended it, say so: a report with
        fewer interactions and 'problems: none' would read as a finished run."""
        if self.aborted or done >= planned:
            return None
        self.aborted = True
        return self._report(t, f'the run ended after {done} of {planned} interactions: it was shut down from '
                               f'outside (Ctrl-C, or a required node ended: see the roslaunch output for a FATAL line)')

    def stalled(self, t: float, wall_s: float) -> Problem:
        """Nothing came from any robot's perception for `wall_s` seconds of wall time: simulated time itself
        stopped (a nodelet manager holding the simulator died), so no sim-time check can fire. The run is over."""
        self.aborted = True
        return self._report(t, f'no perception output from any robot for {wall_s:.0f} s of wall time, simulated '
                               f'time stands at {t:.2f} s: the simulator or its nodelet manager died (see the '
                               f'roslaunch output); the run ends here')

    def statuses(self, t: float) -> Dict[str, Tuple[int, str, Dict[str, str]]]:
        """name -> (level, message, values) at simulated time `t`: what the monitor publishes on /diagnostics.
        Names: 'run', 'demonstrator', 'learner', 'perception of <robot>', 'recognition of <robot>'."""
        out = {}
        ended = next((p for p in reversed(self.problems) if self.aborted), None)
        out['run'] = ((ERROR, f'aborted: {ended.what}') if self.aborted and ended else (OK, 'running')) + \
            ({'problems': str(len(self.problems))},)
        if self.stuck:
            out['demonstrator'] = (ERROR, self.stuck.what, {})
        elif self.last_interaction is None:
            out['demonstrator'] = (OK, 'no interaction yet', {})
        else:
            out['demonstrator'] = (OK, f'last interaction at {self.last_interaction:.2f} s (simulated)', {})
        values = {'updates': str(self.learner_updates), 'restarts': str(self.learner_restarts)}
        if self.learner_lost:
            out['learner'] = (ERROR, self.learner_lost.what, values)
        elif self.learner_resumed:
            out['learner'] = (WARN, self.learner_resumed.what, values)
        elif self.learner_updates is None:
            out['learner'] = (OK, 'no confidence table yet', values)
        else:
            out['learner'] = (OK, f'{self.learner_updates} updates', values)
        for robot, seen in self.last_seen.items():
            if self.silent[robot]:
                level, what = ERROR, f'silent since {seen:.2f} s (simulated)'
            else:
                level, what = OK, 'no feature graph yet' if seen is None else f'last feature graph at {seen:.2f} s'
            out[f'perception of {robot}'] = (level, what, {})
            errors = self.invalid_errors.get(robot, {})
            if errors:
                worst = max(errors, key=errors.get)
                out[f'recognition of {robot}'] = (WARN, f'{sum(errors.values())} invalid classification(s), most '
                                                        f'often: {worst}', {e: str(n) for e, n in errors.items()})
            else:
                out[f'recognition of {robot}'] = (OK, 'no invalid classification', {})
        return out

    def summary(self) -> dict:
        return {'aborted': self.aborted, 'problems': [p.line() for p in self.problems],
                'invalid_classifications': {r: sum(e.values()) for r, e in self.invalid_errors.items()}}
