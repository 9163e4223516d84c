#!/usr/bin/python3
"""rostest: the simulator's tf tree follows REP 105/120 as a real NAO's does. Each robot has <r>/base_link, fixed to
its torso (nao_description's base_link_fixedjoint) above <r>/base_footprint, which <r>/odom -> <r>/base_footprint
moves (the odometry; hit's approach shows in it); the fixed joints are on /tf_static (latched, once) and never on
/tf; roswtf's online checks report no error, and tf's own roswtf rules (re-parenting, cycles, multiple
authority) find none in what /tf carries.

Every wait is for an observable condition under a generous wall-clock deadline; what is asserted is what the
messages say, never how fast they came."""
import os
import subprocess
import tempfile
import threading
import unittest

import actionlib
import rospy
import tf2_ros
from gesture_learning.msg import ExecutePrimitiveAction, ExecutePrimitiveGoal
from gesture_learning.ros import rostest_runner
from gesture_learning.ros.rostest_runner import wait_until
from tf2_msgs.msg import TFMessage

ROBOTS = ('demonstrator', 'learner')
# the fixed joints of urdf/nao.urdf (child frames) and the static world -> odom
FIXED = ('odom', 'base_link', 'torso', 'CameraTop_frame', 'CameraTop_optical_frame', 'l_leg', 'r_leg')
TORSO_Z = 0.333



class SimFrames(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('test_sim_frames')
        cls.lock = threading.Lock()
        cls.static, cls.dynamic, cls.tf_msgs = {}, {}, []
        cls.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(60))
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        cls.sub_static = rospy.Subscriber('/tf_static', TFMessage, cls.on_static, queue_size=100)
        cls.sub_tf = rospy.Subscriber('/tf', TFMessage, cls.on_tf, queue_size=1000)

    @classmethod
    def on_static(cls, msg):
        with cls.lock:
            for t in msg.transforms:
                cls.static.setdefault(t.child_frame_id, []).append(t.header.frame_id)

    @classmethod
    def on_tf(cls, msg):
        with cls.lock:   # as tf's roswtf plugin records them: message, receipt time, publisher
            cls.tf_msgs.append((msg, rospy.get_rostime(), msg._connection_header['callerid']))
            for t in msg.transforms:
                cls.dynamic.setdefault(t.child_frame_id, set()).add(t.header.frame_id)

    def lookup(self, target, source, stamp=rospy.Time(0)):
        return self.buffer.lookup_transform(target, source, stamp, rospy.Duration(30))

    def test_base_link_of_both_robots(self):
        for r in ROBOTS:
            self.lookup('world', f'{r}/base_link')   # the recognised-gesture marker's frame resolves
            up = self.lookup(f'{r}/base_footprint', f'{r}/base_link').transform
            self.assertAlmostEqual(up.translation.z, TORSO_Z, places=6)
            self.assertAlmostEqual(abs(up.rotation.w), 1.0, places=9)
            torso = self.lookup(f'{r}/base_link', f'{r}/torso').transform   # nao_description: base_link == torso
            self.assertAlmostEqual(abs(torso.translation.x) + abs(torso.translation.y) + abs(torso.translation.z), 0, 9)
            self.assertAlmostEqual(abs(torso.rotation.w), 1.0, places=9)

    def test_fixed_joints_on_tf_static_only(self):
        wanted = {f'{r}/{f}' for r in ROBOTS for f in FIXED}
        wait_until(lambda: wanted <= set(self.static), 30, f'/tf_static with {sorted(wanted)}')
        with self.lock:
            self.assertEqual(self.static[f'{ROBOTS[0]}/base_link'], [f'{ROBOTS[0]}/base_footprint'])
            self.assertEqual(self.static[f'{ROBOTS[1]}/odom'], ['world'])
        # once: a latched /tf_static is sent one time, so a late subscriber gets one message, not one per frame
        wait_until(lambda: len(self.tf_msgs) >= 60, 60, '60 /tf messages')
        with self.lock:
            self.assertTrue(all(len(parents) == 1 for parents in self.static.values()), self.static)
            repeated = wanted & set(self.dynamic)
            moving = dict(self.dynamic)
        self.assertEqual(repeated, set(), 'fixed joints republished on /tf')
        for r in ROBOTS:   # the moving joints, and the odometry as one transform
            self.assertEqual(moving[f'{r}/base_footprint'], {f'{r}/odom'})
            self.assertEqual(moving[f'{r}/Neck'], {f'{r}/torso'})
            self.assertEqual(moving[f'{r}/l_gripper'], {f'{r}/l_wrist'})
            for sim_only in ('base_x_link', 'base_y_link'):
                self.assertNotIn(f'{r}/{sim_only}', moving)

    def test_odometry_moves_with_the_approach(self):
        client = actionlib.SimpleActionClient('/demonstrator/execute_primitive', ExecutePrimitiveAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60)))
        client.send_goal(ExecutePrimitiveGoal(name='hit', seed=1, perturb=False))
        self.assertTrue(client.wait_for_result(rospy.Duration(120)))
        result = client.get_result()
        self.assertTrue(result.success, result.message)
        # hit walks 0.25 m forward by its last waypoint (1.5 s after the start) and back during its return
        at_peak = result.start + rospy.Duration(1.5)
        peak = self.lookup('demonstrator/odom', 'demonstrator/base_footprint', at_peak).transform.translation
        self.assertGreater(peak.x, 0.2)
        self.assertLess(peak.x, 0.3)
        self.assertAlmostEqual(peak.z, 0.0, places=9)
        back = self.lookup('demonstrator/odom', 'demonstrator/base_footprint', result.end).transform.translation
        self.assertLess(abs(back.x), 0.01)

    def test_roswtf_online_reports_no_error(self):
        wait_until(lambda: len(self.tf_msgs) >= 10, 60, '10 /tf messages')
        # cwd outside any package: the package checks of Debian's roswtf need ROS_ROOT, which Debian does not set
        with tempfile.TemporaryDirectory() as cwd:
            r = subprocess.run(['roswtf'], cwd=cwd, capture_output=True, text=True, timeout=150)
        out = r.stdout + r.stderr
        self.assertIn('Online checks summary', out, out[-3000:])
        online = out[out.index('Online checks summary'):]
        self.assertNotIn('ERROR', online, online)

    def test_tf_roswtf_rules_find_no_error(self):
        """tf's roswtf plugin is declared in tf's package.xml, but Debian's rospkg does not list tf among the
        packages depending on roswtf, so roswtf never loads it here. Its rules run on what /tf carried instead."""
        import roswtf.context
        from roswtf.rules import error_rule, warning_rule
        from tf import tfwtf
        wait_until(lambda: len(self.tf_msgs) >= 60, 60, '60 /tf messages')
        with self.lock:
            tfwtf._msgs[:] = self.tf_msgs
        ctx = roswtf.context.WtfContext()
        for rule in tfwtf.tf_errors:
            error_rule(rule, rule[0](ctx), ctx)
        for rule in tfwtf.tf_warnings:
            warning_rule(rule, rule[0](ctx), ctx)
        self.assertEqual([e.msg for e in ctx.errors], [])
        # not asserted: its warning on stamps more than 1 s from the receipt time, which a loaded machine can trip
        self.assertFalse([w.msg for w in ctx.warnings if 'No tf messages' in w.msg or 'non-normalized' in w.msg],
                         [w.msg for w in ctx.warnings])


if __name__ == '__main__':
    rostest_runner.rosrun('gesture_learning', 'sim_frames', SimFrames)
