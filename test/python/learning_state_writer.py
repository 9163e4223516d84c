"""Helper of test_learning_persistence.py (not a test): a learner session that updates and saves as fast as it
can, printing each update count once save_state has returned. The test kills it at random instants."""
import sys

import numpy as np

from gesture_learning.learning.session import LearnerSession


def main(path):
    cfg = {'gestures': [f'g{i}' for i in range(5)], 'reactions': [f'r{i}' for i in range(5)],
           'learner': {'kind': 'thompson', 'seed': 7}}
    s = LearnerSession(cfg, 'writer', state_path=path)
    s.resume()
    print(f'start {s.learner.updates}', flush=True)
    rng = np.random.default_rng(s.learner.updates)
    while True:
        s.react(f'g{rng.integers(5)}')
        s.feedback(bool(rng.random() < 0.5))
        print(s.learner.updates, flush=True)


if __name__ == '__main__':
    main(sys.argv[1])
