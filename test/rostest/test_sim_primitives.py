#!/usr/bin/python3
"""rostest: each primitive of config/primitives.yaml runs through the simulator's ExecutePrimitive action and
succeeds; its PrimitiveEvent STARTED/ENDED pair brackets the action's [start, end]; a second goal while one runs,
an unknown primitive and a bad LED colour get clear refusals; a goal with a start_at ahead starts then; the
simulator keeps running throughout.

Nothing here depends on how fast the machine is: every wait is for an observable condition (a connection, a goal
state, an event on the topic) under a wall-clock deadline, and what is asserted is a simulated-time fact (the
step a goal started at, what the simulator said when it refused a goal), never that something happened within a
wall-clock window."""
import os
import threading
import unittest

import actionlib
import rospy
from gesture_learning.ros import rostest_runner
from gesture_learning.ros.rostest_runner import wait_until
import yaml
from actionlib_msgs.msg import GoalStatus
from gesture_learning.msg import ExecutePrimitiveAction, ExecutePrimitiveGoal, PrimitiveEvent
from gesture_learning.srv import SetLeds
from rosgraph_msgs.msg import Clock

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HALF_STEP = 0.5 / 120 + 1e-6   # s (simulated): a scheduled goal starts at the physics step nearest its start_at
# A primitive that outlasts the test (1000 s simulated, over 4 min of wall time at the test's real-time factor 4):
# while it runs the robot is busy whatever the machine's load, so a goal sent meanwhile must be refused.
LONG_PRIMITIVE = ('  statue:\n    role: gesture\n    tracks:\n      - effector: LArm\n        waypoints:\n'
                  '          - {t: 1000.0, xyz: [0.0, 0.0, 0.02]}\n')



class SimPrimitives(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_sim_primitives')
        cls.events = []
        cls.lock = threading.Lock()
        cls.sub = rospy.Subscriber('/primitive_events', PrimitiveEvent, cls.on_event, queue_size=100)
        cls.clients = {}
        for robot in ('demonstrator', 'learner'):
            c = actionlib.SimpleActionClient(f'/{robot}/execute_primitive', ExecutePrimitiveAction)
            assert c.wait_for_server(rospy.Duration(30)), f'no action server for {robot}'
            cls.clients[robot] = c
        with open(os.path.join(ROOT, 'config', 'primitives.yaml')) as f:
            cls.primitives = yaml.safe_load(f)['primitives']

    @classmethod
    def on_event(cls, msg):
        with cls.lock:
            cls.events.append(msg)

    def events_of(self, robot, execution_id):
        with self.lock:
            return [e for e in self.events if e.robot == robot and e.execution_id == execution_id]

    def wait_for_event(self, robot, primitive, seed, phase):
        """The first event of that execution, once it has arrived on /primitive_events. The simulator publishes the
        events of a step before it sets the goal's result, but on another topic, so the result may come first."""
        def found():
            with self.lock:
                return next((e for e in self.events if e.robot == robot and e.primitive == primitive and
                             e.seed == seed and e.phase == phase), None)
        return wait_until(found, 10, f'{robot} {primitive} seed {seed}: event {phase}')

    def client(self, robot):
        """A new action client, returned once it is connected to the simulator's server: a goal sent before that
        may be lost or arrive late."""
        c = actionlib.SimpleActionClient(f'/{robot}/execute_primitive', ExecutePrimitiveAction)
        self.assertTrue(c.wait_for_server(rospy.Duration(10)), f'second client for {robot}: no server')
        return c

    def run_goal(self, robot, name, seed=1, perturb=True):
        c = self.clients[robot]
        c.send_goal(ExecutePrimitiveGoal(name=name, seed=seed, perturb=perturb))
        self.assertTrue(c.wait_for_result(rospy.Duration(30)), f'{name}: no result')
        return c.get_state(), c.get_result()

    def test_1_every_primitive_succeeds_and_events_bracket_it(self):
        for i, (name, spec) in enumerate(sorted(self.primitives.items())):
            robot = 'learner' if spec['role'] == 'reaction' else 'demonstrator'
            state, result = self.run_goal(robot, name, seed=i)
            self.assertEqual(state, GoalStatus.SUCCEEDED, f'{name}: {result.message if result else None}')
            self.assertTrue(result.success, result.message)
            self.assertGreater(result.duration.to_sec(), 0.5, name)
            self.wait_for_event(robot, name, i, PrimitiveEvent.ENDED)
            with self.lock:
                mine = [e for e in self.events if e.robot == robot and e.primitive == name]
            started = [e for e in mine if e.phase == PrimitiveEvent.STARTED]
            ended = [e for e in mine if e.phase == PrimitiveEvent.ENDED]
            self.assertEqual(len(started), 1, name)
            self.assertEqual(len(ended), 1, name)
            self.assertEqual(started[0].execution_id, ended[0].execution_id)
            self.assertEqual(started[0].seed, i)
            self.assertEqual(ended[0].seed, i)
            self.assertTrue(ended[0].success)
            self.assertLessEqual(started[0].header.stamp, result.start)
            self.assertGreaterEqual(ended[0].header.stamp, result.end)
            self.assertAlmostEqual((ended[0].header.stamp - started[0].header.stamp).to_sec(),
                                   result.duration.to_sec(), delta=0.02)
        # One publisher, one connection: events arrive in order, so once the last primitive's ENDED is in, a
        # duplicate event of any earlier execution would be in too.
        with self.lock:
            counts = {}
            for e in self.events:
                if e.primitive in self.primitives:
                    key = (e.robot, e.primitive, e.phase)
                    counts[key] = counts.get(key, 0) + 1
        self.assertEqual(set(counts.values()), {1}, counts)

    def test_2_second_goal_while_running_is_rejected(self):
        """A goal while another runs is refused, and the running one goes on. The running one is a primitive that
        outlasts the test (written into the private primitives copy, which the simulator re-reads), so the second
        goal arrives while it runs however long it takes to get there; it is cancelled at the end."""
        path = rospy.get_param('~primitives_file')
        with open(path) as f:
            good = f.read()
        first = self.clients['demonstrator']
        second = self.client('demonstrator')   # connected before anything is sent
        progress = []
        try:
            with open(path, 'w') as f:
                f.write(good + LONG_PRIMITIVE)
            first.send_goal(ExecutePrimitiveGoal(name='statue', seed=3, perturb=False),
                            feedback_cb=lambda fb: progress.append(fb.progress))
            wait_until(lambda: first.get_state() == GoalStatus.ACTIVE, 10, 'statue goal active')
            second.send_goal(ExecutePrimitiveGoal(name='hit', seed=4, perturb=False))
            self.assertTrue(second.wait_for_result(rospy.Duration(10)))
            self.assertEqual(second.get_state(), GoalStatus.REJECTED)
            self.assertIn("already executing 'statue'", second.get_result().message)
            # the running goal is not disturbed: still active, and its feedback keeps coming
            seen = len(progress)
            wait_until(lambda: len(progress) > seen + 2, 10, 'statue feedback after the rejection')
            self.assertEqual(first.get_state(), GoalStatus.ACTIVE, 'the running goal is not disturbed')
            first.cancel_goal()
            self.assertTrue(first.wait_for_result(rospy.Duration(10)))
            self.assertEqual(first.get_state(), GoalStatus.PREEMPTED)
            self.assertEqual(first.get_result().message, 'canceled by the client')
        finally:
            with open(path, 'w') as f:
                f.write(good)
        # the robot takes the next goal at once
        state, result = self.run_goal('demonstrator', 'hug', seed=9, perturb=False)
        self.assertEqual(state, GoalStatus.SUCCEEDED, result.message)

    def test_3_unknown_primitive_and_bad_led_colour(self):
        state, result = self.run_goal('learner', 'moonwalk')
        self.assertEqual(state, GoalStatus.REJECTED)
        self.assertIn("unknown primitive 'moonwalk'", result.message)
        set_leds = rospy.ServiceProxy('/demonstrator/set_leds', SetLeds)
        set_leds.wait_for_service(10)
        bad = set_leds(colour=17, duration=rospy.Duration(1))
        self.assertFalse(bad.success)
        self.assertIn('unknown colour', bad.message)
        self.assertTrue(set_leds(colour=2, duration=rospy.Duration(1)).success)
        # still running: the clock advances and a primitive still works
        t0 = rospy.wait_for_message('/clock', Clock, timeout=10).clock
        state, result = self.run_goal('learner', 'evade', perturb=False)
        self.assertEqual(state, GoalStatus.SUCCEEDED, result.message)
        t1 = rospy.wait_for_message('/clock', Clock, timeout=10).clock
        self.assertGreater(t1, t0)

    def test_4_edited_primitives_file_is_reloaded_or_refused(self):
        path = rospy.get_param('~primitives_file')
        with open(path) as f:
            good = f.read()
        try:
            with open(path, 'w') as f:
                f.write(good.replace('primitives:', 'primitives: [', 1))   # malformed YAML
            state, result = self.run_goal('learner', 'evade', perturb=False)
            self.assertEqual(state, GoalStatus.REJECTED)
            self.assertIn(path, result.message)
            self.assertIn('goal refused until the file is fixed', result.message)
            with open(path, 'w') as f:
                f.write(good + '  shrug:\n    role: reaction\n    tracks:\n      - effector: LArm\n'
                        '        waypoints:\n          - {t: 0.4, xyz: [0.0, 0.0, 0.03]}\n')
            state, result = self.run_goal('learner', 'shrug', perturb=False)
            self.assertEqual(state, GoalStatus.SUCCEEDED, result.message)
        finally:
            with open(path, 'w') as f:
                f.write(good)

    def test_5_a_scheduled_goal_starts_at_its_start_at_not_when_it_arrives(self):
        """start_at ahead: accepted at once, started at the physics step nearest start_at (1/120 s), whatever the
        wall-clock delay of the goal; a second goal meanwhile is refused, a cancel before the start stops it."""
        c = self.clients['learner']
        # The start: what the simulator says when it accepts the goal tells whether it arrived before its start_at
        # ("scheduled ...") or after it ("executing ...", started at once: nothing about scheduling shown). A
        # loaded machine may deliver it late; the head start then doubles, up to 64 s simulated.
        lead, seed = 2.0, 1050   # seeds above test_1's (one per primitive) and the others'
        while True:
            accepted = []   # the simulator's text when it accepted the goal (replaced by the result's at the end)
            start_at = rospy.wait_for_message('/clock', Clock, timeout=10).clock + rospy.Duration(lead)
            c.send_goal(ExecutePrimitiveGoal(name='evade', seed=seed, perturb=False, start_at=start_at),
                        active_cb=lambda: accepted.append(c.get_goal_status_text()))
            self.assertTrue(c.wait_for_result(rospy.Duration(60)))
            self.assertEqual(c.get_state(), GoalStatus.SUCCEEDED, c.get_result().message)
            if (accepted and accepted[0].startswith('scheduled')) or lead >= 64:
                break
            lead, seed = 2 * lead, seed + 1
        self.assertTrue(accepted and accepted[0].startswith('scheduled evade at t='),
                        f'the goal reached the simulator after its start_at at every head start up to {lead:.0f} s '
                        f'simulated ({accepted})')
        self.assertAlmostEqual(c.get_result().start.to_sec(), start_at.to_sec(), delta=HALF_STEP)
        started = self.wait_for_event('learner', 'evade', seed, PrimitiveEvent.STARTED)
        self.assertAlmostEqual(started.header.stamp.to_sec(), start_at.to_sec(), delta=HALF_STEP)
        self.wait_for_event('learner', 'evade', seed, PrimitiveEvent.ENDED)
        with self.lock:
            self.assertEqual(len([e for e in self.events if e.robot == 'learner' and e.seed == seed]), 2)

        # Refused meanwhile, and canceled before its start: the start is far beyond the test (1000 s simulated), so
        # the goal is still waiting when the other goal and the cancel arrive, however late they are.
        other = self.client('learner')
        later = rospy.wait_for_message('/clock', Clock, timeout=10).clock + rospy.Duration(1000.0)
        c.send_goal(ExecutePrimitiveGoal(name='block', seed=1007, perturb=False, start_at=later))
        wait_until(lambda: c.get_state() == GoalStatus.ACTIVE, 10, 'scheduled block goal accepted')
        self.assertTrue(c.get_goal_status_text().startswith('scheduled block at t='), c.get_goal_status_text())
        other.send_goal(ExecutePrimitiveGoal(name='evade', seed=1006, perturb=False))
        self.assertTrue(other.wait_for_result(rospy.Duration(10)))
        self.assertEqual(other.get_state(), GoalStatus.REJECTED)
        self.assertIn("'block' scheduled at t=", other.get_result().message)
        c.cancel_goal()
        self.assertTrue(c.wait_for_result(rospy.Duration(10)))
        self.assertEqual(c.get_state(), GoalStatus.PREEMPTED)
        self.assertIn('before its start', c.get_result().message)
        state, result = self.run_goal('learner', 'block', seed=1008, perturb=False)
        self.assertEqual(state, GoalStatus.SUCCEEDED, result.message)
        # neither the refused nor the canceled goal ever started: events arrive in order, so once seed 1008's ENDED
        # is in, any event of theirs would be too
        self.wait_for_event('learner', 'block', 1008, PrimitiveEvent.ENDED)
        with self.lock:
            self.assertFalse([e for e in self.events if e.robot == 'learner' and e.seed in (1006, 1007)])


if __name__ == '__main__':
    rostest_runner.rosrun('gesture_learning', 'sim_primitives', SimPrimitives)
