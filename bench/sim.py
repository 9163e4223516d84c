#!/usr/bin/python3
"""Simulator benchmark.

sim.render_ms_per_frame_320x240: median ms to render one 320x240 top-camera frame (the learner watching the
    demonstrator hit, perturbed, one core), from the core tool sim_bench; target <= 6.6 ms (5x the 33 ms budget).
sim.real_time_factor: simulated s per wall s of the Simulator nodelet running as fast as it can
    (real_time_factor:=0), two robots, both cameras rendered and published at 30 Hz of simulated time, physics at
    120 Hz, every primitive run back to back on both robots through the action servers, headless; target >= 3.
    The core alone (no ROS) is reported beside it."""
import argparse
import os
import re
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ros_launch import launched  # noqa: E402
from results_file import merge, metric  # noqa: E402


def tool(*args):
    out = subprocess.run(['rosrun', 'gesture_learning', 'sim_bench', *args], capture_output=True, text=True, check=True)
    return {k: float(v) for k, v in re.findall(r'^(\w+) ([-\d.eE+]+)$', out.stdout, re.M)}


def nodelet_rtf(seconds: float):
    import actionlib
    import rospy
    import yaml
    from gesture_learning.msg import ExecutePrimitiveAction, ExecutePrimitiveGoal
    from rosgraph_msgs.msg import Clock
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    with open(os.path.join(root, 'config', 'primitives.yaml')) as f:
        prims = yaml.safe_load(f)['primitives']
    names = {'demonstrator': sorted(n for n, p in prims.items() if p['role'] == 'gesture'),
             'learner': sorted(n for n, p in prims.items() if p['role'] == 'reaction')}
    with launched('gesture_learning', 'sim.launch', ['real_time_factor:=0', 'render_unsubscribed:=true']):
        rospy.init_node('bench_sim', anonymous=True, disable_signals=True)
        clients = {}
        for robot in names:
            clients[robot] = actionlib.SimpleActionClient(f'/{robot}/execute_primitive', ExecutePrimitiveAction)
            if not clients[robot].wait_for_server(rospy.Duration(30)):
                raise RuntimeError(f'no action server for {robot}')
        stop = threading.Event()
        done = {'demonstrator': 0, 'learner': 0}

        def drive(robot):
            i = 0
            while not stop.is_set():
                clients[robot].send_goal(ExecutePrimitiveGoal(name=names[robot][i % len(names[robot])], seed=i,
                                                              perturb=True))
                clients[robot].wait_for_result(rospy.Duration(30))
                done[robot] += 1
                i += 1
        threads = [threading.Thread(target=drive, args=(r,), daemon=True) for r in names]
        for t in threads:
            t.start()
        time.sleep(1.0)
        c0 = rospy.wait_for_message('/clock', Clock, timeout=10).clock.to_sec()
        w0 = time.time()
        time.sleep(seconds)
        c1 = rospy.wait_for_message('/clock', Clock, timeout=10).clock.to_sec()
        w1 = time.time()
        stop.set()
        rospy.signal_shutdown('done')
    return (c1 - c0) / (w1 - w0), c1 - c0, done


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--frames', type=int, default=300)
    ap.add_argument('--seconds', type=float, default=15.0)
    ap.add_argument('--no-write', action='store_true')
    a = ap.parse_args()
    r = tool('render', '--frames', str(a.frames))
    rr = tool('render', '--frames', str(a.frames), '--randomise')
    core = tool('rtf', '--seconds', '30')
    rtf, sim_s, done = nodelet_rtf(a.seconds)
    print(f'[sim] render: median {r["render_ms_median"]:.2f} ms/frame (p90 {r["render_ms_p90"]:.2f}), '
          f'randomised {rr["render_ms_median"]:.2f} ms; core real-time factor {core["real_time_factor"]:.2f}; '
          f'nodelet real-time factor {rtf:.2f} ({sim_s:.1f} sim s, primitives done {done})')
    if not a.no_write:
        merge({
            'sim.render_ms_per_frame_320x240': metric(
                round(r['render_ms_median'], 3), 'ms per frame (median, 1 core)',
                'target <= 6.6 ms (5x faster than the 33 ms frame budget); Bullet rayTest needs 12-16 ms at 160x120 '
                '(docs/anchors.md)', frames=int(r['frames']), p90_ms=round(r['render_ms_p90'], 3),
                randomised_median_ms=round(rr['render_ms_median'], 3)),
            'sim.real_time_factor': metric(
                round(rtf, 2), 'simulated s per wall s',
                'target >= 3 (two robots, two cameras at 30 Hz, physics 120 Hz, primitives, headless)',
                core_without_ros=round(core['real_time_factor'], 2), simulated_seconds=round(sim_s, 1)),
        })
    ok = r['render_ms_median'] <= 6.6 and rtf >= 3
    # exit status says whether it measured, not whether the targets were met (results.json records both)
    del ok
    return 0 if rtf > 0 else 1


if __name__ == '__main__':
    sys.exit(main())
