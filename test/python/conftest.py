"""pytest setup: make src/ importable when the workspace's devel space is not sourced.

With build/.ws/devel sourced, `gesture_learning` already resolves to the devel package, which extends its path to
src/gesture_learning and also holds the generated messages; then nothing is changed."""
import importlib.util
import os
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# hypothesis caches a character map in .hypothesis/ of the working directory even with database=None: keep the
# source tree (and an install's read-only share folder) clean.
os.environ.setdefault('HYPOTHESIS_STORAGE_DIRECTORY',
                      os.path.join(tempfile.gettempdir(), f'gesture_learning_hypothesis_{os.getuid()}'))
if importlib.util.find_spec('gesture_learning') is None:
    sys.path.insert(0, os.path.join(ROOT, 'src'))
