"""Every launch file of the package loads as a new user would start it: without ROS_HOME in the environment (roslaunch
itself falls back to ~/.ros; `$(env ROS_HOME)` would refuse to start) and with only the arguments it requires."""
import glob
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LOADER = os.path.join(ROOT, 'test', 'cpp', 'launch_nodelet_params.py')   # loads a file as roslaunch does, runs nothing
REQUIRED = {'playback.launch': ['bag:=/tmp/none.bag']}


@pytest.mark.parametrize('path', sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch'))), ids=os.path.basename)
def test_loads_without_ros_home(path):
    env = {k: v for k, v in os.environ.items() if k != 'ROS_HOME'}
    r = subprocess.run(['/usr/bin/python3', LOADER, path] + REQUIRED.get(os.path.basename(path), []),
                       capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, f'{os.path.basename(path)} does not load without ROS_HOME: {r.stderr[-600:]}'


@pytest.mark.parametrize('path', sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch'))), ids=os.path.basename)
def test_every_argument_is_documented(path):
    """`roslaunch --ros-args` shows each argument's doc=: an argument a user can set (one with a default, or a
    required one; not the value= ones a file computes for itself) says what it is."""
    import xml.etree.ElementTree as ET
    undocumented = [a.get('name') for a in ET.parse(path).getroot().iter('arg')
                    if a.get('value') is None and not (a.get('doc') or '').strip()]
    assert not undocumented, f'{os.path.basename(path)}: arguments without doc=: {undocumented}'
    env = {k: v for k, v in os.environ.items() if k != 'ROS_HOME'}
    r = subprocess.run(['roslaunch', '--ros-args', path], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0 and 'undocumented' not in r.stdout.lower(), r.stdout[-600:] + r.stderr[-600:]


@pytest.mark.parametrize('path', sorted(glob.glob(os.path.join(ROOT, 'launch', '*.launch'))), ids=os.path.basename)
def test_bags_are_compressed_and_carry_frames_and_joints(path):
    """Every rosbag a launch file records is lz4-compressed and carries what replaying it in rviz or re-deriving
    ground truth needs: /tf, /tf_static and both robots' joint states. Through record_bag, which makes the bag's
    folder first (rosbag record fails on a missing one)."""
    import xml.etree.ElementTree as ET
    for node in ET.parse(path).getroot().iter('node'):
        if (node.get('pkg'), node.get('type')) in (('rosbag', 'record'), ('gesture_learning', 'record_bag')):
            args = node.get('args', '').split()
            missing = [t for t in ('--lz4', '/tf', '/tf_static', '/learner/joint_states', '/demonstrator/joint_states')
                       if t not in args]
            assert not missing, f'{os.path.basename(path)}: recorder {node.get("name")} lacks {missing}'


def test_record_bag_makes_the_folder_rosbag_would_not(tmp_path):
    """record_bag creates the -O file's folder, then is rosbag record (here asked for its --help, which exits)."""
    folder = tmp_path / 'results' / 'run'
    r = subprocess.run(['/usr/bin/python3', os.path.join(ROOT, 'scripts', 'record_bag'), '-O',
                        str(folder / 'x.bag'), '--help'], capture_output=True, text=True, timeout=60)
    assert folder.is_dir()
    assert 'rosbag record' in r.stdout + r.stderr, r.stdout + r.stderr
