"""pytest setup: make src/ importable when the workspace's devel space is not sourced.

With build/ws/devel sourced, `gesture_learning` already resolves to the devel package, which extends its path to
src/gesture_learning and also holds the generated messages; then nothing is changed."""
import importlib.util
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
if importlib.util.find_spec('gesture_learning') is None:
    sys.path.insert(0, os.path.join(ROOT, 'src'))
