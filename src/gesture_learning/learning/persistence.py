"""Crash-safe persistence of a learner's state (ROS-free).

The learner node saves after every update: the state goes to a temporary file in the same directory, is
fsync'ed, and is renamed over the state file (rename is atomic on POSIX), then the directory is fsync'ed so the
rename itself survives a power cut. A kill at any instant therefore leaves either the previous complete file or
the new complete file, never a half-written one: at most the last update is lost.

The file is JSON with a SHA-256 of its payload, so a file damaged by something else (a disk, a user's editor) is
detected on load. A corrupt file is never silently replaced: `StateStore.load` moves it aside to
`<name>.corrupt-<UTC time>` and reports that, and only then does the caller start afresh.
"""
import contextlib
import errno
import hashlib
import json
import os
import time

FORMAT = 'gesture_learning/learner_state'
VERSION = 1


class CorruptStateError(Exception):
    """The state file exists but cannot be trusted (unreadable, not UTF-8, bad JSON, wrong format, checksum
    mismatch)."""


class StatePathError(Exception):
    """Something that is not a state file (a folder) is at the state path: it is left alone, never moved."""


class StateSaveError(OSError):
    """The state could not be saved; the message names the path and why. The learner keeps its state in memory."""


def _digest(payload):
    return hashlib.sha256(json.dumps(payload, sort_keys=True, separators=(',', ':')).encode()).hexdigest()


def save_state(path, payload):
    """Atomically replaces `path` with `payload` (a JSON-able dict): temp file + fsync + rename + dir fsync.
    On failure (OSError) the temporary file is removed and `path` is as it was."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    if os.path.isdir(path):   # os.replace would fail after the write; say why before writing anything
        raise IsADirectoryError(errno.EISDIR, 'a folder is in the way of the state file', path)
    doc = {'format': FORMAT, 'version': VERSION, 'sha256': _digest(payload), 'payload': payload}
    tmp = f'{path}.tmp-{os.getpid()}'
    try:
        with open(tmp, 'w') as f:
            json.dump(doc, f, separators=(',', ':'))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def load_state(path):
    """The payload saved at `path`; None if there is no file; CorruptStateError if it cannot be trusted;
    StatePathError if `path` is not a file this code may move aside (a folder)."""
    if os.path.isdir(path):
        raise StatePathError(f'{path}: is a folder, not a learner state file')
    try:
        with open(path, 'rb') as f:
            raw = f.read()
    except (FileNotFoundError, NotADirectoryError):   # nothing saved yet (a file in the way shows on save)
        return None
    except OSError as e:   # unreadable (permissions, I/O error): not trusted, but kept (moved aside)
        raise CorruptStateError(f'{path}: cannot read it ({e.strerror or e})') from None
    try:
        doc = json.loads(raw.decode('utf-8'))
    except UnicodeDecodeError as e:
        raise CorruptStateError(f'{path}: not UTF-8 text (byte {e.start}), so not a JSON state file') from None
    except ValueError as e:
        raise CorruptStateError(f'{path}: not valid JSON ({e})') from None
    except RecursionError:   # json nests by recursion: a file of 100 000 '[' must not kill the node
        raise CorruptStateError(f'{path}: not a state file (JSON nested too deeply)') from None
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
        self.blocked = None   # why save() must not write (set by load), or None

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
        overwritten: the caller logs the message and starts from a fresh learner. A folder at the path is left
        as it is and reported; until it is gone, save() refuses (StateSaveError) instead of touching it."""
        self.blocked = None
        try:
            return load_state(self.path), None
        except StatePathError as e:
            self.blocked = f'{e}; left it as it is'
            return None, f'{self.blocked}; starting afresh, and the state will not be saved until it is moved'
        except CorruptStateError as e:
            try:
                aside = self.set_aside('corrupt')
            except OSError as move:   # e.g. a read-only folder: keep the file, and never save over it
                self.blocked = f'{e}; could not move it aside ({move.strerror or move})'
                return None, f'{self.blocked}; starting afresh, and the state will not be saved over it'
            return None, f'{e}; moved it to {aside} and starting afresh'

    def save(self, payload):
        """Saves atomically; StateSaveError (an OSError) naming the path and the cause when it cannot."""
        if self.blocked:
            raise StateSaveError(f'{self.path}: not saved ({self.blocked}); the learner keeps its state in memory')
        try:
            save_state(self.path, payload)
        except OSError as e:
            raise StateSaveError(f'{self.path}: cannot save the learner state ({e.strerror or e}); the learner '
                                 f'keeps its state in memory') from None
