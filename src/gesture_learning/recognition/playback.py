"""Ground truth for played-back recordings: which performed primitive a classified segment belongs to.

A segment belongs to the performer's execution (PrimitiveEvent STARTED..ENDED pair) it overlaps most in time, the
same rule extract_dataset labels datasets with. A played-back *experiment* also holds the classifications the
robot made while the experiment ran; each is reproduced when the playback's classification of the segment that
overlaps it most has the same label. ROS-free, so it is tested without a ROS graph."""
from dataclasses import dataclass, field


@dataclass
class Execution:
    execution_id: int
    primitive: str
    start: float
    end: float = None  # None while running


@dataclass
class Scoreboard:
    performer: str = 'demonstrator'
    executions: dict = field(default_factory=dict)  # execution_id -> Execution
    results: list = field(default_factory=list)      # (segment start, end, predicted, truth or None, valid)
    recorded: list = field(default_factory=list)     # (segment start, end, label or None): made during the run

    def add_event(self, robot, primitive, started, stamp, execution_id):
        """A PrimitiveEvent; events of other robots are ignored."""
        if robot != self.performer:
            return
        if started:
            self.executions[execution_id] = Execution(execution_id, primitive, stamp)
        elif execution_id in self.executions:
            self.executions[execution_id].end = stamp
        else:  # an ENDED without its STARTED (recording began mid-execution): unknown start, keep the end
            self.executions[execution_id] = Execution(execution_id, primitive, stamp, stamp)

    def truth(self, start, end, now=None):
        """The primitive of the execution overlapping [start, end] most (a running one counts up to `now`)."""
        best, best_overlap = None, 0.0
        for e in self.executions.values():
            e_end = e.end if e.end is not None else (now if now is not None else end)
            o = min(end, e_end) - max(start, e.start)
            if o > best_overlap:
                best, best_overlap = e, o
        return best

    def add_classification(self, start, end, predicted, valid, now=None):
        """Records one classification; returns (truth primitive or None, correct)."""
        e = self.truth(start, end, now)
        truth = e.primitive if e is not None else None
        self.results.append((start, end, predicted, truth, valid, e.execution_id if e else None))
        return truth, valid and truth is not None and predicted == truth

    def add_recorded(self, start, end, label, valid):
        """A classification the robot published while the recorded experiment ran (an invalid one has no label)."""
        self.recorded.append((start, end, label if valid else None))

    def reproduced(self):
        """(recorded classifications, reproduced ones, recorded ones no played-back segment overlaps)."""
        reproduced = missing = 0
        for start, end, label in self.recorded:
            best, best_overlap = None, 0.0
            for r in self.results:
                o = min(end, r[1]) - max(start, r[0])
                if o > best_overlap:
                    best, best_overlap = r, o
            if best is None:
                missing += 1
            elif (best[2] if best[4] else None) == label:
                reproduced += 1
        return len(self.recorded), reproduced, missing

    def summary(self):
        """dict: classified segments, those matching an execution, correct, accuracy over matched, missed executions;
        recorded classifications, how many the playback reproduced, how many it has no segment for."""
        matched = [r for r in self.results if r[3] is not None]
        correct = sum(1 for r in matched if r[4] and r[2] == r[3])
        seen = {r[5] for r in matched}
        finished = [e for e in self.executions.values() if e.end is not None]
        recorded, reproduced, recorded_missing = self.reproduced()
        return {
            'recorded': recorded,
            'reproduced': reproduced,
            'recorded_missing': recorded_missing,
            'segments': len(self.results),
            'matched': len(matched),
            'spurious': len(self.results) - len(matched),
            'correct': correct,
            'accuracy': correct / len(matched) if matched else float('nan'),
            'executions': len(finished),
            'missed': sum(1 for e in finished if e.execution_id not in seen),
        }
