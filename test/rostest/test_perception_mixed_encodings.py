#!/usr/bin/python3
"""rostest of mixed image encodings at manager level (issue #20, point 6).

A Perception nodelet in a nodelet manager is fed an rgb8 stream (a figure moving over a seeded random background,
at the working width so no resize hides the aliasing) with mono8, bgra8 and 16UC1 frames interleaved. Frames go
in lockstep: the next is published only once the graph of the last one arrived, so none is dropped by the
nodelet's queue and every odd frame is followed by a colour frame (the transition that used to write into a
freed message). Checks: every supported frame (rgb8, mono8, bgra8) gives a feature graph with its stamp; a 16UC1
frame gives none but a logged error; the manager keeps its pid and still answers /<manager>/list with perception
loaded. (With the code before d81589d the manager died of SIGSEGV at frame 1, the first rgb8 frame after the first
mono8 one, in 3 runs of 3.)"""
import threading
import time
import unittest
import xmlrpc.client

import numpy as np
import rosgraph
import rosnode
import rospy
from nodelet.srv import NodeletList
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import Image

from gesture_learning.msg import FeatureGraph
from gesture_learning.ros import rostest_runner

PKG = 'gesture_learning'
MANAGER = '/mixed_manager'   # defaults; perception_standalone.test sets ~manager, ~image and ~cycles
IMAGE = '/camera/image_raw'
W, H = 320, 240  # = the declared working_width (perception): frames are used as they come, not resized
SEED = 20
# One cycle: each odd frame followed by colour frames. 30 cycles = 30 mono8 -> rgb8 transitions (the crash needed
# a colour frame after a mono one; heap corruption shows at some later allocation, not always the first).
CYCLE = ['mono8', 'rgb8', 'rgb8', 'bgra8', 'rgb8', '16UC1', 'rgb8', 'mono8', 'bgra8', 'rgb8']
CYCLES = 30
FRAME_S = 10.0    # wall seconds one frame's graph may take (haar on 320x240 takes tens of ms)
FRAMES_S = 120.0  # wall seconds for all 300 frames together (about 30 s on a quiet machine)


def api(node):
    uri = rosnode.get_api_uri(rosgraph.Master(rospy.get_name()), node)
    if uri is None:
        raise AssertionError(f'{node} is not registered with the master any more')
    return xmlrpc.client.ServerProxy(uri)


def pid_of(node):
    """The process id of a running node, asked through its own XML-RPC API."""
    code, _, pid = api(node).getPid(rospy.get_name())
    assert code == 1, f'{node}: getPid failed'
    return pid


def hears(node, topic):
    """Whether `node` has an open outbound connection on `topic` to this test node (from its bus info)."""
    code, _, info = api(node).getBusInfo(rospy.get_name())
    assert code == 1, f'{node}: getBusInfo failed'
    # each entry: connection id, destination caller id, direction ('o' = out), transport, topic, connected, ...
    return any(c[1] == rospy.get_name() and c[2] == 'o' and c[4] == topic and c[5] for c in info)


class Scene:
    """A bright rectangle (the 'figure') moving left and right over a fixed random background."""

    def __init__(self, rng):
        self.background = rng.integers(0, 120, size=(H, W, 3), dtype=np.uint8)
        self.k = 0

    def rgb(self):
        self.k += 1
        img = self.background.copy()
        x = 40 + (self.k * 7) % (W - 120)
        img[60:200, x:x + 40] = (230, 200, 170)
        img[80:100, x - 30:x + 70] = (230, 200, 170)  # arms, so the moving region is not a plain box
        return img


def to_msg(rgb, encoding, stamp):
    m = Image(height=H, width=W, encoding=encoding, is_bigendian=0)
    m.header.stamp = stamp
    m.header.frame_id = 'test_camera'
    if encoding == 'rgb8':
        data = rgb
    elif encoding == 'mono8':
        data = (rgb @ np.array([0.299, 0.587, 0.114])).astype(np.uint8)
    elif encoding == 'bgra8':
        data = np.dstack([rgb[:, :, ::-1], np.full((H, W), 255, np.uint8)])
    elif encoding == '16UC1':  # a depth image: cv_bridge cannot make colour of it, perception must refuse it
        data = (rgb[:, :, 0].astype(np.uint16) * 40)
    else:
        raise ValueError(encoding)
    data = np.ascontiguousarray(data)
    m.step = data.strides[0]
    m.data = data.tobytes()
    return m


class MixedEncodings(unittest.TestCase):
    def setUp(self):
        global MANAGER, CYCLES
        MANAGER = rospy.get_param('~manager', MANAGER)
        CYCLES = int(rospy.get_param('~cycles', CYCLES))
        self.cond = threading.Condition()
        self.stamps = set()     # stamps of the feature graphs received
        self.errors = []        # the manager's error log lines
        rospy.Subscriber('/features', FeatureGraph, self.on_graph, queue_size=50)
        rospy.Subscriber('/rosout', Log, self.on_log, queue_size=200)
        self.pub = rospy.Publisher(rospy.get_param('~image', IMAGE), Image, queue_size=5)

    def on_graph(self, msg):
        with self.cond:
            self.stamps.add(msg.header.stamp)
            self.cond.notify_all()

    def on_log(self, msg):
        if msg.name == MANAGER and msg.level >= Log.ERROR:
            with self.cond:
                self.errors.append(msg.msg)
                self.cond.notify_all()

    def wait(self, cond, deadline):
        with self.cond:
            while not cond() and time.time() < deadline and not rospy.is_shutdown():
                self.cond.wait(0.1)
            return cond()

    def test_odd_encodings_in_an_rgb8_stream_do_not_kill_the_manager(self):
        rng = np.random.default_rng(SEED)
        scene = Scene(rng)
        pid = pid_of(MANAGER)
        # the 16UC1 error is throttled (once per 5 s): the manager's log must reach this node before the first one
        deadline = time.time() + 10
        while not hears(MANAGER, '/rosout'):
            self.assertLess(time.time(), deadline, f'{MANAGER} never connected its /rosout to this test')
            time.sleep(0.1)
        # the first graph: re-publish until perception has subscribed and answered (start-up takes a while)
        deadline = time.time() + 30
        first = None
        while first is None:
            self.assertLess(time.time(), deadline, 'perception never published a feature graph for an rgb8 frame')
            stamp = rospy.Time.now()
            self.pub.publish(to_msg(scene.rgb(), 'rgb8', stamp))
            if self.wait(lambda: stamp in self.stamps, time.time() + 1.0):
                first = stamp
        end = time.time() + FRAMES_S
        prev_encoding = 'rgb8'
        for n in range(CYCLES * len(CYCLE)):
            encoding = CYCLE[n % len(CYCLE)]
            stamp = rospy.Time.now()
            self.pub.publish(to_msg(scene.rgb(), encoding, stamp))
            where = f'frame {n} ({encoding}, after {prev_encoding})'
            if encoding == '16UC1':
                # no graph; the error is throttled (once per 5 s), so the first one is waited for, then the
                # next colour frame's graph shows the nodelet went on
                if not any('16UC1' in e for e in self.errors):
                    self.assertTrue(self.wait(lambda: any('16UC1' in e for e in self.errors),
                                              min(end, time.time() + FRAME_S)),
                                    f'{where}: no error logged by {MANAGER}; errors {self.errors[-3:]}')
            else:
                ok = self.wait(lambda: stamp in self.stamps, min(end, time.time() + FRAME_S))
                if not ok:
                    try:
                        alive = f'manager pid now {pid_of(MANAGER)} (was {pid})'
                    except Exception as e:  # noqa: BLE001 - reporting why, whatever it is
                        alive = f'manager gone ({e})'
                    self.fail(f'{where}: no feature graph; {alive}; errors {self.errors[-3:]}')
            prev_encoding = encoding
        self.assertEqual(pid_of(MANAGER), pid, 'the nodelet manager was restarted')
        rospy.wait_for_service(f'{MANAGER}/list', 5.0)
        loaded = rospy.ServiceProxy(f'{MANAGER}/list', NodeletList)().nodelets
        self.assertIn('/perception', loaded)
        # the refused frames were reported as such (encoding named), not as a crash or a silent drop
        self.assertTrue(any('16UC1' in e and 'cannot use image' in e for e in self.errors), self.errors)


if __name__ == '__main__':
    rospy.init_node('test_perception_mixed_encodings')
    rostest_runner.rosrun(PKG, 'test_perception_mixed_encodings', MixedEncodings)
