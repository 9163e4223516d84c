"""Nodelet stage of the recognition benchmark: the Recognition nodelet's own processing_ms per segment (from
receiving the ENDED segment to publishing GestureClassification), with random 50-detector models written here in
the docs/MODEL_FORMATS.md format (numpy + yaml.safe_dump: an independent writer of the format)."""
import math
import os
import sys
import tempfile
import time

import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ros_launch import launched  # noqa: E402


def write_model(folder, s, detectors, seed):
    rng = np.random.default_rng(seed)
    det = {'format': 'gesture_learning/detectors', 'version': 1, 'substrate_size': s,
           'preprocessing': {'resize': 'inter_area', 'normalisation': 'minmax'}, 'activation': 'tanh', 'seed': seed,
           'detectors': [{'id': d, 'bias': float(rng.uniform(-1, 1)),
                          'weights': [float(w) for w in rng.uniform(-1, 1, s * s)]} for d in range(detectors)]}
    hidden, classes = 20, 4

    def layer(n_out, n_in):
        return {'activation': 'sigmoid_sym', 'alpha': 2.0 / 3.0, 'beta': 1.7159,
                'weights': [[float(w) for w in row] for row in rng.uniform(-1, 1, (n_out, n_in))],
                'bias': [float(b) for b in rng.uniform(-1, 1, n_out)]}
    clf = {'format': 'gesture_learning/classifier', 'version': 1,
           'class_names': [f'class{k}' for k in range(classes)], 'inputs': detectors,
           'input_scale': [[1.0, 0.0]] * detectors, 'layers': [layer(hidden, detectors), layer(classes, hidden)],
           'output_scale': [[1.0, 0.0]] * classes, 'probabilities': {'method': 'softmax', 'temperature': 5.0},
           'trained_with': {'method': 'random', 'library': 'bench', 'seed': seed}}
    paths = os.path.join(folder, f'detectors_{s}.yaml'), os.path.join(folder, f'classifier_{s}.yaml')
    for path, doc in zip(paths, (det, clf)):
        with open(path, 'w') as f:
            yaml.safe_dump(doc, f)
    return paths


def frame_msg(msg_mod, stamp, t):
    """A skeleton whose right arm rises with t in [0, 1] (8 body parts, 2 details per hand, 7 edges)."""
    import rospy
    g = msg_mod.FeatureGraph()
    g.header.stamp = rospy.Time.from_sec(stamp)
    g.header.frame_id = 'learner/camera'
    g.subject_found = True
    ru = -math.pi / 2 + t * (math.pi / 2 + 1.0)
    pts = [(0, 0.0, 1.6), (1, 0.0, 0.0), (2, 0.6, 0.9), (3, -0.6, 0.9), (4, 0.6, 0.0),
           (5, -0.6 - 0.9 * math.cos(ru), 0.9 + 0.9 * math.sin(ru)), (6, 0.6, -0.8)]
    pts.append((7, pts[5][1] - 0.8 * math.cos(ru), pts[5][2] + 0.8 * math.sin(ru)))
    for kind, x, y in pts:
        g.vertices.append(msg_mod.FeatureVertex(kind=kind, x=x, y=y, confidence=1.0, parent=-1))
    for hand in (6, 7):
        for dx, dy in ((0.1, 0.15), (-0.1, 0.12)):
            hx, hy = g.vertices[hand].x, g.vertices[hand].y
            g.vertices.append(msg_mod.FeatureVertex(kind=8, x=hx + dx, y=hy + dy, confidence=1.0, parent=hand))
    for s_, t_ in ((0, 1), (1, 2), (1, 3), (2, 4), (3, 5), (4, 6), (5, 7)):
        a, b = g.vertices[s_], g.vertices[t_]
        g.edges.append(msg_mod.FeatureEdge(source=s_, target=t_, length=math.hypot(b.x - a.x, b.y - a.y),
                                           angle=math.atan2(b.y - a.y, b.x - a.x)))
    return g


def measure(s, detectors=50, frames=60, segments=30, seed=1):
    """Median processing_ms over `segments` segments of `frames` feature graphs; None when nothing arrived."""
    import rospy
    from gesture_learning import msg as m
    with tempfile.TemporaryDirectory() as tmp:
        det, clf = write_model(tmp, s, detectors, seed)
        with launched('gesture_learning', 'recognition.launch',
                      ['standalone:=true', f'detectors:={det}', f'classifier:={clf}']):
            rospy.init_node('bench_recognition', anonymous=True, disable_signals=True)
            results = []
            sub = rospy.Subscriber('/learner/gesture', m.GestureClassification, results.append, queue_size=100)
            pub_g = rospy.Publisher('/learner/features', m.FeatureGraph, queue_size=500)
            pub_s = rospy.Publisher('/learner/segment', m.GestureSegment, queue_size=10)
            deadline = time.time() + 30
            while time.time() < deadline and (pub_g.get_num_connections() == 0 or pub_s.get_num_connections() == 0
                                              or sub.get_num_connections() == 0):
                time.sleep(0.05)
            stamp = 1.0
            for k in range(segments):
                start = stamp
                for i in range(frames):
                    pub_g.publish(frame_msg(m, stamp, i / (frames - 1)))
                    stamp += 1.0 / 30
                    time.sleep(0.001)
                end = stamp - 1.0 / 30
                seg = m.GestureSegment(id=k + 1, phase=m.GestureSegment.ENDED, source=m.GestureSegment.MOTION,
                                       start=rospy.Time.from_sec(start), end=rospy.Time.from_sec(end), frames=frames)
                seg.header.stamp = rospy.Time.from_sec(end)
                time.sleep(0.05)  # let the last graph arrive first, as perception publishes it before the segment
                pub_s.publish(seg)
                stamp += 1.0
            deadline = time.time() + 20
            while time.time() < deadline and len(results) < segments:
                time.sleep(0.05)
            sub.unregister()
            rospy.signal_shutdown('done')
    valid = [r.processing_ms for r in results if r.valid]
    if len(valid) < segments:
        errors = {r.error for r in results if not r.valid}
        print(f'[recognition] nodelet S = {s}: {len(valid)} of {segments} classified; errors: {errors}')
    return (float(np.median(valid)), len(valid)) if valid else (None, 0)


def main():
    """One substrate size per process (rospy.init_node works once per process); prints one JSON line."""
    import argparse
    import json
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--size', type=int, required=True)
    ap.add_argument('--detectors', type=int, default=50)
    ap.add_argument('--frames', type=int, default=60)
    ap.add_argument('--segments', type=int, default=30)
    a = ap.parse_args()
    median, n = measure(a.size, a.detectors, a.frames, a.segments)
    print(json.dumps({'S': a.size, 'median_ms': median, 'segments': n}))
    return 0 if median is not None else 1


if __name__ == '__main__':
    sys.exit(main())
