"""Makes one simulated robot perform every gesture of a gesture set, trial after trial, for recording datasets.

The order is shuffled per round from the seed, so classes interleave in the recording; every execution gets its own
perturbation seed (thesis: uniform +-2 cm per waypoint coordinate).

A recording that cannot work ends at once with a FATAL line (required in record_gestures.launch, so the launch
ends): no simulator within ~server_timeout_s, or a primitives file without the set's primitives or with one
longer than ~longest_primitive_s. An execution still running ~primitive_overrun_s past its expected duration is
cancelled and counted as failed, so one stuck primitive does not stall the recording."""
import random
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus

from gesture_learning.experiment.demonstrator import ExperimentConfigError, load_gesture_set
from gesture_learning.msg import ExecutePrimitiveAction, ExecutePrimitiveGoal
from gesture_learning.recognition.settings import PERFORMER, PERFORMER_WIRING
from gesture_learning.ros.demonstrator_bridge import PrimitiveDeadlines, check_primitives, wait_for_action_server
from gesture_learning.settings import SettingsError


def schedule(primitives, trials, seed):
    """[(round, primitive)] with each round a seeded shuffle of all primitives."""
    rng = random.Random(seed)
    order = []
    for t in range(trials):
        names = list(primitives)
        rng.shuffle(names)
        order += [(t, n) for n in names]
    return order


def run():
    p = rospy.get_param('~')
    try:
        cfg = PERFORMER.read(p, f'ROS parameters under {rospy.resolve_name("~")}', ignore=PERFORMER_WIRING)
    except SettingsError as e:
        rospy.logfatal(f'performer: {e}')
        raise SystemExit(2)
    try:
        spec = load_gesture_set(p['gesture_set_file'])
    except KeyError:
        rospy.logfatal('performer: parameter ~gesture_set_file is required')
        raise SystemExit(2)
    except ExperimentConfigError as e:
        rospy.logfatal(f'performer: {e}')
        raise SystemExit(2)
    what = cfg['perform']
    if not isinstance(spec.get(what), list):
        rospy.logfatal(f"performer: ~perform is '{what}'; the gesture set {p['gesture_set_file']} has no such list")
        raise SystemExit(2)
    trials, seed, pause, perturb = cfg['trials'], cfg['seed'], cfg['pause'], cfg['perturb']
    server_timeout, longest, overrun = cfg['server_timeout_s'], cfg['longest_primitive_s'], cfg['primitive_overrun_s']
    primitives_file = str(p.get('primitives_file', ''))
    deadlines = None
    if primitives_file:
        bad = check_primitives(primitives_file, spec[what] if what == 'gestures' else [],
                               spec[what] if what == 'reactions' else [], longest, '~longest_primitive_s')
        if bad:
            rospy.logfatal(f'performer: {bad}')
            raise SystemExit(2)
        deadlines = PrimitiveDeadlines(primitives_file, overrun)
    else:
        rospy.logwarn('performer: no ~primitives_file: primitives are not checked, executions not timed')
    client = actionlib.SimpleActionClient('execute_primitive', ExecutePrimitiveAction)
    rospy.loginfo(f'performer: waiting for {rospy.resolve_name("execute_primitive")} (at most {server_timeout:.0f} s wall)')
    if not wait_for_action_server(client, server_timeout):
        if rospy.is_shutdown():
            return
        rospy.logfatal(f'performer: the simulator did not start: no {rospy.resolve_name("execute_primitive")} action '
                       f'server after {server_timeout:.0f} s (wall, ~server_timeout_s)')
        raise SystemExit(1)
    watched = p.get('wait_for_subscriber')  # e.g. the recorded camera: start only once the recorder listens
    if watched:
        import rosgraph
        master = rosgraph.Master(rospy.get_name())
        rospy.loginfo(f'performer: waiting for a subscriber on {watched}')
        while not rospy.is_shutdown():
            _, subscribers, _ = master.getSystemState()
            if any(topic == watched and nodes for topic, nodes in subscribers):
                break
            rospy.sleep(0.1)
    # Every start is scheduled in simulated time (the goal's start_at), so the recording does not depend on when a
    # goal happens to reach the simulator: the first at ~first_start (an idle start, in which background models and
    # segmentation settle), each next one `pause` after the previous one ended.
    first_start = cfg['first_start']
    start = rospy.Time.now().to_sec() + pause
    if start > first_start:
        rospy.logwarn(f'performer: ready at t={start - pause:.2f} s, too late to start at ~first_start={first_start} '
                      f's: this recording starts later and will not repeat another frame for frame')
    start = max(start, first_start)
    order = schedule(spec[what], trials, seed)
    failures = 0
    for k, (t, name) in enumerate(order, start=1):
        if rospy.is_shutdown():
            return
        client.send_goal(ExecutePrimitiveGoal(name=name, seed=seed * 100003 + k, perturb=perturb,
                                              start_at=rospy.Time(start)))
        # from its start_at, the execution may take its expected duration + ~primitive_overrun_s; then cancelled
        deadline = deadlines.deadline_s(name) if deadlines else None
        if deadline is None:
            client.wait_for_result()
        elif not client.wait_for_result(rospy.Duration(max(0.0, start - rospy.Time.now().to_sec()) + deadline)):
            client.cancel_goal()
            rospy.logerr(f'performer: {name} still running {deadline:.1f} s (simulated) after its start_at, past its '
                         f'expected duration + ~primitive_overrun_s: cancelled it')
            client.wait_for_result(rospy.Duration(overrun))
        result = client.get_result()
        ok = client.get_state() == GoalStatus.SUCCEEDED and result is not None and result.success
        failures += not ok
        rospy.loginfo(f'performer: [{k}/{len(order)}] trial {t + 1} {name}: {"ok" if ok else "FAILED " + client.get_goal_status_text()}')
        if ok and result.start.to_sec() > start + 0.01:
            rospy.logwarn(f'performer: {name} started {result.start.to_sec() - start:.3f} s after its start_at (the '
                          f'goal arrived late: a loaded machine); from here the recording differs from another')
        start = (result.end.to_sec() if ok else rospy.Time.now().to_sec()) + pause
        # Let the finished goal's last status messages arrive before the next goal replaces it in the client (else
        # actionlib logs "a transition callback on a goal handle that we're not tracking"); the start is scheduled,
        # so this only shortens the head start the goal has before it is due, to 0.6 of the pause.
        rospy.sleep(0.4 * pause)
    rospy.sleep(max(0.0, start - rospy.Time.now().to_sec()))  # the last execution's stillness, as after the others
    rospy.loginfo(f'performer: done, {len(order)} executions, {failures} failed')
    if cfg['shutdown_when_done']:
        # The recorder is another process and may lag behind (a loaded machine): give it wall time to write the
        # last images and events before the launch shuts down, or the last executions lose their ENDED events.
        time.sleep(cfg['drain_s'])
        rospy.signal_shutdown('all gestures performed')
