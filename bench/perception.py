#!/usr/bin/python3
"""Perception benchmark: speed of the whole stage and accuracy on simulator renders.

1. perception.ms_per_frame: median ms of Perception::process (detector, MOG2, limbs, graph, segmentation, LED) per
   320x240 frame on one core, and in the same run on the same frames perception.ref_haar_face_ms_per_frame: one
   detectMultiScale of OpenCV's stock frontal-face cascade (src/tools/perception_bench.cpp --speed).
2. Detection and LED accuracy on render_views sequences not used for training (seeds 500+; the detector in
   models/ was trained on seeds 101-136): head and torso IoU >= 0.6, false detections, LED colour in lit frames.
3. Segmentation on simulator sequences: an idle stand_still render, then a gesture render with an idle tail;
   start and end within 0.3 s of the primitive's start and its duration, spurious segments."""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), 'src'))
from results_file import merge, metric  # noqa: E402
from gesture_learning.package_paths import tool  # noqa: E402
from gesture_learning.vision.renders import primitive_duration, render, render_grid  # noqa: E402

DETECTOR = os.path.join(os.path.dirname(HERE), 'models', 'nao_detector.yaml')   # the source tree's (bench/ is not installed)


def run_json(cmd):
    one_core = ['taskset', '-c', '0'] if shutil.which('taskset') else []
    out = subprocess.run(one_core + cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--quick', action='store_true', help='fewer renders (one LED colour per distance)')
    ap.add_argument('--speed-only', action='store_true')
    ap.add_argument('--no-write', action='store_true', help='do not update bench/results.json')
    ap.add_argument('--detector', default=DETECTOR)
    a = ap.parse_args()
    bench = tool('perception_bench')
    speed = run_json([bench, '--speed', '--frames', '300', '--threads', '0'])
    # CPU time of the (single) thread: on this shared machine wall time also counts other processes' turns.
    print(f'[perception] whole stage {speed["cpu_ms_per_frame"]:.2f} ms CPU per frame median (wall '
          f'{speed["ms_per_frame"]:.2f}, p95 {speed["p95_ms"]:.2f}), stock Haar face detectMultiScale '
          f'{speed["ref_haar_face_cpu_ms"]:.2f} ms CPU (wall {speed["ref_haar_face_ms_per_frame"]:.2f}) on the same frames',
          flush=True)
    m = {
        'perception.ms_per_frame': metric(
            speed['cpu_ms_per_frame'], 'ms CPU time per 320x240 frame (median, one core, OpenCV single-threaded)',
            'target <= 3.3 ms (1/10 of a 33 ms frame); perception.ref_haar_face_ms_per_frame on the same frames',
            wall_ms=speed['ms_per_frame'], wall_p95_ms=speed['p95_ms'], wall_mean_ms=speed['mean_ms'],
            detect_wall_ms=speed['detect_ms'],
            motion_wall_ms=speed['motion_ms'], frames=speed['frames'],
            frames_source='synthetic gesture sequence, HOG-SVM detector trained on synthetic figures'),
        'perception.ref_haar_face_ms_per_frame': metric(
            speed['ref_haar_face_cpu_ms'], 'ms CPU time per 320x240 frame (median, one core)',
            'one detectMultiScale of haarcascade_frontalface_default.xml, default parameters, same frames',
            wall_ms=speed['ref_haar_face_ms_per_frame']),
    }
    if not a.speed_only:
        with tempfile.TemporaryDirectory(prefix='perception_bench_') as tmp:
            leds = ['red'] if a.quick else ['off', 'red', 'green']
            prims = ['hit', 'hug'] if a.quick else ['hit', 'hug', 'raise_both', 'block', 'clap']
            dirs = render_grid(os.path.join(tmp, 'det'), prims, [0.8, 1.1, 1.5], leds, 500)
            det = run_json([bench, '--eval', '--detector-file', a.detector, '--every', '2', *dirs])
            sim_ms = det['cpu_ms_per_frame']
            print(f'[perception] detection on {det["frames"]} simulator frames: head+torso IoU>=0.6 in '
                  f'{100 * det["both_iou06_fraction"]:.1f} %, false detections {100 * det["false_detection_fraction"]:.1f} % '
                  f'(robot-free frames: {100 * det["robot_free_false_fraction"]:.1f} % of {det["robot_free_frames"]}),'
                  f' LED right in {100 * det["led_correct_lit_fraction"]:.1f} % of {det["lit_frames"]} lit frames, '
                  f'{sim_ms:.2f} ms CPU/frame', flush=True)
            seqs, seed = [], 700
            # every gesture the demonstrator can show; the first six keep the seeds (701-718) of earlier reports
            gestures = ['hit', 'hug'] if a.quick else ['hit', 'hug', 'wave', 'raise_both', 'clap', 'point_left',
                                                       'raise_left', 'raise_right', 'point_right', 'beckon', 'stop_sign']
            for g in gestures:
                for d in [0.8, 1.1, 1.5]:
                    seed += 1
                    dur = primitive_duration(g)
                    idle = render(os.path.join(tmp, 'seg', f'idle_{g}_{d}'), 'stand_still', seed, d, 'off', 1.5)
                    ges = render(os.path.join(tmp, 'seg', f'{g}_{d}'), g, seed, d, 'off', dur + 1.5)
                    seqs.append({'idle': idle, 'gesture': ges, 'viewer': 'learner', 'duration': dur})
            with open(os.path.join(tmp, 'segments.yaml'), 'w') as f:
                yaml.safe_dump({'sequences': seqs}, f)
            seg = run_json([bench, '--segments', os.path.join(tmp, 'segments.yaml'), '--detector-file', a.detector])
            print(f'[perception] segmentation of {seg["gestures"]} simulated gestures: found {100 * seg["found_fraction"]:.0f} %, '
                  f'start and end within 0.3 s {100 * seg["both_within_03_fraction"]:.0f} % (start '
                  f'{100 * seg["start_within_03_fraction"]:.0f} %, end {100 * seg["end_within_03_fraction"]:.0f} %), '
                  f'median errors {seg["median_start_error_s"]:.2f} / {seg["median_end_error_s"]:.2f} s, '
                  f'{seg["spurious_segments"]} spurious', flush=True)
        cond = 'simulator renders, both views, randomised lighting, 3 distances, seeds not used in training'
        m.update({
            'perception.detection_iou06_fraction': metric(
                det['both_iou06_fraction'], 'fraction of frames with head and torso IoU >= 0.6', 'target >= 0.95',
                head=det['head_iou06_fraction'], torso=det['torso_iou06_fraction'],
                median_head_iou=det['median_head_iou'], frames=det['frames'], conditions=cond),
            'perception.false_detection_fraction': metric(
                max(det['false_detection_fraction'], det['robot_free_false_fraction']),
                'fraction of frames with a false head (the worse of: off the true head; any head in robot-free frames)',
                'target <= 0.02', frames=det['frames'], off_target=det['false_detection_fraction'],
                robot_free_frames=det['robot_free_frames'], robot_free=det['robot_free_false_fraction'],
                conditions=cond + '; robot-free frames = the room columns beside the robot, stretched to 320x240'),
            'perception.led_correct_lit_fraction': metric(
                det['led_correct_lit_fraction'], 'fraction of lit frames with the right LED colour', 'target >= 0.99',
                lit_frames=det['lit_frames'], off_correct=det['led_correct_off_fraction'], conditions=cond),
            'perception.sim_ms_per_frame': metric(sim_ms, 'ms CPU time per 320x240 simulator frame (median, one core)',
                                                  'target <= 3.3 ms', wall_ms=det['ms_per_frame']),
            'perception.segmentation_within_03s_fraction': metric(
                seg['both_within_03_fraction'], 'fraction of gestures with start and end within 0.3 s',
                'target >= 0.95', found=seg['found_fraction'], start=seg['start_within_03_fraction'],
                end=seg['end_within_03_fraction'], median_start_error_s=seg['median_start_error_s'],
                median_end_error_s=seg['median_end_error_s'], spurious_segments=seg['spurious_segments'],
                gestures=seg['gestures'], conditions='learner view, idle 1.5 s + gesture + 1.5 s idle, randomised'),
        })
    if not a.no_write:
        merge(m)
    return 0


if __name__ == '__main__':
    sys.exit(main())
