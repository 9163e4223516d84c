"""Retraining the subject detector on frames of one's own camera (#24 point 5): export_detector_frames turns a video
(or a bag) and a boxes CSV into the folder train_subject_detector reads. End to end here on simulator renders made
into a video, with their ground truth as the labels a person would draw."""
import os
import subprocess

import cv2
import numpy as np
import pytest
import yaml

from gesture_learning.vision.labelled_frames import LabelError, read_boxes, write_labelled_frames
from package_tools import built_tool

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXPORT = os.path.join(ROOT, 'scripts', 'export_detector_frames')
HEADER = 'frame,head_x,head_y,head_w,head_h,torso_x,torso_y,torso_w,torso_h\n'


def write(path, text):
    path.write_text(text)
    return str(path)


def test_boxes_csv_is_read_and_bad_rows_are_named(tmp_path):
    boxes = read_boxes(write(tmp_path / 'b.csv', HEADER + '0,1,2,3,4,5,6,7,8\n3,,,,,5,6,7,8\n'))
    assert boxes == {0: ((1, 2, 3, 4), (5, 6, 7, 8)), 3: (None, (5, 6, 7, 8))}
    for text, message in [('frame,x\n0,1\n', 'the header must be'),
                          (HEADER + '0,1,2,,4,5,6,7,8\n', 'row 2: head: give all four'),
                          (HEADER + '0,1,2,3,0,5,6,7,8\n', 'row 2: head: width and height must be > 0'),
                          (HEADER + '0,1,2,3,4,5,6,7,8\n0,1,2,3,4,5,6,7,8\n', 'row 3: frame 0: negative or listed twice'),
                          (HEADER + 'one,1,2,3,4,5,6,7,8\n', 'row 2: frame: not a whole number'),
                          (HEADER, 'no labelled frame')]:
        with pytest.raises(LabelError, match=message):
            read_boxes(write(tmp_path / 'bad.csv', text))
    image = np.zeros((240, 320, 3), np.uint8)
    with pytest.raises(LabelError, match='outside the 320x240 image'):
        write_labelled_frames([(0, image)], {0: ((300, 0, 40, 10), None)}, str(tmp_path / 'o'), 'v.avi')
    with pytest.raises(LabelError, match='has no frame 5'):
        write_labelled_frames([(0, image)], {0: (None, None), 5: (None, None)}, str(tmp_path / 'o2'), 'v.avi')


def test_a_video_and_its_boxes_train_a_detector(tmp_path):
    render = built_tool('render_views')
    renders = tmp_path / 'renders'
    subprocess.run([render, '--primitive', 'hug', '--time', '2.0', '--sequence', '--seed', '5', '--distance', '1.1',
                    '--out', str(renders)], check=True, stdout=subprocess.DEVNULL)
    truth = yaml.safe_load((renders / 'ground_truth.yaml').read_text())
    frames = [f for f in truth['frames'] if f['viewer'] == 'learner']
    video = str(tmp_path / 'camera.avi')
    w = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*'MJPG'), 30, (320, 240))
    rows = []
    for i, f in enumerate(frames):
        w.write(cv2.imread(str(renders / f['image'])))
        if i % 2 == 0:   # a person labels some frames, not all
            part = [','.join(str(f[p][k]) for k in ('x', 'y', 'width', 'height')) if f[p]['visible'] else ',,,'
                    for p in ('head', 'torso')]
            rows.append(f'{i},{part[0]},{part[1]}\n')
    w.release()
    boxes = write(tmp_path / 'boxes.csv', HEADER + ''.join(rows))
    out = tmp_path / 'labelled'
    r = subprocess.run(['/usr/bin/python3', EXPORT, '--video', video, '--boxes', boxes, '--out', str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    exported = yaml.safe_load((out / 'ground_truth.yaml').read_text())['frames']
    assert len(exported) == len(rows) and all((out / e['image']).is_file() for e in exported)
    assert exported[1]['head']['x'] == frames[2]['head']['x']
    detector = tmp_path / 'my_detector.yaml'
    r = subprocess.run([built_tool('train_subject_detector'), '--out', str(detector), str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert detector.is_file() and detector.stat().st_size > 1000
    # the detector trained on these labels finds the subject in the video's frames (labelled or not)
    r = subprocess.run([built_tool('perception_video'), '--video', video, '--detector', str(detector)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    found = int(r.stdout.split('subject found in ')[1].split(',')[0])
    assert found >= 0.9 * len(frames), r.stdout
    r = subprocess.run(['/usr/bin/python3', EXPORT, '--bag', str(tmp_path / 'none.bag'), '--boxes', boxes, '--out',
                        str(tmp_path / 'x')], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and 'none.bag: cannot open bag' in r.stderr, r.stderr
