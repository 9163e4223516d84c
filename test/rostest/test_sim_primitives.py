#!/usr/bin/python3
"""rostest: each primitive of config/primitives.yaml runs through the simulator's ExecutePrimitive action and
succeeds; its PrimitiveEvent STARTED/ENDED pair brackets the action's [start, end]; a second goal while one runs,
an unknown primitive and a bad LED colour get clear refusals; a goal with a start_at ahead starts then; the
simulator keeps running throughout."""
import os
import threading
import unittest

import actionlib
import rospy
import rostest
import yaml
from actionlib_msgs.msg import GoalStatus
from gesture_learning.msg import ExecutePrimitiveAction, ExecutePrimitiveGoal, PrimitiveEvent
from gesture_learning.srv import SetLeds
from rosgraph_msgs.msg import Clock

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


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
            rospy.sleep(0.2)  # events are published right after the step that ended the primitive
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

    def test_2_second_goal_while_running_is_rejected(self):
        first = self.clients['demonstrator']
        first.send_goal(ExecutePrimitiveGoal(name='hug', seed=3, perturb=False))
        first.wait_for_server()
        rospy.sleep(0.1)
        second = actionlib.SimpleActionClient('/demonstrator/execute_primitive', ExecutePrimitiveAction)
        self.assertTrue(second.wait_for_server(rospy.Duration(10)))
        second.send_goal(ExecutePrimitiveGoal(name='hit', seed=4, perturb=False))
        self.assertTrue(second.wait_for_result(rospy.Duration(10)))
        self.assertEqual(second.get_state(), GoalStatus.REJECTED)
        self.assertIn("already executing 'hug'", second.get_result().message)
        self.assertTrue(first.wait_for_result(rospy.Duration(30)))
        self.assertEqual(first.get_state(), GoalStatus.SUCCEEDED, 'the running goal is not disturbed')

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
        other = actionlib.SimpleActionClient('/learner/execute_primitive', ExecutePrimitiveAction)
        self.assertTrue(other.wait_for_server(rospy.Duration(10)))
        now = rospy.wait_for_message('/clock', Clock, timeout=10).clock
        start_at = now + rospy.Duration(4.0)   # 1 s of wall time at the test's real-time factor 4
        c.send_goal(ExecutePrimitiveGoal(name='evade', seed=5, perturb=False, start_at=start_at))
        rospy.sleep(0.1)
        other.send_goal(ExecutePrimitiveGoal(name='block', seed=6, perturb=False))
        self.assertTrue(other.wait_for_result(rospy.Duration(10)))
        self.assertEqual(other.get_state(), GoalStatus.REJECTED)
        self.assertIn("'evade' scheduled at t=", other.get_result().message)
        self.assertTrue(c.wait_for_result(rospy.Duration(30)))
        self.assertEqual(c.get_state(), GoalStatus.SUCCEEDED, c.get_result().message)
        self.assertAlmostEqual(c.get_result().start.to_sec(), start_at.to_sec(), delta=0.5 / 120 + 1e-6)
        rospy.sleep(0.2)
        with self.lock:
            started = [e for e in self.events if e.robot == 'learner' and e.primitive == 'evade' and e.seed == 5
                       and e.phase == PrimitiveEvent.STARTED]
        self.assertEqual(len(started), 1)
        self.assertAlmostEqual(started[0].header.stamp.to_sec(), start_at.to_sec(), delta=0.5 / 120 + 1e-6)
        # canceled before its start: never starts, and the robot takes the next goal
        later = rospy.wait_for_message('/clock', Clock, timeout=10).clock + rospy.Duration(8.0)
        c.send_goal(ExecutePrimitiveGoal(name='block', seed=7, perturb=False, start_at=later))
        rospy.sleep(0.2)
        c.cancel_goal()
        self.assertTrue(c.wait_for_result(rospy.Duration(10)))
        self.assertEqual(c.get_state(), GoalStatus.PREEMPTED)
        self.assertIn('before its start', c.get_result().message)
        state, result = self.run_goal('learner', 'block', seed=8, perturb=False)
        self.assertEqual(state, GoalStatus.SUCCEEDED, result.message)
        with self.lock:
            self.assertFalse([e for e in self.events if e.robot == 'learner' and e.seed == 7])


if __name__ == '__main__':
    rostest.rosrun('gesture_learning', 'sim_primitives', SimPrimitives)
