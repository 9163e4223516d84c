"""export_primitive prints a primitive as a trajectory_msgs/JointTrajectory in rostopic-echo YAML that the message
class reads back (what `rostopic pub -f` does); an unknown primitive is a clear error with a non-zero exit."""
import subprocess

import yaml

from package_tools import built_tool


def run(*args):
    return subprocess.run([built_tool('export_primitive'), *args], capture_output=True, text=True, timeout=120)


def test_hit_is_a_joint_trajectory_the_message_reads_back():
    r = run('hit')
    assert r.returncode == 0, r.stderr
    docs = [d for d in yaml.safe_load_all(r.stdout) if d]
    assert len(docs) == 1
    doc = docs[0]
    assert doc['joint_names'][:4] == ['LShoulderPitch', 'LShoulderRoll', 'LElbowYaw', 'LElbowRoll']
    times = [p['time_from_start']['secs'] + 1e-9 * p['time_from_start']['nsecs'] for p in doc['points']]
    assert times[0] == 0 and all(b > a for a, b in zip(times, times[1:]))
    assert abs(times[-1] - 2.5) < 1e-6           # hit: last waypoint at 1.5 s, 1 s back to the rest posture
    assert doc['points'][0]['positions'] == doc['points'][-1]['positions']
    assert 'base' in r.stderr                     # the approach is walking, not joints: said, not silently dropped
    genpy = __import__('genpy')
    from trajectory_msgs.msg import JointTrajectory
    msg = JointTrajectory()
    genpy.message.fill_message_args(msg, [doc])
    assert len(msg.points) == len(times) and msg.points[-1].time_from_start.to_sec() == times[-1]


def test_unknown_primitive_is_a_clear_error():
    r = run('no_such_gesture')
    assert r.returncode == 1
    assert "unknown primitive 'no_such_gesture'" in r.stderr and 'hit' in r.stderr
    assert r.stdout == ''


def test_bad_usage_exits_2():
    assert run().returncode == 2
    assert run('hit', '--sample-period', 'soon').returncode == 2
