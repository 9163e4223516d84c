"""playback_monitor: prints each GestureClassification next to the ground truth (/primitive_events) and the
accuracy at the end (when the clock has stood still for ~idle_s wall seconds, i.e. the bag is over, or at shutdown).
A bag of an experiment (experiment.launch record:=true) also holds the classifications made during the run; played
back on `recorded_gesture`, they are compared with the playback's: how many of them it reproduces."""
import time

import rospy

from gesture_learning.msg import GestureClassification, PrimitiveEvent
from gesture_learning.recognition.playback import Scoreboard
from gesture_learning.recognition.settings import PLAYBACK
from gesture_learning.settings import SettingsError


def run():
    try:
        cfg = PLAYBACK.read(rospy.get_param('~', {}), f'ROS parameters under {rospy.resolve_name("~")}')
    except SettingsError as e:
        rospy.logfatal(f'playback_monitor: {e}')
        raise SystemExit(2)
    performer, idle_s = cfg['performer'], cfg['idle_s']
    board = Scoreboard(performer=performer)
    state = {'done': False, 'last_clock': None, 'last_change': time.monotonic()}

    def on_event(e):
        board.add_event(e.robot, e.primitive, e.phase == PrimitiveEvent.STARTED, e.header.stamp.to_sec(),
                        e.execution_id)

    def on_gesture(g):
        s, e = g.segment.start.to_sec(), g.segment.end.to_sec()
        truth, ok = board.add_classification(s, e, g.label, g.valid, rospy.get_time())
        if not g.valid:
            what = f'NOT CLASSIFIED ({g.error})'
        else:
            what = f'{g.label:<12s} {100 * g.confidence:5.1f} %'
        print(f'segment {g.segment.id:3d} [{s:8.2f}, {e:8.2f}] s  {what}  truth {truth or "(none: spurious)":<12s} '
              f'{"ok" if ok else "WRONG" if truth else ""}  {g.processing_ms:.2f} ms', flush=True)

    def on_recorded(g):
        board.add_recorded(g.segment.start.to_sec(), g.segment.end.to_sec(), g.label, g.valid)

    def report():
        if state['done']:
            return
        state['done'] = True
        s = board.summary()
        print(f"playback: {s['segments']} classified segments, {s['matched']} on a performed gesture "
              f"({s['spurious']} spurious); accuracy {s['correct']}/{s['matched']} = {100 * s['accuracy']:.1f} %; "
              f"{s['missed']} of {s['executions']} performed gestures never classified", flush=True)
        if s['recorded']:
            print(f"playback: reproduced {s['reproduced']} of {s['recorded']} classifications recorded during the "
                  f"experiment ({s['recorded_missing']} without a played-back segment)", flush=True)

    rospy.Subscriber('/primitive_events', PrimitiveEvent, on_event, queue_size=100)
    rospy.Subscriber(cfg['gesture_topic'], GestureClassification, on_gesture, queue_size=100)
    rospy.Subscriber(cfg['recorded_topic'], GestureClassification, on_recorded,
                     queue_size=100)
    rospy.on_shutdown(report)
    while not rospy.is_shutdown():
        time.sleep(0.2)
        now = rospy.get_time()
        if now != state['last_clock']:
            state['last_clock'], state['last_change'] = now, time.monotonic()
        elif now > 0 and time.monotonic() - state['last_change'] > idle_s:
            report()
            rospy.signal_shutdown('bag finished')
