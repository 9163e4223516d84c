"""The gesture sets: the files of config/gesture_sets/ are the one list of them. Everything that lists sets (the
benchmark's choices, the shipped-model tests) asks here, so a set added there is known everywhere.

A set with emotional states (`states:`) drives the closed loop, and so has two recognisers: models/<name>/ for the
learner (its gestures) and models/<name>_reactions/ for the demonstrator (its reactions)."""
import os
from typing import List

from gesture_learning import package_paths, yaml_text

FOLDER = 'config/gesture_sets'    # in the package (package_paths: the source tree or the install space)
REACTIONS_SUFFIX = '_reactions'   # models/<set>_reactions/: the demonstrator's recogniser of the set's reactions


def names() -> List[str]:
    """Every gesture set, by name (config/gesture_sets/<name>.yaml), sorted."""
    return sorted(f[:-len('.yaml')] for f in os.listdir(package_paths.path(FOLDER)) if f.endswith('.yaml'))


def path(name: str) -> str:
    return package_paths.path(os.path.join(FOLDER, f'{name}.yaml'))


def read(name: str) -> dict:
    """The set's file as a mapping (YAML, the package's loader)."""
    with open(path(name), 'rb') as f:
        return yaml_text.load(f.read().decode('utf-8'))


def model_names() -> List[str]:
    """The model folders the sets need (models/<name>/, and models/<name>_reactions/ for a set with states)."""
    out = []
    for n in names():
        out.append(n)
        if read(n).get('states'):
            out.append(n + REACTIONS_SUFFIX)
    return out
