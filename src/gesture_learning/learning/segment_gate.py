"""Which recognised segments show the other robot's gesture, and which show something else (ROS-free).

A robot's camera sees more than gestures. Two things in the closed loop move in its view and are not gestures:
- its own reaction: its camera moves with it and its arms may enter the view (ego-motion), until a settle time
  after the reaction ended;
- the other robot's feedback light: the LEDs switching on and off change the pixels of its head and torso, which
  background subtraction reads as motion, until a settle time after the light went off.
A segment that *began* inside one of these periods is rejected, with the reason. Times are seconds (any clock, the
same for all calls)."""
from collections import deque
from typing import Optional, Tuple

from .settings import LEARNING


class SegmentGate:
    def __init__(self, ego_motion_settle: float = LEARNING.default('node.ego_motion_settle'),
                 light_settle: float = LEARNING.default('node.light_settle'), keep: int = 8):
        if ego_motion_settle < 0 or light_settle < 0:
            raise ValueError('segment gate: settle times must be >= 0 s')
        self.ego_motion_settle = float(ego_motion_settle)
        self.light_settle = float(light_settle)
        self.moving_until: Optional[float] = None
        self._lights = deque(maxlen=keep)  # [onset, off or None], oldest first
        self._lit = False

    def own_motion_ended(self, stamp: float):
        """This robot finished moving at `stamp`."""
        self.moving_until = stamp + self.ego_motion_settle

    def light(self, lit: bool, stamp: float):
        """The other robot's light as seen at `stamp` (call on every reading, or only on changes)."""
        if lit and not self._lit:
            self._lights.append([stamp, None])
        elif not lit and self._lit and self._lights:
            self._lights[-1][1] = stamp
        self._lit = lit

    def admits(self, segment_start: Optional[float], at: Optional[float] = None) -> Tuple[bool, str]:
        """(True, '') for a segment that may be a gesture; (False, why) otherwise. A classification without
        segment times (None) is not gated. `at`: judge as of that time (lights that came on later do not count,
        even when they were seen already), so the answer does not depend on how far the lights were read."""
        if segment_start is None:
            return True, ''
        if self.moving_until is not None and segment_start < self.moving_until:
            return False, 'its segment began while this robot was moving'
        for onset, off in self._lights:
            if at is not None and onset > at:
                continue
            if at is not None and off is not None and off > at:
                off = None
            if segment_start >= onset - self.light_settle and (off is None or segment_start < off + self.light_settle):
                return False, "its segment began while the other robot's light changed"
        return True, ''
