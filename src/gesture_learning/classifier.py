"""The classifier over detector outputs (and the pose summary, gesture_learning.pose_summary), written to
classifier.yaml as docs/MODEL_FORMATS.md specifies. The file names its `kind` (absent = rprop_mlp, every model
written before kinds existed); KINDS maps each kind to the one class that trains it, checks its file and computes
its logits, and `train` / `read` / `predict_proba` below dispatch on it (the C++ side: makeClassifier,
src/recognition/classifier.cpp). A new kind is one class here, one in C++, and their tests.

Kinds (`classifier.kind`):
- `rprop_mlp`, the thesis' network trained with Rprop, with two losses (`classifier.loss`):
  - `cross_entropy` (the default): softmax cross-entropy with an L2 weight penalty, by RpropSoftmaxMLP below; a
    linear output layer whose softmax is the class probabilities.
  - `squared_error`: OpenCV's cv::ml::ANN_MLP with RPROP (well kept, and the C++ side could even load OpenCV's own
    save), squared error on squashed outputs and no weight penalty; class probabilities by a softmax whose
    temperature is fitted on training data.
- `lda`: shrinkage linear discriminant analysis (scikit-learn, Ledoit-Wolf shrinkage) on the standardised inputs,
  or on the pose summary alone (`classifier.lda_inputs`), stored as its linear decision function.

Only training data ever reaches this module: evaluation code passes the test set to `predict_proba` and, for the
training-curve picture only, to `train(..., watch=...)`, whose result never changes what is trained.
"""
import os
from typing import Dict, List, Optional, Sequence, Tuple

import cv2
import numpy as np
from scipy.optimize import minimize_scalar

from gesture_learning import baselines, model_files, pose_summary
from gesture_learning import yaml_text
from gesture_learning.baselines import SEQUENCE_COLUMNS

CLASSIFIER_FORMAT = 'gesture_learning/classifier'
# The key under which a model dict holds what its kind's extra files carry (dtw_kernel: the prototype sequences):
# in memory only, never written into classifier.yaml (to_yaml drops it; write writes the files).
PROTOTYPES_KEY = 'prototype_sequences'


def _check_pose_summary_field(m: Dict, path: str) -> None:
    """A model file's `pose_summary` section, checked and normalised in place: time_bins and vertices are required
    in a file (settings may leave them to their defaults); ModelError naming the file and field."""
    for key in ('time_bins', 'vertices'):
        if isinstance(m['pose_summary'], dict) and key not in m['pose_summary']:
            raise ModelError(f"{path}: field 'pose_summary.{key}': missing")
    try:
        m['pose_summary'] = pose_summary.check_settings(m['pose_summary'])
    except pose_summary.PoseSummaryError as e:
        raise ModelError(f'{path}: field {e}') from None


def _targets(y: np.ndarray, k: int) -> np.ndarray:
    """One-hot targets in SIGMOID_SYM's range: +1 for the class, -1 elsewhere (OpenCV rescales them itself)."""
    t = -np.ones((len(y), k), dtype=np.float32)
    t[np.arange(len(y)), y] = 1.0
    return t


def _model_dict(mlp, class_names: Sequence[str], alpha: float, beta: float, seed: int, temperature: float) -> Dict:
    sizes = mlp.getLayerSizes().reshape(-1).astype(int)
    L = len(sizes) - 1
    w_in = mlp.getWeights(0).reshape(-1)
    layers = []
    for li in range(1, L + 1):
        M = mlp.getWeights(li)          # (n_in + 1) x n_out, last row = bias
        layers.append({'activation': 'sigmoid_sym', 'alpha': float(alpha), 'beta': float(beta),
                       'weights': [[float(v) for v in row] for row in M[:-1].T],
                       'bias': [float(v) for v in M[-1]]})
    w_out = mlp.getWeights(L + 1).reshape(-1)
    return {
        'format': CLASSIFIER_FORMAT, 'version': 1, 'kind': 'rprop_mlp',
        'class_names': [str(c) for c in class_names],
        'inputs': int(sizes[0]),
        'input_scale': [[float(w_in[2 * i]), float(w_in[2 * i + 1])] for i in range(sizes[0])],
        'layers': layers,
        'output_scale': [[float(w_out[2 * j]), float(w_out[2 * j + 1])] for j in range(sizes[-1])],
        'probabilities': {'method': 'softmax', 'temperature': float(temperature)},
        'trained_with': {'method': 'rprop', 'library': 'opencv ANN_MLP', 'seed': int(seed)},
    }


def scaled_outputs(model: Dict, F: np.ndarray) -> np.ndarray:
    """The MLP's scaled outputs o_j for detector outputs F (n, inputs), computed from the YAML contract alone."""
    F = np.asarray(F, dtype=np.float64)
    if F.ndim != 2 or F.shape[1] != model['inputs']:
        raise ValueError(f"classifier expects {model['inputs']} inputs, got shape {F.shape}")
    s = np.asarray(model['input_scale'], dtype=np.float64)
    x = F * s[:, 0] + s[:, 1]
    for layer in model['layers']:
        W = np.asarray(layer['weights'], dtype=np.float64)
        u = x @ W.T + np.asarray(layer['bias'], dtype=np.float64)
        if layer['activation'] == 'identity':
            x = u
            continue
        a, b = float(layer['alpha']), float(layer['beta'])
        x = b * np.tanh(0.5 * a * u)  # == b (1 - e^{-au}) / (1 + e^{-au}), without overflow for large |u|
    o = np.asarray(model['output_scale'], dtype=np.float64)
    return x * o[:, 0] + o[:, 1]


def softmax(o: np.ndarray, t: float) -> np.ndarray:
    z = t * o
    z = z - z.max(axis=1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=1, keepdims=True)


def mlp_logits(model: Dict, F: np.ndarray) -> np.ndarray:
    """rprop_mlp: temperature times the scaled outputs; their softmax is the class probabilities."""
    return float(model['probabilities']['temperature']) * scaled_outputs(model, F)


def predict_proba(model: Dict, F: Optional[np.ndarray], source: str = 'classifier',
                  sequences: Optional[Sequence[np.ndarray]] = None) -> np.ndarray:
    """Class probabilities (n, K) as docs/MODEL_FORMATS.md defines them, from the inputs F (n, D [+ P]) or, for a
    kind that reads the feature-graph sequences (needs_sequences: dtw_kernel), from `sequences` (F may then be
    None). ModelError naming `source` (e.g. the model file) when an input or a scaled output is not finite: finite
    weights can still overflow (an output_scale of 1e308 made every probability NaN), and NaN probabilities must
    not reach a decision."""
    cls = KINDS[kind_of(model)]
    if not getattr(cls, 'needs_sequences', False):
        F = np.asarray(F, dtype=np.float64)
        bad = ~np.isfinite(F).all(axis=1) if F.ndim == 2 else np.array([])
        if bad.any():
            raise ModelError(f'{source}: input row {int(np.flatnonzero(bad)[0])} holds NaN or infinite values')
    elif sequences is not None:
        for i, s in enumerate(sequences):
            if not np.isfinite(np.asarray(s, dtype=np.float64)).all():
                raise ModelError(f'{source}: sequence {i} holds NaN or infinite values')
    with np.errstate(over='ignore', invalid='ignore'):   # overflow is detected below, not warned about
        z = cls.logits(model, F, sequences) if getattr(cls, 'needs_sequences', False) else cls.logits(model, F)
    bad = ~np.isfinite(z).all(axis=1)
    if bad.any():
        raise ModelError(f'{source}: the scaled outputs of input row {int(np.flatnonzero(bad)[0])} are not finite '
                         f'(weights, output_scale or temperature too large for float64); no probabilities')
    return softmax(z, 1.0)


def _negative_log_likelihood(p: np.ndarray, y: np.ndarray, floor: float = 1e-300) -> np.ndarray:
    """-log p(y_n) per example for class probabilities p (n, K), floored so that a zero does not give infinity."""
    return -np.log(np.maximum(p[np.arange(len(y)), y], floor))


def _fit_temperature(o: np.ndarray, y: np.ndarray) -> float:
    """Temperature minimising the training negative log-likelihood, bounded to [0.1, 50] (training data only)."""
    def nll(t):
        return _negative_log_likelihood(softmax(o, t), y, floor=1e-12).mean()
    r = minimize_scalar(nll, bounds=(0.1, 50.0), method='bounded', options={'xatol': 1e-4})
    return float(r.x)


class RpropSoftmaxMLP:
    """sigmoid_sym hidden layers and a linear output layer, trained full-batch by iRprop- (Igel and Huesken 2003,
    "Empirical evaluation of the improved Rprop learning algorithms") on the softmax cross-entropy plus an L2
    penalty on the weights (not the biases):  loss = sum_n -log p(y_n | x_n) + l2_penalty / 2 * sum_layers |W|^2.

    Why by hand: ANN_MLP trains squared error on squashed outputs and has no weight penalty, and with ~100 inputs
    and 16 examples per class that network fits the training set by inputs that do not generalise (docs/
    EVOLUTION.md: 0.96-0.98 on ten gestures whatever its settings). scikit-learn's MLPClassifier has the loss and
    the penalty but trains by L-BFGS, Adam or SGD, not Rprop; PyTorch's Rprop would be a large dependency for the
    few lines below. The step sizes follow OpenCV's RPROP (x1.2 / x0.5, within [1e-6, 50], first step rprop_dw0).
    Inputs are standardised on the training data; the scaling is the model's input_scale."""
    ETA_PLUS, ETA_MINUS, STEP_MIN, STEP_MAX = 1.2, 0.5, 1e-6, 50.0

    def __init__(self, F: np.ndarray, hidden: List[int], k: int, settings: Dict, seed: int):
        rng = np.random.default_rng(int(seed))
        F = np.asarray(F, dtype=np.float64)
        mean, std = F.mean(axis=0), F.std(axis=0)
        std[std < 1e-8] = 1.0                           # a constant input stays 0 after scaling
        self.input_scale = np.stack([1.0 / std, -mean / std], axis=1)
        sizes = [F.shape[1]] + list(hidden) + [k]
        # Glorot-uniform initial weights, n_out x n_in as in the model file
        self.W = [rng.uniform(-1.0, 1.0, (b, a)) * np.sqrt(6.0 / (a + b)) for a, b in zip(sizes[:-1], sizes[1:])]
        self.b = [np.zeros(b) for b in sizes[1:]]
        self.alpha, self.beta = float(settings['alpha']), float(settings['beta'])
        self.l2 = float(settings['l2_penalty'])
        self.epsilon = float(settings['epsilon'])
        params = self.W + self.b
        self.step = [np.full_like(p, float(settings['rprop_dw0'])) for p in params]
        self.last_gradient = [np.zeros_like(p) for p in params]
        self.last_loss = None

    def _forward(self, F: np.ndarray) -> List[np.ndarray]:
        x = np.asarray(F, dtype=np.float64) * self.input_scale[:, 0] + self.input_scale[:, 1]
        acts = [x]
        for i, (W, b) in enumerate(zip(self.W, self.b)):
            u = acts[-1] @ W.T + b
            acts.append(u if i == len(self.W) - 1 else self.beta * np.tanh(0.5 * self.alpha * u))
        return acts

    def outputs(self, F: np.ndarray) -> np.ndarray:
        """The output layer's values (the logits), as scaled_outputs computes them from the model file."""
        return self._forward(F)[-1]

    def loss(self, F: np.ndarray, y: np.ndarray) -> float:
        """Mean cross-entropy per example (without the penalty)."""
        return float(_negative_log_likelihood(softmax(self.outputs(F), 1.0), y).mean())

    def fit(self, F: np.ndarray, y: np.ndarray, iterations: int) -> None:
        """`iterations` more full-batch iRprop- steps; stops early when the penalised loss changes by less than
        epsilon (relative), as ANN_MLP's TERM_CRITERIA_EPS does."""
        targets = np.eye(len(self.b[-1]))[y]
        for _ in range(int(iterations)):
            acts = self._forward(F)
            p = softmax(acts[-1], 1.0)
            loss = _negative_log_likelihood(p, y).sum() + 0.5 * self.l2 * sum(float((W ** 2).sum()) for W in self.W)
            if self.last_loss is not None and abs(self.last_loss - loss) <= self.epsilon * max(1.0, abs(loss)):
                self.last_loss = loss
                return
            self.last_loss = loss
            delta = p - targets                          # d loss / d logits
            grad_W, grad_b = [None] * len(self.W), [None] * len(self.W)
            for i in reversed(range(len(self.W))):
                grad_W[i] = delta.T @ acts[i] + self.l2 * self.W[i]
                grad_b[i] = delta.sum(axis=0)
                if i:  # through sigmoid_sym: f'(u) = alpha / (2 beta) * (beta^2 - f^2)
                    delta = (delta @ self.W[i]) * (0.5 * self.alpha / self.beta) * (self.beta ** 2 - acts[i] ** 2)
            for j, (param, g) in enumerate(zip(self.W + self.b, grad_W + grad_b)):
                agree = np.sign(g * self.last_gradient[j])
                self.step[j] = np.clip(np.where(agree > 0, self.step[j] * self.ETA_PLUS,
                                                np.where(agree < 0, self.step[j] * self.ETA_MINUS, self.step[j])),
                                       self.STEP_MIN, self.STEP_MAX)
                g = np.where(agree < 0, 0.0, g)          # iRprop-: after a sign change, no step and no memory
                param -= np.sign(g) * self.step[j]
                self.last_gradient[j] = g

    def model_dict(self, class_names: Sequence[str], seed: int, F=None, y=None) -> Dict:
        """The classifier.yaml contents. F, y (the training data) are not needed: the loss fitted the
        probabilities themselves."""
        layers = []
        for i, (W, b) in enumerate(zip(self.W, self.b)):
            layer = {'activation': 'identity'} if i == len(self.W) - 1 else \
                {'activation': 'sigmoid_sym', 'alpha': self.alpha, 'beta': self.beta}
            layer['weights'] = [[float(v) for v in row] for row in W]
            layer['bias'] = [float(v) for v in b]
            layers.append(layer)
        k = len(self.b[-1])
        return {
            'format': CLASSIFIER_FORMAT, 'version': 1, 'kind': 'rprop_mlp',
            'class_names': [str(c) for c in class_names],
            'inputs': int(self.input_scale.shape[0]),
            'input_scale': [[float(a), float(b)] for a, b in self.input_scale],
            'layers': layers,
            'output_scale': [[1.0, 0.0] for _ in range(k)],
            # t = 1: the loss fitted the probabilities themselves; refitting t on the same training data would only
            # make them sharper than the held-out data warrants
            'probabilities': {'method': 'softmax', 'temperature': 1.0},
            'trained_with': {'method': 'rprop', 'library': 'gesture_learning (iRprop-, numpy)',
                             'loss': 'cross_entropy', 'l2_penalty': self.l2, 'seed': int(seed)},
        }


def _create(n_in: int, hidden: List[int], k: int, settings: Dict, seed: int):
    cv2.setRNGSeed(int(seed))            # ANN_MLP draws its initial weights from OpenCV's RNG
    mlp = cv2.ml.ANN_MLP_create()
    mlp.setLayerSizes(np.array([n_in] + hidden + [k], dtype=np.int32))
    mlp.setActivationFunction(cv2.ml.ANN_MLP_SIGMOID_SYM, float(settings['alpha']), float(settings['beta']))
    mlp.setTrainMethod(cv2.ml.ANN_MLP_RPROP, float(settings['rprop_dw0']))
    return mlp


def with_input_noise(F: np.ndarray, y: np.ndarray, copies: int, relative_std: float, seed: int):
    """F and y with `copies` jittered copies of every example appended: Gaussian noise of `relative_std` times each
    input's standard deviation over F. Training with input noise is a weight penalty in disguise (Bishop 1995,
    "Training with noise is equivalent to Tikhonov regularization"): ANN_MLP has no weight decay, and with ~100
    inputs and 16 examples per class an unpenalised MLP fits the training set by inputs that do not generalise.
    The jitter changes training only; the model file and inference stay as they are."""
    if copies <= 0 or relative_std <= 0:
        return F, y
    rng = np.random.default_rng(int(seed))
    scale = (F.std(axis=0) * float(relative_std)).astype(np.float32)
    jittered = [F + rng.standard_normal(F.shape).astype(np.float32) * scale for _ in range(int(copies))]
    return np.concatenate([F] + jittered), np.concatenate([y] * (int(copies) + 1))


def _input_noise(settings: Dict) -> Tuple[int, float]:
    """(copies, relative std) of the classifier settings' input noise (bank.EVOLUTION declares both); (0, 0.0)
    when it is off."""
    copies, std = int(settings['noise_copies']), float(settings['noise_std'])
    return (copies, std) if copies > 0 and std > 0 else (0, 0.0)


class _OpenCvMLP:
    """ANN_MLP behind the interface of RpropSoftmaxMLP (fit more iterations, outputs, loss), for the
    `squared_error` loss: training continues with UPDATE_WEIGHTS, so a curve can be recorded in chunks."""

    def __init__(self, F, y, k, settings, seed):
        self.mlp = _create(F.shape[1], [int(h) for h in settings['hidden_layers']], k, settings, seed)
        self.k, self.flags, self.epsilon = k, 0, float(settings['epsilon'])
        self.alpha, self.beta = float(settings['alpha']), float(settings['beta'])
        self.data = cv2.ml.TrainData_create(F, cv2.ml.ROW_SAMPLE, _targets(y, k))

    def fit(self, F, y, iterations):  # F, y: those of the constructor (TrainData holds them)
        self.mlp.setTermCriteria((cv2.TERM_CRITERIA_MAX_ITER | cv2.TERM_CRITERIA_EPS, int(iterations), self.epsilon))
        self.mlp.train(self.data, self.flags)
        self.flags = cv2.ml.ANN_MLP_UPDATE_WEIGHTS

    def outputs(self, F):
        return self.mlp.predict(np.asarray(F, dtype=np.float32))[1]

    def loss(self, F, y):
        """Mean squared error against the +-1 targets."""
        return float(((self.outputs(F) - _targets(y, self.k)) ** 2).mean())

    def model_dict(self, class_names, seed, F, y):
        """The classifier.yaml contents, with the softmax temperature fitted on the training data F, y."""
        model = _model_dict(self.mlp, class_names, self.alpha, self.beta, seed, 1.0)
        model['trained_with']['loss'] = 'squared_error'
        model['probabilities']['temperature'] = _fit_temperature(scaled_outputs(model, F), y)
        return model


def _run(F, y, k, settings, seed, iterations, watch_sets):
    """Rprop in chunks of `curve_every` iterations on F, y with the input noise of `settings`, by the network of
    `settings['loss']`; after each chunk the accuracy on every (F, y) of watch_sets is recorded. Returns (network,
    iterations list, accuracies per watch set, losses on the noiseless training data)."""
    chunk = max(1, min(int(settings['curve_every']), iterations))
    F_noisy, y_noisy = with_input_noise(F, y, *_input_noise(settings), seed)
    if settings['loss'] == 'cross_entropy':
        net = RpropSoftmaxMLP(F_noisy, [int(h) for h in settings['hidden_layers']], k, settings, seed)
    else:
        net = _OpenCvMLP(F_noisy, y_noisy, k, settings, seed)
    its, accs, errs = [], [[] for _ in watch_sets], []
    done = 0
    while done < iterations:
        step = min(chunk, iterations - done)
        net.fit(F_noisy, y_noisy, step)
        done += step
        its.append(done)
        errs.append(net.loss(F, y))
        for a, (Fw, yw) in zip(accs, watch_sets):
            a.append(float((net.outputs(Fw).argmax(1) == yw).mean()))
    return net, its, accs, errs


def train(F: np.ndarray, y: np.ndarray, class_names: Sequence[str], settings: Dict, seed: int,
          watch: Optional[Tuple[np.ndarray, np.ndarray]] = None,
          pose_summary_settings: Optional[Dict] = None,
          sequences: Optional[Sequence[np.ndarray]] = None) -> Tuple[Dict, Dict]:
    """Trains the classifier of kind settings['kind'] (the `classifier` section of bank.load_settings) on inputs F
    (n, D [+ P]) = [detector outputs, pose summary] with labels y (0..K-1), or for a kind that needs_sequences on
    the training examples' feature-graph `sequences`; returns (model dict, curve)."""
    kind = settings['kind']
    if kind not in KINDS:
        raise ValueError(f"classifier.kind: unknown kind {kind!r}; known: {', '.join(KINDS)}")
    if needs_sequences(kind):
        return KINDS[kind].train(F, y, class_names, settings, seed, watch, pose_summary_settings, sequences)
    return KINDS[kind].train(F, y, class_names, settings, seed, watch, pose_summary_settings)


def needs_sequences(kind: str) -> bool:
    """Whether the kind classifies the feature-graph sequences themselves (so a matrix-only dataset cannot
    train or evaluate it)."""
    return bool(getattr(KINDS.get(kind), 'needs_sequences', False))


def train_rprop_mlp(F: np.ndarray, y: np.ndarray, class_names: Sequence[str], settings: Dict, seed: int,
                    watch: Optional[Tuple[np.ndarray, np.ndarray]] = None,
                    pose_summary_settings: Optional[Dict] = None) -> Tuple[Dict, Dict]:
    """Trains the MLP on inputs F (n, D [+ P]) with labels y (0..K-1); returns (model dict, curve). F is
    pose_summary.classifier_inputs(detector outputs, summaries); `pose_summary_settings` (time_bins > 0) is written
    into the model so that inference computes the same summary.

    The number of RPROP iterations is chosen by stratified cross-validation *inside the training data*
    (`validation_folds`; 0 = always max_iterations), then the model is trained on all training data for that many
    iterations. `settings` is the `classifier` section of bank.load_settings (every key present: the defaults are
    declared there only). `watch` = (F_test, y_test) adds the test accuracy to the curve, for the picture only."""
    F = np.asarray(F, dtype=np.float32)
    y = np.asarray(y, dtype=np.int64)
    k = len(class_names)
    if len(np.unique(y)) < 2:
        raise ValueError('classifier: training data holds one class only')
    if F.ndim != 2 or len(F) != len(y):
        raise ValueError(f'classifier: inputs {F.shape} do not match {len(y)} labels')
    total = int(settings['max_iterations'])
    folds = int(settings['validation_folds'])
    chosen = total
    cv_curve = []
    if folds >= 2 and np.bincount(y, minlength=k)[np.unique(y)].min() >= folds:
        from sklearn.model_selection import StratifiedKFold
        per_fold = []
        for fi, (a, b) in enumerate(StratifiedKFold(folds, shuffle=True, random_state=int(seed)).split(F, y)):
            _, its, (acc,), _ = _run(F[a], y[a], k, settings, int(seed) + 1 + fi, total, [(F[b], y[b])])
            per_fold.append(acc)
        cv_curve = [float(v) for v in np.mean(per_fold, axis=0)]
        chosen = int(its[int(np.argmax(cv_curve))])     # earliest best
    watch_sets = [(F, y)] + ([(np.asarray(watch[0], dtype=np.float32), np.asarray(watch[1]))] if watch else [])
    net, its, accs, errs = _run(F, y, k, settings, seed, chosen, watch_sets)
    curve = {'iteration': its, 'train_accuracy': accs[0], 'train_error': errs,
             'test_accuracy': accs[1] if watch else [], 'chosen_iterations': chosen,
             'validation_iteration': its if not cv_curve else None, 'validation_accuracy': cv_curve}
    if cv_curve:
        chunk = max(1, min(int(settings['curve_every']), total))
        curve['validation_iteration'] = [min(total, chunk * (i + 1)) for i in range(len(cv_curve))]
    model = net.model_dict(class_names, seed, F, y)
    train.last_mlp = getattr(net, 'mlp', None)  # ANN_MLP: for tests comparing the YAML contract with OpenCV itself
    model['trained_with']['iterations'] = chosen
    copies, std = _input_noise(settings)
    if copies:
        model['trained_with']['input_noise'] = {'copies': copies, 'std': std}
    if pose_summary_settings and pose_summary.size(pose_summary_settings):
        ps = pose_summary.check_settings(pose_summary_settings)
        if pose_summary.size(ps) >= F.shape[1]:
            raise ValueError(f"classifier: {F.shape[1]} inputs leave no room for the detectors beside a pose summary "
                             f"of {pose_summary.size(ps)} values")
        model['pose_summary'] = ps
    return model, curve


def pose_summary_of(model: Dict) -> Dict:
    """The model's pose-summary settings; time_bins 0 (detectors only) for models without one."""
    return model.get('pose_summary') or pose_summary.check_settings({})


def to_yaml(model: Dict) -> str:
    """classifier.yaml's text (without what the kind's extra files carry)."""
    return yaml_text.dump({k: v for k, v in model.items() if k != PROTOTYPES_KEY}, sort_keys=False,
                          default_flow_style=None, width=1 << 30)


def write(path: str, model: Dict) -> None:
    """Writes classifier.yaml and the kind's extra files beside it (dtw_kernel: prototypes.yaml), those first, so
    that a classifier.yaml never names a file that is not there yet."""
    extra = getattr(KINDS.get(kind_of(model)), 'extra_yaml', None)
    for name, text in (extra(model) if extra else {}).items():
        model_files.write_atomically(os.path.join(os.path.dirname(os.path.abspath(path)), name), text)
    model_files.write_atomically(path, to_yaml(model))


class ModelError(ValueError):
    """A classifier.yaml that cannot be used, or a model whose results are not finite; the message names the file
    (or the given source) and the field."""


def _finite_numbers(v, field: str, path: str, n: int) -> List[float]:
    if not isinstance(v, list) or len(v) != n:
        raise ModelError(f"{path}: field '{field}': expected a list of {n} numbers")
    for i, x in enumerate(v):
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not np.isfinite(x):
            raise ModelError(f"{path}: field '{field}[{i}]': expected a finite number, got {x!r}")
    return v


def _require(m: Dict, path: str, fields: Sequence[str]) -> None:
    for field in fields:
        if field not in m:
            raise ModelError(f"{path}: field '{field}' is missing")


def _check_common(m: Dict, path: str, uses_detectors: bool = True) -> None:
    """The fields every kind shares, checked as the C++ reader does (src/recognition/model.cpp
    readClassifierCommon): class_names, inputs and the optional pose_summary (normalised in place)."""
    _require(m, path, ('class_names', 'inputs'))
    names = m['class_names']
    if not isinstance(names, list) or not names or not all(isinstance(n, str) and n for n in names):
        raise ModelError(f"{path}: field 'class_names': expected a non-empty list of non-empty names")
    if len(set(names)) != len(names):
        raise ModelError(f"{path}: field 'class_names': a name appears twice")
    n_in = m['inputs']
    if isinstance(n_in, bool) or not isinstance(n_in, int) or n_in < 1:
        raise ModelError(f"{path}: field 'inputs': must be a positive integer, got {n_in!r}")
    if 'pose_summary' in m:
        _check_pose_summary_field(m, path)
    size = pose_summary.size(pose_summary_of(m))
    if uses_detectors and size >= n_in:
        raise ModelError(f"{path}: field 'pose_summary': its {size} values leave no input for the detectors "
                         f"(inputs {n_in})")
    if not uses_detectors and size != n_in:
        raise ModelError(f"{path}: field 'inputs': the model reads the pose summary alone (inputs_from: "
                         f"pose_summary), whose {size} values differ from inputs {n_in}")


def _check_scale(m: Dict, path: str, field: str, n: int) -> None:
    if not isinstance(m[field], list) or len(m[field]) != n:
        raise ModelError(f"{path}: field '{field}': expected {n} [a, b] pairs")
    for i, pair in enumerate(m[field]):
        _finite_numbers(pair, f'{field}[{i}]', path, 2)


def _check(m: Dict, path: str) -> None:
    """rprop_mlp: the checks of the C++ reader (src/recognition/model.cpp readRpropMlp): shapes, finite numbers."""
    _require(m, path, ('input_scale', 'layers', 'output_scale', 'probabilities'))
    names, n_in = m['class_names'], m['inputs']
    for field, n in (('input_scale', n_in), ('output_scale', len(names))):
        if not isinstance(m[field], list) or len(m[field]) != n:
            raise ModelError(f"{path}: field '{field}': expected {n} [a, b] pairs")
        for i, pair in enumerate(m[field]):
            _finite_numbers(pair, f'{field}[{i}]', path, 2)
    layers = m['layers']
    if not isinstance(layers, list) or not layers:
        raise ModelError(f"{path}: field 'layers': expected a non-empty list of layers")
    for li, layer in enumerate(layers):
        field = f'layers[{li}]'
        if not isinstance(layer, dict):
            raise ModelError(f"{path}: field '{field}': expected a mapping")
        if layer.get('activation') not in ('sigmoid_sym', 'identity'):
            raise ModelError(f"{path}: field '{field}.activation': expected 'sigmoid_sym' or 'identity', got "
                             f"{layer.get('activation')!r}")
        if layer['activation'] == 'sigmoid_sym':
            for k in ('alpha', 'beta'):
                _finite_numbers([layer.get(k)], f'{field}.{k}', path, 1)
        w = layer.get('weights')
        if not isinstance(w, list) or not w:
            raise ModelError(f"{path}: field '{field}.weights': expected a list of rows (n_out x n_in)")
        for j, row in enumerate(w):
            _finite_numbers(row, f'{field}.weights[{j}]', path, n_in)
        _finite_numbers(layer.get('bias'), f'{field}.bias', path, len(w))
        n_in = len(w)
    if n_in != len(names):
        raise ModelError(f"{path}: the last layer has {n_in} outputs but 'class_names' names {len(names)}")
    prob = m['probabilities']
    if not isinstance(prob, dict) or prob.get('method') != 'softmax':
        raise ModelError(f"{path}: field 'probabilities.method': only 'softmax' is known")
    t = prob.get('temperature')
    _finite_numbers([t], 'probabilities.temperature', path, 1)
    if t <= 0:
        raise ModelError(f"{path}: field 'probabilities.temperature': must be positive, got {t!r}")


def kind_of(model: Dict) -> str:
    """The model's kind; models written before kinds existed are rprop_mlp."""
    return model.get('kind', 'rprop_mlp')


def _own_inputs(model: Dict, F: np.ndarray) -> np.ndarray:
    """The columns of F = [detector outputs, pose summary] the model reads: all of them, or with
    `inputs_from: pose_summary` the last `inputs` (the pose summary)."""
    F = np.asarray(F, dtype=np.float64)
    n = model['inputs']
    if model.get('inputs_from') == 'pose_summary':
        if F.ndim != 2 or F.shape[1] < n:
            raise ValueError(f'classifier expects at least {n} inputs (the pose summary last), got shape {F.shape}')
        return F[:, F.shape[1] - n:]
    if F.ndim != 2 or F.shape[1] != n:
        raise ValueError(f'classifier expects {n} inputs, got shape {F.shape}')
    return F


class RpropMlp:
    """kind rprop_mlp: the thesis' multi-layer perceptron (train_rprop_mlp; fields in docs/MODEL_FORMATS.md)."""
    kind = 'rprop_mlp'
    train = staticmethod(train_rprop_mlp)
    logits = staticmethod(mlp_logits)

    @staticmethod
    def check(m: Dict, path: str) -> None:
        _check_common(m, path)
        _check(m, path)


LDA_INPUTS = ('detectors_and_pose_summary', 'pose_summary')


class Lda:
    """kind lda: shrinkage LDA (scikit-learn LinearDiscriminantAnalysis, solver lsqr, Ledoit-Wolf shrinkage) on the
    standardised inputs, stored as its linear decision function: p = softmax(coef (a x + b) + intercept), which is
    LinearDiscriminantAnalysis.predict_proba (two classes: the first row of coef and intercept is zero, so the
    softmax is sklearn's logistic of the one decision value)."""
    kind = 'lda'

    @staticmethod
    def train(F, y, class_names, settings, seed, watch=None, pose_summary_settings=None):
        from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
        from sklearn.preprocessing import StandardScaler
        F = np.asarray(F, dtype=np.float64)
        y = np.asarray(y, dtype=np.int64)
        k = len(class_names)
        if F.ndim != 2 or len(F) != len(y):
            raise ValueError(f'classifier: inputs {F.shape} do not match {len(y)} labels')
        missing = sorted(set(range(k)) - set(int(v) for v in y))
        if missing:
            raise ValueError(f"classifier (lda): the training data holds no example of "
                             f"{', '.join(str(class_names[i]) for i in missing)}; lda needs every class")
        ps = pose_summary.check_settings(pose_summary_settings or {})
        size = pose_summary.size(ps)
        inputs_from = settings['lda_inputs']
        model = {'format': CLASSIFIER_FORMAT, 'version': 1, 'kind': 'lda',
                 'class_names': [str(c) for c in class_names], 'inputs_from': inputs_from}
        if inputs_from == 'pose_summary':
            if not size:
                raise ValueError('classifier.lda_inputs is pose_summary, but pose_summary.time_bins is 0: '
                                 'there is no pose summary to classify')
            X = F[:, F.shape[1] - size:]
        else:
            if size >= F.shape[1]:
                raise ValueError(f'classifier: {F.shape[1]} inputs leave no room for the detectors beside a pose '
                                 f'summary of {size} values')
            X = F
        model['inputs'] = int(X.shape[1])
        if size:
            model['pose_summary'] = ps
        scaler = StandardScaler().fit(X)
        lda = LinearDiscriminantAnalysis(solver='lsqr', shrinkage='auto').fit(scaler.transform(X), y)
        coef, intercept = np.asarray(lda.coef_, dtype=np.float64), np.asarray(lda.intercept_, dtype=np.float64)
        if k == 2:     # sklearn keeps one row for two classes: the logit of the second class
            coef = np.vstack([np.zeros_like(coef), coef])
            intercept = np.concatenate([[0.0], intercept])
        model['input_scale'] = [[float(1.0 / sc), float(-mu / sc)] for mu, sc in zip(scaler.mean_, scaler.scale_)]
        model['coef'] = [[float(v) for v in row] for row in coef]
        model['intercept'] = [float(v) for v in intercept]
        model['trained_with'] = {'method': 'lda', 'library': 'scikit-learn LinearDiscriminantAnalysis',
                                 'solver': 'lsqr', 'shrinkage': 'auto (Ledoit-Wolf)', 'seed': int(seed)}
        train.last_lda = make_pipeline_of(scaler, lda)   # for tests comparing the YAML contract with sklearn itself
        acc = float((lda.predict(scaler.transform(X)) == y).mean())
        test = []
        if watch is not None:
            test = [float((predict_proba(model, watch[0]).argmax(1) == np.asarray(watch[1])).mean())]
        curve = {'iteration': [1], 'train_accuracy': [acc], 'train_error': [], 'test_accuracy': test,
                 'chosen_iterations': 1, 'validation_iteration': None, 'validation_accuracy': []}
        return model, curve

    @staticmethod
    def logits(model: Dict, F: np.ndarray) -> np.ndarray:
        X = _own_inputs(model, F)
        s = np.asarray(model['input_scale'], dtype=np.float64)
        return (X * s[:, 0] + s[:, 1]) @ np.asarray(model['coef'], dtype=np.float64).T + \
            np.asarray(model['intercept'], dtype=np.float64)

    @staticmethod
    def check(m: Dict, path: str) -> None:
        """The checks of the C++ reader (src/recognition/classifier.cpp readLda)."""
        inputs_from = m.get('inputs_from', LDA_INPUTS[0])   # absent: written before the field existed
        if inputs_from not in LDA_INPUTS:
            raise ModelError(f"{path}: field 'inputs_from': expected {' or '.join(map(repr, LDA_INPUTS))}, "
                             f"got {inputs_from!r}")
        _check_common(m, path, uses_detectors=inputs_from != 'pose_summary')
        _require(m, path, ('input_scale', 'coef', 'intercept'))
        names, n_in = m['class_names'], m['inputs']
        _check_scale(m, path, 'input_scale', n_in)
        coef = m['coef']
        if not isinstance(coef, list):
            raise ModelError(f"{path}: field 'coef': expected a list of K rows (one per class, inputs numbers each)")
        if len(coef) != len(names):
            raise ModelError(f"{path}: field 'coef': has {len(coef)} rows but class_names lists {len(names)} classes")
        for j, row in enumerate(coef):
            _finite_numbers(row, f'coef[{j}]', path, n_in)
        _finite_numbers(m['intercept'], 'intercept', path, len(names))


PROTOTYPES_FORMAT = 'gesture_learning/prototypes'
# The grids the inner cross-validation of dtw_kernel chooses from (training data only): sigma as a multiple of the
# median DTW distance between training sequences (so the grid does not depend on the units of the columns), and
# the inverse L2 penalty C of the logistic regression.
DTW_SIGMA_SCALES = (0.25, 0.5, 1.0, 2.0)
DTW_C_GRID = (1.0, 10.0, 100.0, 1000.0)


def resample_sequence(seq: np.ndarray, frames: int) -> np.ndarray:
    """An encoded sequence (N x 34) resampled to `frames` rows by cv2.resize INTER_AREA (frame averaging when
    shortened, as the affinity matrices are; OpenCV's own code in both languages, so C++ gets the same float32
    values), float32."""
    seq = np.ascontiguousarray(seq, dtype=np.float32)
    if seq.ndim != 2 or not len(seq):
        raise ValueError(f'dtw_kernel: a sequence must be a non-empty N x columns array, got shape {seq.shape}')
    if seq.shape[0] == frames:
        return seq.copy()
    return cv2.resize(seq, (seq.shape[1], int(frames)), interpolation=cv2.INTER_AREA)


def prepare_sequence(model: Dict, seq: np.ndarray) -> np.ndarray:
    """What dtw_kernel compares: the sequence resampled to model['frames'] rows, then each column scaled
    (a x + b in float64, stored as float32, as the prototypes are)."""
    s = np.asarray(model['column_scale'], dtype=np.float64)
    r = resample_sequence(seq, int(model['frames'])).astype(np.float64)
    if r.shape[1] != len(s):
        raise ValueError(f"dtw_kernel: sequences of {r.shape[1]} columns, the model takes {len(s)}")
    return (r * s[:, 0] + s[:, 1]).astype(np.float32)


def _medoids(D: np.ndarray, members: np.ndarray, m: int) -> List[int]:
    """`m` medoids of `members` under the distances D, greedily (the BUILD step of PAM, Kaufman and Rousseeuw):
    each step adds the member that lowers the members' summed distance to their nearest chosen one most; ties go
    to the earlier member. Deterministic."""
    members = np.asarray(members)
    if m >= len(members):
        return [int(i) for i in members]
    sub = D[np.ix_(members, members)]
    nearest = np.full(len(members), np.inf)
    chosen: List[int] = []
    for _ in range(m):
        totals = np.minimum(sub, nearest[None, :]).sum(axis=1)
        totals[chosen] = np.inf
        best = int(np.argmin(totals))
        chosen.append(best)
        nearest = np.minimum(nearest, sub[best])
    return [int(members[i]) for i in sorted(chosen)]


def _prototype_rows(D: np.ndarray, y: np.ndarray, per_class: int) -> np.ndarray:
    """Rows of the training set kept as prototypes: all (per_class 0) or `per_class` medoids of each class."""
    if per_class <= 0:
        return np.arange(len(y))
    rows: List[int] = []
    for c in np.unique(y):
        rows += _medoids(D, np.flatnonzero(y == c), per_class)
    return np.array(sorted(rows), dtype=np.int64)


def _fit_logistic(K: np.ndarray, y: np.ndarray, C: float, seed: int):
    from sklearn.linear_model import LogisticRegression
    return LogisticRegression(C=float(C), max_iter=5000, random_state=int(seed)).fit(K, y)


class DtwKernel:
    """kind dtw_kernel: a multinomial logistic regression (scikit-learn) over DTW-kernel similarities
    k_p = exp(-d_p / sigma) of the segment's feature-graph sequence to P stored training sequences (the
    prototypes), d_p = baselines.dtw_distance (the DTW-1NN baseline's distance) after both are resampled to
    `frames` rows and their columns scaled. p = softmax(coef k + intercept), which is LogisticRegression's
    predict_proba (two classes: the first row of coef and intercept is zero). sigma (a multiple of the median
    training distance) and C are chosen by stratified cross-validation inside the training data
    (classifier.validation_folds), by accuracy, then log-loss.

    The cost trade-off (docs/MODEL_FORMATS.md has the measurements): a full-resolution DTW (60 frames, 34 columns,
    band 0.2) against 200 prototypes is ~10 M flops per segment (3.6 ms in C++); resampled to classifier.dtw_frames
    = 20 rows it is ~9x less (0.74 ms per classification in all) at the DTW-1NN baseline's accuracy on ten gestures
    (0.980); 30 rows gained a point (0.990) but cost 1.04 ms, and classifier.dtw_prototypes_per_class (medoids)
    cuts the cost further for little accuracy (5 per class: 0.53 ms, 0.978).
    Needs the sequences: train and predict_proba take them beside F (which this kind ignores)."""
    kind = 'dtw_kernel'
    needs_sequences = True

    @staticmethod
    def train(F, y, class_names, settings, seed, watch=None, pose_summary_settings=None, sequences=None):
        from sklearn.model_selection import StratifiedKFold
        y = np.asarray(y, dtype=np.int64)
        k = len(class_names)
        if sequences is None:
            raise ValueError('classifier.kind dtw_kernel needs the feature-graph sequences of the training data')
        if len(sequences) != len(y):
            raise ValueError(f'classifier (dtw_kernel): {len(sequences)} sequences do not match {len(y)} labels')
        missing = sorted(set(range(k)) - set(int(v) for v in y))
        if missing:
            raise ValueError(f"classifier (dtw_kernel): the training data holds no example of "
                             f"{', '.join(str(class_names[i]) for i in missing)}; dtw_kernel needs every class")
        frames, band = int(settings['dtw_frames']), float(settings['dtw_band_fraction'])
        per_class = int(settings['dtw_prototypes_per_class'])
        ps = pose_summary.check_settings(pose_summary_settings or {})
        if settings['dtw_pose_summary'] and not pose_summary.size(ps):
            raise ValueError('classifier.dtw_pose_summary is true, but pose_summary.time_bins is 0: there is no pose '
                             'summary to add to the similarities')
        P = pose_summary.summarise_all(sequences, ps) if settings['dtw_pose_summary'] else np.zeros((len(y), 0))
        R = [resample_sequence(s, frames).astype(np.float64) for s in sequences]
        if len({r.shape[1] for r in R}) != 1:
            raise ValueError('classifier (dtw_kernel): sequences of different widths')
        # Columns standardised over the training frames: a column's unit (head heights, a 0/1 flag, a detail
        # count, motion energy) must not decide its weight in the distance; a constant column keeps scale 1.
        stacked = np.concatenate(R)
        mean, std = stacked.mean(axis=0), stacked.std(axis=0)
        std[std < 1e-6] = 1.0
        model = {'format': CLASSIFIER_FORMAT, 'version': 1, 'kind': 'dtw_kernel',
                 'class_names': [str(c) for c in class_names], 'inputs': int(stacked.shape[1]),
                 'frames': frames, 'band_fraction': band,
                 'column_scale': [[float(1.0 / s), float(-m / s)] for m, s in zip(mean, std)]}
        if P.shape[1]:     # standardised on the training rows, as lda's inputs
            mu, sd = P.mean(axis=0), P.std(axis=0)
            sd[sd < 1e-8] = 1.0
            model['pose_summary'] = ps
            model['pose_scale'] = [[float(1.0 / d), float(-m / d)] for m, d in zip(mu, sd)]
            P = _scaled_pose_summary(model, P)
        X = [prepare_sequence(model, s) for s in sequences]
        D = baselines.dtw_distance_matrix(X, band)
        folds = int(settings['validation_folds'])
        best, scores = (1.0, DTW_C_GRID[0]), []
        if folds >= 2 and np.bincount(y, minlength=k).min() >= folds:
            for scale in DTW_SIGMA_SCALES:
                for C in DTW_C_GRID:
                    acc, nll = [], []
                    for a, b in StratifiedKFold(folds, shuffle=True, random_state=int(seed)).split(D, y):
                        protos = a[_prototype_rows(D[np.ix_(a, a)], y[a], per_class)]
                        sigma = scale * _median_distance(D[np.ix_(a, a)])
                        lr = _fit_logistic(np.hstack([np.exp(-D[np.ix_(a, protos)] / sigma), P[a]]), y[a], C, seed)
                        p = np.full((len(b), k), 1e-12)
                        p[:, lr.classes_] = lr.predict_proba(np.hstack([np.exp(-D[np.ix_(b, protos)] / sigma), P[b]]))
                        acc.append(float((p.argmax(1) == y[b]).mean()))
                        nll.append(float(_negative_log_likelihood(p, y[b], floor=1e-12).mean()))
                    scores.append((float(np.mean(acc)), -float(np.mean(nll)), scale, C))
            _, _, scale, C = max(scores, key=lambda s: (s[0], s[1]))
            best = (scale, C)
        scale, C = best
        protos = _prototype_rows(D, y, per_class)
        sigma = scale * _median_distance(D)
        lr = _fit_logistic(np.hstack([np.exp(-D[:, protos] / sigma), P]), y, C, seed)
        coef, intercept = np.asarray(lr.coef_, dtype=np.float64), np.asarray(lr.intercept_, dtype=np.float64)
        if k == 2:     # sklearn keeps one row for two classes: the logit of the second class
            coef = np.vstack([np.zeros_like(coef), coef])
            intercept = np.concatenate([[0.0], intercept])
        model.update({
            'sigma': float(sigma), 'prototypes_file': 'prototypes.yaml', 'prototypes': int(len(protos)),
            'coef': [[float(v) for v in row] for row in coef], 'intercept': [float(v) for v in intercept],
            'trained_with': {'method': 'logistic regression over DTW-kernel similarities',
                             'library': 'scikit-learn LogisticRegression (lbfgs, multinomial)', 'C': float(C),
                             'sigma_scale': float(scale), 'prototypes_per_class': per_class,
                             'pose_summary': bool(P.shape[1]),
                             'validation_folds': folds, 'seed': int(seed)},
            PROTOTYPES_KEY: {'labels': [str(class_names[y[i]]) for i in protos],
                             'sequences': np.stack([X[i] for i in protos])},
        })
        train.last_logistic = lr   # for tests comparing the YAML contract with sklearn itself
        acc = float((lr.predict(np.hstack([np.exp(-D[:, protos] / sigma), P])) == y).mean())
        curve = {'iteration': [1], 'train_accuracy': [acc], 'train_error': [], 'test_accuracy': [],
                 'chosen_iterations': 1, 'validation_iteration': None,
                 'validation_accuracy': []}
        return model, curve

    @staticmethod
    def similarities(model: Dict, sequences: Sequence[np.ndarray]) -> np.ndarray:
        """(n, P [+ S]) kernel values exp(-d / sigma) of each sequence to the prototypes, then (with a
        pose_summary) the sequence's scaled pose summary: what coef multiplies."""
        protos = list(model[PROTOTYPES_KEY]['sequences'])
        band, sigma = float(model['band_fraction']), float(model['sigma'])
        K = np.stack([np.exp(-baselines.dtw_distances(prepare_sequence(model, s), protos, band) / sigma)
                      for s in sequences]) if len(sequences) else np.zeros((0, len(protos)))
        ps = model.get('pose_summary')
        if not ps or not pose_summary.size(ps):
            return K
        return np.hstack([K, _scaled_pose_summary(model, pose_summary.summarise_all(sequences, ps))])

    @staticmethod
    def logits(model: Dict, F: np.ndarray, sequences: Optional[Sequence[np.ndarray]] = None) -> np.ndarray:
        if sequences is None:
            raise ValueError('classifier kind dtw_kernel classifies feature-graph sequences: none were given')
        return DtwKernel.similarities(model, sequences) @ np.asarray(model['coef'], dtype=np.float64).T + \
            np.asarray(model['intercept'], dtype=np.float64)

    @staticmethod
    def check(m: Dict, path: str) -> None:
        """The checks of the C++ reader (src/recognition/dtw_kernel.cpp readDtwKernel)."""
        _require(m, path, ('class_names', 'inputs', 'frames', 'band_fraction', 'column_scale', 'sigma',
                           'prototypes_file', 'prototypes', 'coef', 'intercept'))
        names = m['class_names']
        if not isinstance(names, list) or not names or not all(isinstance(n, str) and n for n in names):
            raise ModelError(f"{path}: field 'class_names': expected a non-empty list of non-empty names")
        if len(set(names)) != len(names):
            raise ModelError(f"{path}: field 'class_names': a name appears twice")
        if m['inputs'] != SEQUENCE_COLUMNS or isinstance(m['inputs'], bool):
            raise ModelError(f"{path}: field 'inputs': dtw_kernel reads the {SEQUENCE_COLUMNS} columns of an encoded "
                             f"sequence, got {m['inputs']!r}")
        extra = 0
        if 'pose_summary' in m:     # optional: the scaled pose summary follows the similarities
            _check_pose_summary_field(m, path)
            extra = pose_summary.size(m['pose_summary'])
            if extra:
                _require(m, path, ('pose_scale',))
                _check_scale(m, path, 'pose_scale', extra)
        for field, lo, hi in (('frames', 2, 10000), ('prototypes', 1, 1_000_000)):
            v = m[field]
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                raise ModelError(f"{path}: field '{field}': expected an integer in {lo}..{hi}, got {v!r}")
        for field in ('band_fraction', 'sigma'):
            _finite_numbers([m[field]], field, path, 1)
            if m[field] <= 0:
                raise ModelError(f"{path}: field '{field}': must be positive, got {m[field]!r}")
        _check_scale(m, path, 'column_scale', SEQUENCE_COLUMNS)
        f = m['prototypes_file']
        if not isinstance(f, str) or not f or os.path.isabs(f) or '/' in f or f in ('.', '..'):
            raise ModelError(f"{path}: field 'prototypes_file': expected a file name next to the classifier, "
                             f"got {f!r}")
        coef = m['coef']
        if not isinstance(coef, list) or len(coef) != len(names):
            raise ModelError(f"{path}: field 'coef': expected {len(names)} rows (one per class, prototypes (+ pose "
                             f"summary) numbers each)")
        for j, row in enumerate(coef):
            _finite_numbers(row, f'coef[{j}]', path, m['prototypes'] + extra)
        _finite_numbers(m['intercept'], 'intercept', path, len(names))

    @staticmethod
    def read_extra(m: Dict, path: str) -> None:
        """Reads the prototypes file into m[PROTOTYPES_KEY], refusing one that does not fit the classifier."""
        ppath = os.path.join(os.path.dirname(os.path.abspath(path)), m['prototypes_file'])
        if not os.path.isfile(ppath):
            raise ModelError(f"{path}: field 'prototypes_file': {ppath} is missing")
        try:
            doc = model_files.read_versioned(ppath, PROTOTYPES_FORMAT)
        except ValueError as e:
            raise ModelError(str(e)) from None
        for field in ('frames', 'columns', 'labels', 'sequences'):
            if field not in doc:
                raise ModelError(f"{ppath}: field '{field}' is missing")
        for field, want in (('frames', m['frames']), ('columns', SEQUENCE_COLUMNS)):
            if doc[field] != want or isinstance(doc[field], bool):
                raise ModelError(f"{ppath}: field '{field}': is {doc[field]!r}, but {path} needs {want}")
        seqs, labels = doc['sequences'], doc['labels']
        if not isinstance(seqs, list) or len(seqs) != m['prototypes']:
            raise ModelError(f"{ppath}: field 'sequences': expected {m['prototypes']} prototypes (field 'prototypes' "
                             f"of {path}), got {len(seqs) if isinstance(seqs, list) else repr(seqs)}")
        if not isinstance(labels, list) or len(labels) != len(seqs) or \
                not all(isinstance(v, str) and v in m['class_names'] for v in labels):
            raise ModelError(f"{ppath}: field 'labels': expected one class name of {path} per prototype")
        n = m['frames'] * SEQUENCE_COLUMNS
        for i, row in enumerate(seqs):
            _finite_numbers(row, f'sequences[{i}]', ppath, n)
        m[PROTOTYPES_KEY] = {'labels': list(labels), 'sequences': np.asarray(seqs, dtype=np.float32).reshape(
            len(seqs), m['frames'], SEQUENCE_COLUMNS)}

    @staticmethod
    def extra_yaml(m: Dict) -> Dict[str, str]:
        """{file name: text} of the files beside classifier.yaml: the prototypes, each the frames x columns
        values row-major, written as the shortest decimal that reads back to the same float32."""
        p = m[PROTOTYPES_KEY]
        rows = ['[' + ', '.join(repr(float(str(v))) for v in np.asarray(s, dtype=np.float32).reshape(-1)) + ']'
                for s in p['sequences']]
        head = yaml_text.dump({'format': PROTOTYPES_FORMAT, 'version': 1, 'frames': int(m['frames']),
                               'columns': SEQUENCE_COLUMNS, 'labels': [str(v) for v in p['labels']]},
                              sort_keys=False, default_flow_style=None, width=1 << 30)
        return {m['prototypes_file']: head + 'sequences:\n' + ''.join(f'  - {r}\n' for r in rows)}


def _scaled_pose_summary(model: Dict, P: np.ndarray) -> np.ndarray:
    s = np.asarray(model['pose_scale'], dtype=np.float64)
    return P * s[:, 0] + s[:, 1]


def _median_distance(D: np.ndarray) -> float:
    """Median of the off-diagonal distances (the scale of sigma); 1 when they are all 0."""
    off = D[~np.eye(len(D), dtype=bool)]
    med = float(np.median(off)) if off.size else 0.0
    return med if med > 0 else 1.0


def make_pipeline_of(scaler, lda):
    from sklearn.pipeline import Pipeline
    return Pipeline([('scale', scaler), ('lda', lda)])


# The one table of kinds (C++: kindTable in src/recognition/classifier.cpp), in the order messages list them.
KINDS = {cls.kind: cls for cls in (RpropMlp, Lda, DtwKernel)}


def make_classifier(kind: str):
    """The class of `kind` (train / check / logits); unknown kinds fail loudly, naming the known ones."""
    if kind not in KINDS:
        raise ValueError(f"unknown classifier kind {kind!r}; known: {', '.join(KINDS)}")
    return KINDS[kind]


def read(path: str) -> Dict:
    """Reads classifier.yaml of any kind, refusing other formats/versions, unknown kinds, wrong shapes and
    non-finite numbers with the file and field named (ModelError, a ValueError)."""
    try:
        m = model_files.read_versioned(path, CLASSIFIER_FORMAT)
    except ValueError as e:
        raise ModelError(str(e)) from None
    kind = kind_of(m)
    if not isinstance(kind, str) or kind not in KINDS:
        raise ModelError(f"{path}: field 'kind': unknown kind {kind!r}; known: {', '.join(KINDS)}")
    KINDS[kind].check(m, path)
    if hasattr(KINDS[kind], 'read_extra'):
        KINDS[kind].read_extra(m, path)
    return m
