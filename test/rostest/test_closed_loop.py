#!/usr/bin/python3
"""rostest of the integrated loop: for every interaction, in simulated time, the demonstrator's gesture ends, the
learner recognises it, the learner's reaction starts, the demonstrator lights green or red, and the learner's
table is updated; a green moves the executed reaction of the perceived gesture's row up, a red moves it down."""
import os
import threading
import time
import unittest

import rospy
from gesture_learning.ros import rostest_runner

from gesture_learning.msg import ConfidenceTable, GestureClassification, Interaction, PrimitiveEvent

PKG = 'gesture_learning'


class Recorder:
    def __init__(self):
        self.lock = threading.Lock()
        self.events, self.recognitions, self.interactions, self.tables = [], [], [], []
        rospy.Subscriber('/primitive_events', PrimitiveEvent, self.add(self.events), queue_size=100)
        rospy.Subscriber('/learner/gesture', GestureClassification, self.add(self.recognitions), queue_size=50)
        rospy.Subscriber('/experiment/interaction', Interaction, self.add(self.interactions), queue_size=50)
        rospy.Subscriber('/learner/confidence_table', ConfidenceTable, self.add(self.tables), queue_size=50)

    def add(self, store):
        def callback(msg):
            with self.lock:
                store.append((rospy.get_rostime(), msg))  # arrival, simulated time
        return callback


class ClosedLoop(unittest.TestCase):
    def test_interactions_happen_in_order_and_the_table_moves_the_right_way(self):
        n = rospy.get_param('~interactions', 4)
        rec = Recorder()
        # wall time: before the perception nodelets are up the simulator runs unthrottled, so simulated time
        # says nothing about how long the run has had
        deadline = time.time() + 200.0
        while not rospy.is_shutdown():
            with rec.lock:
                done = len(rec.interactions) >= n and rec.tables and rec.tables[-1][1].updates >= n
            if done or time.time() > deadline:
                break
            time.sleep(0.2)
        with rec.lock:
            interactions = [m for _, m in rec.interactions]
            tables = list(rec.tables)
            events = [m for _, m in rec.events]
            recognitions = list(rec.recognitions)
        self.assertGreaterEqual(len(interactions), n, 'too few interactions finished')
        self.assertGreaterEqual(tables[-1][1].updates, n, 'the learner did not update after every light')

        checked = 0
        for k, it in enumerate(interactions[:n], start=1):
            where = f'interaction {k}'
            self.assertEqual(it.index, k, where)
            # the demonstrator's gesture bracketed by ground truth
            shown = [e for e in events if e.robot == 'demonstrator' and e.primitive == it.gesture and
                     e.phase == PrimitiveEvent.ENDED and abs((e.header.stamp - it.gesture_end).to_sec()) < 0.05]
            self.assertTrue(shown, f'{where}: no ground-truth end of {it.gesture}')
            # the learner recognised a gesture that overlaps it, after it ended
            seen = [r for _, r in recognitions if r.valid and r.segment.end > it.gesture_start and
                    r.segment.start < it.gesture_end and r.header.stamp >= it.gesture_start]
            self.assertTrue(seen, f'{where}: the learner recognised nothing during {it.gesture}')
            recognition = seen[0]
            # its reaction started after the recognition, and the light came after the reaction
            # (it may start while the demonstrator settles into its rest pose, a little before the gesture's end)
            reactions = [e for e in events if e.robot == 'learner' and e.phase == PrimitiveEvent.STARTED and
                         e.header.stamp >= it.gesture_start and e.header.stamp <= it.header.stamp]
            self.assertTrue(reactions, f'{where}: no reaction between the gesture and the light')
            reaction = reactions[0]
            self.assertLessEqual(recognition.header.stamp, reaction.header.stamp + rospy.Duration(0.05), where)
            ended = [e for e in events if e.robot == 'learner' and e.phase == PrimitiveEvent.ENDED and
                     e.execution_id == reaction.execution_id]
            # The demonstrator judges when its segmenter sees the reaction end, which happens as the return to rest
            # eases out: up to a few frames before the primitive's formal end, never long before it.
            self.assertTrue(ended and ended[0].header.stamp <= it.header.stamp + rospy.Duration(0.3),
                            f'{where}: light before the reaction ended')
            # the table update that followed this light moved the executed reaction of the perceived row (the
            # table is latched: a test that starts late may miss the tables before its first one)
            after = [t for stamp, t in tables if t.updates == k]
            before = [t for stamp, t in tables if t.updates == k - 1]
            self.assertTrue(after, f'{where}: no table after update {k}')
            if not before:
                continue
            checked += 1
            t0, t1 = before[-1], after[0]
            row, col = t1.gestures.index(recognition.label), t1.reactions.index(reaction.primitive)
            i = row * len(t1.reactions) + col
            change = t1.values[i] - t0.values[i]
            if it.right:
                self.assertGreater(change, 0, f'{where}: green for {reaction.primitive} but its value fell')
            else:
                self.assertLess(change, 0, f'{where}: red for {reaction.primitive} but its value rose')
        self.assertGreaterEqual(checked, n - 1, 'too few consecutive tables seen to check the updates')

    def test_the_demonstrator_pipeline_runs_in_the_manager_it_was_given(self):
        # Two hosts are emulated as two managers (and two namespaces) on one host: the demonstrator's perception and
        # recognition must live in their own manager, the learner's in the shared one.
        manager = rospy.get_param('~demonstrator_manager', '')
        if not manager:
            self.skipTest('one manager for both robots in this launch')
        from nodelet.srv import NodeletList
        loaded = {}
        for name in (manager, rospy.get_param('~manager', 'experiment_manager')):
            rospy.wait_for_service(f'/{name}/list', timeout=60)
            loaded[name] = set(rospy.ServiceProxy(f'/{name}/list', NodeletList)().nodelets)
        self.assertEqual(loaded[manager], {'/demonstrator/perception', '/demonstrator/recognition'}, loaded)
        self.assertTrue({'/learner/perception', '/learner/recognition'} <= loaded['experiment_manager'], loaded)


if __name__ == '__main__':
    rospy.init_node('test_closed_loop')
    rostest_runner.rosrun(PKG, 'closed_loop', ClosedLoop)
