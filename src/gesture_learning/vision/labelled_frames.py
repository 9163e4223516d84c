"""Frames of your own camera, labelled with head and torso boxes, written in the folder format train_subject_detector
reads (render_views' DIR/ground_truth.yaml + PNGs, docs/PERCEPTION.md), so the NAO subject detector can be
retrained on a real robot filmed by a real camera, not only on the simulator's renders.

Boxes CSV, one row per labelled frame (frames not listed are not used):
    frame,head_x,head_y,head_w,head_h,torso_x,torso_y,torso_w,torso_h
`frame` is the 0-based index of the image in the video (or on the bag's camera topic); boxes in pixels of that
image (x, y = top-left corner); a part's four fields left empty = not visible in that frame. Any annotation tool
that exports boxes per frame can write it. ROS-free: a bag's images come through gesture_learning.ros.bag_images."""
import csv
import os
from typing import Dict, Iterable, Iterator, Optional, Tuple

import cv2
import numpy as np

from gesture_learning import yaml_text

FIELDS = ['frame', 'head_x', 'head_y', 'head_w', 'head_h', 'torso_x', 'torso_y', 'torso_w', 'torso_h']
Box = Optional[Tuple[float, float, float, float]]


class LabelError(ValueError):
    """A boxes CSV or a frame source that cannot be used: the message names the file, row and field."""


def _box(row: Dict[str, str], part: str, where: str) -> Box:
    values = [row[f'{part}_{k}'].strip() for k in ('x', 'y', 'w', 'h')]
    if all(v == '' for v in values):
        return None
    if any(v == '' for v in values):
        raise LabelError(f'{where}: {part}: give all four of {part}_x,{part}_y,{part}_w,{part}_h or none')
    try:
        x, y, w, h = (float(v) for v in values)
    except ValueError:
        raise LabelError(f'{where}: {part}: not numbers: {values}') from None
    if not all(np.isfinite([x, y, w, h])) or w <= 0 or h <= 0:
        raise LabelError(f'{where}: {part}: width and height must be > 0 (got {w}, {h})')
    return x, y, w, h


def read_boxes(path: str) -> Dict[int, Tuple[Box, Box]]:
    """{frame index: (head box, torso box)}; LabelError naming the file, row and field."""
    try:
        with open(path, newline='') as f:
            reader = csv.DictReader(f)
            if reader.fieldnames is None or [h.strip() for h in reader.fieldnames] != FIELDS:
                raise LabelError(f'{path}: the header must be {",".join(FIELDS)} (got {reader.fieldnames})')
            out: Dict[int, Tuple[Box, Box]] = {}
            for n, row in enumerate(reader, start=2):
                where = f'{path}: row {n}'
                try:
                    frame = int(row['frame'])
                except (TypeError, ValueError):
                    raise LabelError(f'{where}: frame: not a whole number: {row["frame"]!r}') from None
                if frame < 0 or frame in out:
                    raise LabelError(f'{where}: frame {frame}: negative or listed twice')
                out[frame] = (_box(row, 'head', where), _box(row, 'torso', where))
    except OSError as e:
        raise LabelError(f'{path}: cannot read: {e.strerror}') from None
    if not out:
        raise LabelError(f'{path}: no labelled frame')
    return out


def video_frames(path: str) -> Iterator[Tuple[int, np.ndarray]]:
    """(index, BGR image) of every frame of a video file."""
    if not os.path.isfile(path):
        raise LabelError(f'{path}: no such video')
    cap = cv2.VideoCapture(path)
    if not cap.isOpened():
        raise LabelError(f'{path}: cannot open video')
    try:
        index = 0
        while True:
            ok, image = cap.read()
            if not ok:
                return
            yield index, image
            index += 1
    finally:
        cap.release()


def write_labelled_frames(frames: Iterable[Tuple[int, np.ndarray]], boxes: Dict[int, Tuple[Box, Box]], out: str,
                          source: str) -> int:
    """Writes every labelled frame as a PNG and DIR/ground_truth.yaml; returns how many. LabelError when a label
    names a frame the source does not have, or a box outside its image."""
    os.makedirs(out, exist_ok=True)
    entries = []
    seen = set()
    for index, image in frames:
        if index not in boxes:
            continue
        seen.add(index)
        h, w = image.shape[:2]
        entry = {'image': f'frame_{index:06d}.png'}
        for part, box in zip(('head', 'torso'), boxes[index]):
            if box is not None and (box[0] < 0 or box[1] < 0 or box[0] + box[2] > w or box[1] + box[3] > h):
                raise LabelError(f'frame {index}: {part} box {box} is outside the {w}x{h} image of {source}')
            entry[part] = ({'visible': False} if box is None else
                           {'visible': True, 'x': box[0], 'y': box[1], 'width': box[2], 'height': box[3]})
        if not cv2.imwrite(os.path.join(out, entry['image']), image):
            raise LabelError(f'{out}: cannot write {entry["image"]}')
        entries.append(entry)
    missing = sorted(set(boxes) - seen)
    if missing:
        raise LabelError(f'{source} has no frame {missing[0]} (labelled; {len(missing)} such frames in all)')
    with open(os.path.join(out, 'ground_truth.yaml'), 'w') as f:
        f.write(yaml_text.dump({'source': source, 'frames': entries}))
    return len(entries)
