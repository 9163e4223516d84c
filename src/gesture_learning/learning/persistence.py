"""Crash-safe persistence of a learner's state (ROS-free).

The learner node saves after every update: the state goes to a temporary file in the same directory, is
fsync'ed, and is renamed over the state file (rename is atomic on POSIX), then the directory is fsync'ed so the
rename itself survives a power cut. A kill at any instant therefore leaves either the previous complete file or
the new complete file, never a half-written one: at most the last update is lost.

The file is JSON with a SHA-256 of its payload, so a file damaged by something else (a disk, a user's editor) is
detected on load. A corrupt file is never silently replaced: `StateStore.load` moves it aside to
`<name>.corrupt-<UTC time>` and reports that, and only then does the caller start afresh.
"""
import hashlib
import json
import os
import time

FORMAT = 'gesture_learning/learner_state'
VERSION = 1


class CorruptStateError(Exception):
    """The state file exists but cannot be trusted (bad JSON, wrong format, checksum mismatch)."""


def _digest(payload):
    return hashlib.sha256(json.dumps(payload, sort_keys=True, separators=(',', ':')).encode()).hexdigest()


def save_state(path, payload):
    """Atomically replaces `path` with `payload` (a JSON-able dict): temp file + fsync + rename + dir fsync."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    doc = {'format': FORMAT, 'version': VERSION, 'sha256': _digest(payload), 'payload': payload}
    tmp = f'{path}.tmp-{os.getpid()}'
    with open(tmp, 'w') as f:
        json.dump(doc, f, separators=(',', ':'))
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def load_state(path):
    """The payload saved at `path`; None if there is no file; CorruptStateError if it cannot be trusted."""
    try:
        with open(path) as f:
            text = f.read()
    except FileNotFoundError:
        return None
    try:
        doc = json.loads(text)
    except ValueError as e:
        raise CorruptStateError(f'{path}: not valid JSON ({e})') from None
    if not isinstance(doc, dict) or doc.get('format') != FORMAT:
        raise CorruptStateError(f'{path}: not a {FORMAT} file')
    if doc.get('version') != VERSION:
        raise CorruptStateError(f'{path}: format version {doc.get("version")!r}, this code reads {VERSION}')
    payload = doc.get('payload')
    if not isinstance(payload, dict) or doc.get('sha256') != _digest(payload):
        raise CorruptStateError(f'{path}: checksum mismatch (file damaged or edited)')
    return payload


class StateStore:
    """The state file of one learner: load (setting a corrupt file aside) and save."""

    def __init__(self, path):
        if not path:
            raise ValueError('state path is empty')
        self.path = os.path.abspath(os.path.expanduser(path))

    def set_aside(self, reason):
        """Renames the current file to <name>.<reason>-<UTC time> and returns the new name."""
        stamp = time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())
        aside = f'{self.path}.{reason}-{stamp}'
        n = 1
        while os.path.exists(aside):
            aside = f'{self.path}.{reason}-{stamp}.{n}'
            n += 1
        os.replace(self.path, aside)
        return aside

    def load(self):
        """(payload or None, problem message or None). A corrupt file is moved aside and reported, never
        overwritten: the caller logs the message and starts from a fresh learner."""
        try:
            return load_state(self.path), None
        except CorruptStateError as e:
            aside = self.set_aside('corrupt')
            return None, f'{e}; moved it to {aside} and starting afresh'

    def save(self, payload):
        save_state(self.path, payload)
