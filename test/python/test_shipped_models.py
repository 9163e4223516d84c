"""The shipped models (models/<set>/) are what the launch files load: each must read, its classifier must fit its
bank (one input per detector, then the pose summary), and its classes must be the ones its gesture set names, so a
retrained or hand-edited model that no longer fits its experiment fails here rather than in a run."""
import os

import pytest

from gesture_learning import classifier, gesture_sets, pose_summary
from gesture_learning.evolution import bank

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = os.path.join(ROOT, 'models')
# Learner models for every gesture set, demonstrator models for the reactions of the sets with states.
SHIPPED = gesture_sets.model_names()


def expected_classes(folder: str):
    reactions = folder.endswith(gesture_sets.REACTIONS_SUFFIX)
    gesture_set = gesture_sets.read(folder[:-len(gesture_sets.REACTIONS_SUFFIX)] if reactions else folder)
    return set(gesture_set['reactions' if reactions else 'gestures'])


@pytest.mark.parametrize('folder', SHIPPED)
def test_a_shipped_model_reads_fits_its_bank_and_names_its_set_classes(folder):
    path = os.path.join(MODELS, folder)
    detectors = bank.read_bank(os.path.join(path, 'detectors.yaml'))
    model = classifier.read(os.path.join(path, 'classifier.yaml'))
    summary = pose_summary.size(classifier.pose_summary_of(model))
    assert model['inputs'] == len(detectors['b']) + summary
    assert set(model['class_names']) == expected_classes(folder)
    assert os.path.exists(os.path.join(path, 'evaluation.json')), 'make train writes an evaluation beside each model'
