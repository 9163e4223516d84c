"""Dataset I/O, the Python side of the format shared with C++ (include/gesture_learning/common/dataset.h).

A dataset is a folder of matrices, one OpenCV FileStorage YAML file each (node ``mat``), plus ``labels.csv``
with a header and columns ``file,label[,split]`` (label an integer or a name; split ``train`` or ``test``).
Files written by OpenCV 2.x/3.x (no ``---`` after ``%YAML:1.0``, matrix keys in any order), which OpenCV 4.6
refuses, are normalised first, by the same rules as the C++ reader.
"""
import csv
import dataclasses
import io
import os
import re
from typing import List, Optional

import cv2
import numpy as np


class DatasetError(ValueError):
    """A malformed dataset file; the message names the file (and line or field) and what is wrong."""


_MATRIX_KEYS = ('rows', 'cols', 'dt', 'data')
_KEY_LINE = re.compile(r'^(\s*)([A-Za-z_]\w*)\s*:(.*)$')


# OpenCV's FileStorage YAML parser nests by recursion on the C stack: 100 KB of '[' (or '{', or '- - - ...') made
# the process segfault from a depth between 20 000 and 50 000 (issue #20). Our files nest 3 deep (a map, the
# opencv-matrix map, its data list); anything deeper than this is refused before OpenCV sees it.
MAX_NESTING = 64
_BLOCK_OPENER = re.compile(r'(?:^|[\s\[{,])-(?=\s|$)|:(?=\s|$)')   # '- ' (sequence entry), ': ' (map value)


def check_nesting(text: str, source: str, limit: int = MAX_NESTING) -> None:
    """Raises DatasetError naming `source` when `text` may nest deeper than `limit`.

    An upper bound, never an underestimate (so a file that passes cannot crash the parser): flow brackets
    count whether or not they are inside quotes, and closing brackets stop counting down once a quote has
    been seen (a quoted ']' must not hide real nesting); every '- ' and ': ' on a line counts as one more
    level, on top of the lines' indentation levels. Linear in the file size, one regex pass per line."""
    flow = 0
    indents: List[int] = []
    quoted = False
    for number, line in enumerate(text.splitlines(), start=1):
        content = line.lstrip(' \t')
        if not content:
            continue
        if flow == 0:   # block context: a deeper indentation opens a level, a shallower one closes levels
            indent = len(line) - len(content)
            while indents and indents[-1] >= indent:
                indents.pop()
            indents.append(indent)
        quoted = quoted or '"' in line or "'" in line
        deepest = flow
        for m in re.finditer(r'[\[\]{}]', line):
            if m.group() in '[{':
                flow += 1
                deepest = max(deepest, flow)
            elif not quoted:
                flow = max(0, flow - 1)
        depth = len(indents) + len(_BLOCK_OPENER.findall(line)) + deepest
        if depth > limit:
            raise DatasetError(f'{source}: line {number}: nested more than {limit} levels deep; not a matrix or '
                               f'sequence file (the parser would overflow its stack)')


def normalise_legacy_yaml(text: str, source: str) -> str:
    """Rewrites OpenCV 2/3 FileStorage YAML into the form OpenCV 4.6 accepts (see legacy_yaml.h)."""
    lines = text.splitlines()
    out = []
    i = 0
    if lines and lines[0].startswith('%YAML'):
        out.append(lines[0])
        i = 1
        j = i
        while j < len(lines) and (not lines[j].strip() or lines[j].strip().startswith('#')):
            j += 1
        if j >= len(lines) or lines[j].strip() != '---':
            out.append('---')
    while i < len(lines):
        line = lines[i]
        out.append(line)
        if '!!opencv-matrix' not in line:
            i += 1
            continue
        key_indent = len(line) - len(line.lstrip(' '))
        fields, current, inside_list, child_indent = {}, None, False, key_indent + 3
        j = i + 1
        while j < len(lines):
            stripped = lines[j].strip()
            indent = len(lines[j]) - len(lines[j].lstrip(' '))
            if stripped and not inside_list and indent <= key_indent:
                break
            if stripped:
                m = _KEY_LINE.match(lines[j])
                if not inside_list and m:
                    child_indent, current = len(m.group(1)), m.group(2)
                    fields[current] = m.group(3).strip()
                elif current is not None:
                    fields[current] += ' ' + stripped
                value = fields.get(current, '')
                inside_list = value.startswith('[') and ']' not in value
            j += 1
        for key in _MATRIX_KEYS:
            if key not in fields:
                raise DatasetError(f"{source}: matrix at line {i + 1} has no '{key}' field")
        data = fields['data']
        if not data.startswith('[') or ']' not in data:
            raise DatasetError(f"{source}: matrix at line {i + 1}: 'data' is not a closed [ ... ] list")
        out.extend(' ' * child_indent + f'{key}: {fields[key]}' for key in _MATRIX_KEYS)
        i = j
    return ''.join(l + '\n' for l in out)


def read_matrix(path: str) -> np.ndarray:
    """Reads node ``mat`` of one matrix file; raises DatasetError naming the file and the problem."""
    try:
        with open(path, 'r', encoding='utf-8') as f:
            text = f.read()
    except OSError as e:
        raise DatasetError(f'{path}: cannot open (missing or unreadable): {e.strerror}') from None
    except UnicodeDecodeError:
        raise DatasetError(f'{path}: not a text file') from None
    if not text.strip():
        raise DatasetError(f'{path}: file is empty')
    if not text.startswith('%YAML'):
        raise DatasetError(f'{path}: not an OpenCV FileStorage YAML file (no %YAML header)')
    check_nesting(text, path)
    canonical = normalise_legacy_yaml(text, path)
    try:
        fs = cv2.FileStorage(canonical, cv2.FILE_STORAGE_READ | cv2.FILE_STORAGE_MEMORY | cv2.FILE_STORAGE_FORMAT_YAML)
    except (cv2.error, SystemError) as e:  # cv2 reports some parse errors as SystemError
        raise DatasetError(f'{path}: FileStorage could not parse it: {getattr(e, "err", e)}') from None
    try:
        node = fs.getNode('mat')
        if node.empty() or node.isNone():
            raise DatasetError(f"{path}: no 'mat' node")
        if not node.isMap():
            raise DatasetError(f"{path}: 'mat' is not an opencv-matrix")
        rows, cols = node.getNode('rows').real(), node.getNode('cols').real()
        data = node.getNode('data')
        if not (rows >= 1 and cols >= 1 and float(rows).is_integer() and float(cols).is_integer()):  # NaN too
            raise DatasetError(f"{path}: 'mat' has rows={rows:g} cols={cols:g} (must be positive integers)")
        rows, cols = int(rows), int(cols)
        if not data.isSeq():
            raise DatasetError(f"{path}: 'mat.data' is not a list")
        if data.size() != rows * cols:
            raise DatasetError(f"{path}: 'mat' declares {rows}x{cols} = {rows * cols} values but 'data' holds "
                               f"{data.size()}")
        mat = node.mat()
    except cv2.error as e:
        raise DatasetError(f'{path}: FileStorage error: {e.err}') from None
    finally:
        fs.release()
    if mat is None or mat.size == 0:
        raise DatasetError(f"{path}: 'mat' is empty")
    mat = np.asarray(mat)
    if not np.all(np.isfinite(mat)):
        raise DatasetError(f"{path}: 'mat' holds NaN or infinite values")
    return mat.reshape(rows, cols)


def write_matrix(path: str, mat: np.ndarray) -> None:
    """Writes a 2-D matrix as node ``mat`` in the format OpenCV 4 reads and writes (float64 stays float64)."""
    mat = np.asarray(mat)
    if mat.ndim != 2 or mat.size == 0:
        raise DatasetError(f'{path}: only non-empty 2-D matrices can be written (got shape {mat.shape})')
    if mat.dtype not in (np.float32, np.float64, np.uint8, np.int32):
        mat = mat.astype(np.float64)
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE | cv2.FILE_STORAGE_FORMAT_YAML)
    if not fs.isOpened():
        raise DatasetError(f'{path}: cannot open for writing')
    fs.write('mat', np.ascontiguousarray(mat))
    fs.release()


@dataclasses.dataclass
class Dataset:
    """A dataset in memory: one entry per matrix, in labels.csv order."""
    folder: str
    files: List[str]
    labels: List[str]
    splits: List[str]              # '' for every entry when labels.csv has no split column
    matrices: List[np.ndarray]

    @property
    def class_names(self) -> List[str]:
        """Distinct labels in order of first appearance (the C++ reader's order too)."""
        return list(dict.fromkeys(self.labels))

    def stacked(self) -> np.ndarray:
        """All matrices as one (n, rows, cols) array; raises DatasetError when sizes differ."""
        shapes = {m.shape for m in self.matrices}
        if len(shapes) != 1:
            raise DatasetError(f'{self.folder}: matrices of mixed sizes {sorted(shapes)}; resize them to one size')
        return np.stack(self.matrices)


def read_dataset(folder: str, labels_csv: Optional[str] = None) -> Dataset:
    """Reads labels.csv (or another labels file with the same columns, naming files inside `folder`) and every
    matrix it names; raises DatasetError naming the file and line."""
    if not os.path.isdir(folder):
        raise DatasetError(f'{folder}: not a folder')
    csv_path = labels_csv or os.path.join(folder, 'labels.csv')
    try:
        with open(csv_path, 'rb') as f:
            raw = f.read()
    except OSError as e:
        raise DatasetError(f'{csv_path}: cannot open (missing or unreadable): {e.strerror}') from None
    try:   # decoded here, not by open(): a UnicodeDecodeError from inside csv would name neither file nor line
        text = raw.decode('utf-8')
    except UnicodeDecodeError as e:
        line = raw.count(b'\n', 0, e.start) + 1
        raise DatasetError(f'{csv_path}: line {line}: not UTF-8 text (byte 0x{raw[e.start]:02x}); save it as '
                           f'UTF-8') from None
    reader = csv.reader(io.StringIO(text, newline=''))
    try:
        rows = list(reader)
    except csv.Error as e:   # e.g. a field longer than csv's limit
        raise DatasetError(f'{csv_path}: line {reader.line_num}: not valid CSV ({e})') from None
    if not rows:
        raise DatasetError(f"{csv_path}: empty (expected header 'file,label[,split]')")
    header = [c.strip() for c in rows[0]]
    if header not in (['file', 'label'], ['file', 'label', 'split']):
        raise DatasetError(f"{csv_path}: line 1: header must be 'file,label' or 'file,label,split', "
                           f"got '{','.join(rows[0])}'")
    has_split = len(header) == 3
    ds = Dataset(folder, [], [], [], [])
    seen = set()
    for line_no, row in enumerate(rows[1:], start=2):
        if not any(c.strip() for c in row):
            continue
        where = f'{csv_path}: line {line_no}'
        cells = [c.strip() for c in row]
        if len(cells) != len(header):
            raise DatasetError(f'{where}: expected {len(header)} columns, got {len(cells)}')
        file, label = cells[0], cells[1]
        split = cells[2] if has_split else ''
        if not file:
            raise DatasetError(f'{where}: empty file name')
        if not label:
            raise DatasetError(f"{where}: empty label for '{file}'")
        if has_split and split not in ('train', 'test'):
            raise DatasetError(f"{where}: split must be 'train' or 'test', got '{split}'")
        if file in seen:
            raise DatasetError(f"{where}: '{file}' is listed twice")
        seen.add(file)
        path = os.path.join(folder, file)
        if not os.path.exists(path):
            raise DatasetError(f"{where}: names missing file '{file}'")
        ds.matrices.append(read_matrix(path))
        ds.files.append(file)
        ds.labels.append(label)
        ds.splits.append(split)
    if not ds.files:
        raise DatasetError(f'{csv_path}: lists no matrices')
    return ds


def write_dataset(folder: str, files: List[str], labels: List[str], matrices: List[np.ndarray],
                  splits: Optional[List[str]] = None) -> None:
    """Writes every matrix, then labels.csv (atomically, so a folder with labels.csv is always complete)."""
    if not (len(files) == len(labels) == len(matrices)) or (splits is not None and len(splits) != len(files)):
        raise DatasetError(f'{folder}: files, labels, matrices (and splits) must have the same length')
    os.makedirs(folder, exist_ok=True)
    for file, label, mat in zip(files, labels, matrices):
        if ',' in str(label):
            raise DatasetError(f"{folder}: label '{label}' contains a comma")
        write_matrix(os.path.join(folder, file), mat)
    tmp = os.path.join(folder, 'labels.csv.tmp')
    with open(tmp, 'w', newline='', encoding='utf-8') as f:
        w = csv.writer(f, lineterminator='\n')
        w.writerow(['file', 'label', 'split'] if splits else ['file', 'label'])
        for k, (file, label) in enumerate(zip(files, labels)):
            w.writerow([file, label, splits[k]] if splits else [file, label])
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, os.path.join(folder, 'labels.csv'))
