"""extract_dataset on a small synthetic bag (a figure that raises a block "arm" during each ground-truth execution):
oracle and motion segmentation, labels from the performer's PrimitiveEvents, byte-identical output on a second run,
clear errors for a missing bag, a wrong camera topic and a wrong performer."""
import filecmp
import os
import subprocess

import numpy as np
import pytest

from package_tools import find_tool

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOL = find_tool('extract_dataset')
rosbag = pytest.importorskip('rosbag')
rospy = pytest.importorskip('rospy')
msgs = pytest.importorskip('gesture_learning.msg')
from sensor_msgs.msg import Image  # noqa: E402

pytestmark = pytest.mark.skipif(TOOL is None, reason='extract_dataset not built (make build)')

FPS = 30.0
# (label, start s, end s) performed by the demonstrator; the learner does one thing that must not count.
EXECUTIONS = [('hit', 2.0, 3.2), ('hug', 4.5, 5.9), ('hit', 7.2, 8.4)]


def frame(t, rng):
    img = np.full((240, 320, 3), 90, np.uint8)
    img[60:200, 130:190] = (160, 150, 140)  # a still body
    for label, s, e in EXECUTIONS:
        if s <= t <= e:
            phase = (t - s) / (e - s)
            lift = int(100 * np.sin(np.pi * phase))
            x0 = 190 if label == 'hit' else 60
            img[max(10, 150 - lift):160, x0:x0 + 70] = (230, 230, 230)  # an arm swinging up and down
    img += rng.integers(0, 3, img.shape, dtype=np.uint8)  # sensor noise, seeded
    return img


def write_bag(path, camera='/learner/camera/image_raw', duration=10.0, first=0.0, with_events=True):
    """`first`: the recorder's first image (s); earlier frames are drawn (same noise after it) but not written.
    with_events False: a real camera's bag, images only."""
    rng = np.random.default_rng(7)
    with rosbag.Bag(path, 'w') as bag:
        events = []
        for k, (label, s, e) in enumerate(EXECUTIONS, start=1):
            events += [(s, 'demonstrator', label, msgs.PrimitiveEvent.STARTED, k),
                       (e, 'demonstrator', label, msgs.PrimitiveEvent.ENDED, k)]
        events += [(5.0, 'learner', 'evade', msgs.PrimitiveEvent.STARTED, 1),
                   (5.5, 'learner', 'evade', msgs.PrimitiveEvent.ENDED, 1)]
        for t, robot, label, phase, k in sorted(events) if with_events else []:
            ev = msgs.PrimitiveEvent(robot=robot, primitive=label, phase=phase, execution_id=k, success=True)
            ev.header.stamp = rospy.Time.from_sec(t)
            bag.write('/primitive_events', ev, ev.header.stamp)
        for i in range(int(duration * FPS)):
            t = i / FPS
            img = frame(t, rng)
            if t < first:
                continue
            m = Image(height=240, width=320, encoding='rgb8', step=960, data=img.tobytes())
            m.header.stamp = rospy.Time.from_sec(t)
            m.header.seq = i
            bag.write(camera, m, m.header.stamp)


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    p = str(tmp_path_factory.mktemp('bag') / 'synthetic.bag')
    write_bag(p)
    return p


def run(*args):
    return subprocess.run([TOOL, *args, '--quiet'], capture_output=True, text=True, timeout=120)


def labels(folder):
    with open(os.path.join(folder, 'labels.csv')) as f:
        rows = [line.strip().split(',') for line in f][1:]
    return rows


def same_tree(a, b):
    ca = sorted(os.path.relpath(os.path.join(d, f), a) for d, _, fs in os.walk(a) for f in fs)
    cb = sorted(os.path.relpath(os.path.join(d, f), b) for d, _, fs in os.walk(b) for f in fs)
    assert ca == cb
    _, mismatch, errors = filecmp.cmpfiles(a, b, ca, shallow=False)
    assert mismatch == [] and errors == []


def test_oracle_segmentation_labels_every_execution_and_is_byte_identical(bag, tmp_path):
    a, b = str(tmp_path / 'a'), str(tmp_path / 'b')
    for out in (a, b):
        r = run('--bag', bag, '--out', out, '--segmentation', 'oracle')
        assert r.returncode == 0, r.stderr
    rows = labels(a)
    assert [r[1] for r in rows] == ['hit', 'hug', 'hit']
    assert [r[0] for r in rows] == ['hit_000.yaml', 'hug_000.yaml', 'hit_001.yaml']
    assert os.path.exists(os.path.join(a, 'sequences', 'hug_000.yaml'))
    assert 'missed: 0' in open(os.path.join(a, 'extraction.yaml')).read()
    same_tree(a, b)


def test_motion_segmentation_finds_the_gestures(bag, tmp_path):
    out = str(tmp_path / 'm')
    r = run('--bag', bag, '--out', out, '--segmentation', 'motion')
    assert r.returncode == 0, r.stderr
    rows = labels(out)
    assert sorted(r[1] for r in rows) == ['hit', 'hit', 'hug'], r.stdout
    csv = open(os.path.join(out, 'extraction.csv')).read()
    assert csv.count(',found') == 3


def test_from_skips_the_images_before_it_so_a_later_recorder_start_gives_the_same_dataset(bag, tmp_path):
    late = str(tmp_path / 'late.bag')
    write_bag(late, first=0.5)          # the recorder subscribed half a second later
    a, b = str(tmp_path / 'a'), str(tmp_path / 'b')
    for source, out in ((bag, a), (late, b)):
        r = run('--bag', source, '--out', out, '--segmentation', 'motion', '--from', '1.0')
        assert r.returncode == 0, r.stderr
    assert sorted(r[1] for r in labels(a)) == ['hit', 'hit', 'hug'] and labels(a) == labels(b)
    for out in (a, b):
        assert f'images: {int(10.0 * FPS) - int(1.0 * FPS)}\n' in open(os.path.join(out, 'extraction.yaml')).read()
    for name in os.listdir(a):          # everything but the source bag's name is the same
        if name.endswith('.yaml') and name != 'extraction.yaml':
            assert filecmp.cmp(os.path.join(a, name), os.path.join(b, name), shallow=False), name
    assert filecmp.dircmp(os.path.join(a, 'sequences'), os.path.join(b, 'sequences')).diff_files == []
    r = run('--bag', bag, '--out', str(tmp_path / 'c'), '--from', '-1')
    assert r.returncode == 2 and '--from must be >= 0' in r.stderr


def test_a_bag_without_events_takes_its_ground_truth_from_a_segments_csv(bag, tmp_path):
    """A real camera's bag has no PrimitiveEvents (#24 point 5): --segments gives its ground truth in the bag's
    image time, and the dataset is the one the same events would give."""
    plain = str(tmp_path / 'camera_only.bag')
    write_bag(plain, with_events=False)
    segments = str(tmp_path / 'labels.csv')
    with open(segments, 'w') as f:
        f.write('start,end,label\n' + ''.join(f'{s},{e},{label}\n' for label, s, e in EXECUTIONS))
    r = run('--bag', plain, '--out', str(tmp_path / 'x'))
    assert r.returncode == 1 and '--segments CSV for a bag without them' in r.stderr, r.stderr
    a, b = str(tmp_path / 'events'), str(tmp_path / 'csv')
    for args, out in ((['--bag', bag], a), (['--bag', plain, '--segments', segments], b)):
        r = run(*args, '--out', out, '--segmentation', 'oracle')
        assert r.returncode == 0, r.stderr
    assert [row[1] for row in labels(b)] == ['hit', 'hug', 'hit'] and labels(a) == labels(b)
    for name in os.listdir(a):
        if name.endswith('.yaml') and name != 'extraction.yaml':
            assert filecmp.cmp(os.path.join(a, name), os.path.join(b, name), shallow=False), name
    assert filecmp.dircmp(os.path.join(a, 'sequences'), os.path.join(b, 'sequences')).diff_files == []
    r = run('--bag', plain, '--bag', bag, '--segments', segments, '--out', str(tmp_path / 'y'))
    assert r.returncode == 2 and 'give one --bag' in r.stderr


def test_missing_bag_is_a_clear_error(tmp_path):
    r = run('--bag', str(tmp_path / 'none.bag'), '--out', str(tmp_path / 'o'))
    assert r.returncode != 0
    assert 'none.bag: no such bag' in r.stderr


def test_wrong_camera_topic_names_the_topics_there_are(bag, tmp_path):
    r = run('--bag', bag, '--out', str(tmp_path / 'o'), '--camera', '/demonstrator/camera/image_raw')
    assert r.returncode != 0
    assert 'no topic /demonstrator/camera/image_raw' in r.stderr
    assert '/learner/camera/image_raw' in r.stderr


def test_wrong_performer_is_a_clear_error(bag, tmp_path):
    r = run('--bag', bag, '--out', str(tmp_path / 'o'), '--performer', 'nobody')
    assert r.returncode != 0
    assert "robot 'nobody'" in r.stderr


def test_bad_arguments_exit_2(tmp_path):
    r = run('--out', str(tmp_path / 'o'))
    assert r.returncode == 2
    r = run('--bag', 'x.bag', '--out', str(tmp_path / 'o'), '--segmentation', 'magic')
    assert r.returncode == 2 and 'motion or oracle' in r.stderr


def test_video_with_a_segments_csv(tmp_path):
    cv2 = pytest.importorskip('cv2')
    video, segments = str(tmp_path / 'v.avi'), str(tmp_path / 'v.csv')
    rng = np.random.default_rng(7)
    w = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*'MJPG'), FPS, (320, 240))
    for i in range(int(9 * FPS)):
        w.write(cv2.cvtColor(frame(i / FPS, rng), cv2.COLOR_RGB2BGR))
    w.release()
    with open(segments, 'w') as f:
        f.write('start,end,label\n' + ''.join(f'{s},{e},{label}\n' for label, s, e in EXECUTIONS))
    out = str(tmp_path / 'o')
    r = run('--video', video, '--segments', segments, '--out', out, '--segmentation', 'oracle')
    assert r.returncode == 0, r.stderr
    assert [row[1] for row in labels(out)] == ['hit', 'hug', 'hit']
    with open(segments, 'w') as f:
        f.write('begin,stop\n1,2\n')
    r = run('--video', video, '--segments', segments, '--out', out)
    assert r.returncode == 1 and 'header start,end,label' in r.stderr


def test_perception_video_has_the_defaults_of_extract_dataset(tmp_path):
    """perception_video stopped without --detector-file although models/nao_detector.yaml ships, and read built-in
    options without --config: both tools now take one set of flags and perception.launch's defaults, so the same
    video gives the same per-frame subject detections in both."""
    cv2 = pytest.importorskip('cv2')
    yaml = pytest.importorskip('yaml')
    video_tool = find_tool('perception_video')
    if video_tool is None:
        pytest.skip('perception_video not built (make build)')
    video, segments = str(tmp_path / 'v.avi'), str(tmp_path / 'v.csv')
    rng = np.random.default_rng(7)
    w = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*'MJPG'), FPS, (320, 240))
    for i in range(int(6 * FPS)):
        w.write(cv2.cvtColor(frame(i / FPS, rng), cv2.COLOR_RGB2BGR))
    w.release()
    with open(segments, 'w') as f:
        f.write('start,end,label\n' + ''.join(f'{s},{e},{label}\n' for label, s, e in EXECUTIONS if e < 6))
    out = str(tmp_path / 'o')
    r = run('--video', video, '--segments', segments, '--out', out)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(out, 'extraction.yaml')) as f:
        text = f.read()
    found = yaml.safe_load(text[text.index('\n') + 1:] if text.startswith('%YAML') else text)['subject_found']
    frames = str(tmp_path / 'frames.yaml')
    r = subprocess.run([video_tool, '--video', video, '--out', frames], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert f'subject found in {found},' in r.stdout, (found, r.stdout)
    r = subprocess.run([video_tool, '--video', video, '--segmentation', 'oracle'], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2 and 'extract_dataset --bag' in r.stderr
