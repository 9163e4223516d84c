"""The real-time learning emulator (thesis Algorithm 1, §7.1), vectorised across seeds; ROS-free.

One call of `emulate` advances `seeds` independent runs together: each step draws the demonstrator's gesture,
the learner's perception of it, the learner's reaction, the demonstrator's perception of that reaction and the
light, for every run at once. The environment and the learner draw from separate random streams, so two
learners given the same seed face exactly the same gestures and misperceptions (paired comparison).

Noise models:
- 'thesis' (Algorithm 1): the learner perceives the gesture correctly with probability `accuracy`, otherwise as
  one of the other gestures uniformly; the demonstrator perceives the reaction the same way (reaction_accuracy,
  default = accuracy); green iff the perceived reaction is the expected one for the demonstrated gesture.
- 'soft': as 'thesis' for the reaction, but the recogniser is a calibrated probabilistic classifier: it scores
  the gesture as s = mu * onehot(actual) + N(0, I), labels argmax(s) and reports probabilities softmax(mu * s)
  (the exact posterior of that model); mu is set so that the label is right with probability `accuracy`.
- 'pairwise': as 'thesis', but a misperceived gesture is always taken for the next one (g + 1 mod K): a
  non-uniform confusion matrix, as real recognisers have (similar-looking gestures); a bayes learner is given
  that matrix unless its parameters say otherwise.
- 'original': the original emulator's code (../docs/original_code_notes.md §4), for the confidence table only,
  bugs included: see `emulate_original`.

Beyond the thesis (its Table 2 assumptions): `feedback_error` flips the light the learner sees with that
probability; `drift_at` replaces the demonstrator's mapping at that interaction by a derangement of it (every
gesture then expects another reaction).
"""
import dataclasses
import math

import numpy as np

from .learners import LEARNERS, PRESETS, declared, make_learner


NOISE_MODELS = ('thesis', 'soft', 'pairwise', 'original')


def pairwise_confusion(accuracy, K):
    """confusion[actual, perceived] of the 'pairwise' recogniser: right with probability accuracy, otherwise
    always taken for the next gesture (g + 1 mod K), like two gestures that look alike."""
    c = np.zeros((K, K))
    c[np.arange(K), np.arange(K)] = accuracy
    c[np.arange(K), (np.arange(K) + 1) % K] += 1.0 - accuracy
    return c


@dataclasses.dataclass
class EmulationConfig:
    gestures: int = 5            # K, number of gestures (= number of reactions, as in the thesis)
    accuracy: float = 0.8        # P(learner perceives the gesture correctly)
    iterations: int = 500        # interactions per run
    seeds: int = 200             # independent runs, advanced together
    seed: int = 0                # base seed of the whole batch
    noise: str = 'thesis'        # 'thesis' | 'soft' | 'pairwise' | 'original'
    reaction_accuracy: float = None   # P(demonstrator perceives the reaction correctly); None = accuracy
    feedback_error: float = 0.0  # P(the learner misreads the light)
    drift_at: int = None         # interaction after which the mapping changes (None = never)
    trace: bool = False          # record the first run's values() after every interaction (for figures)

    def validate(self):
        if self.gestures < 2:
            raise ValueError(f'--gestures must be >= 2, got {self.gestures}')
        for name in ('accuracy', 'reaction_accuracy', 'feedback_error'):
            v = getattr(self, name)
            if v is not None and not 0.0 <= v <= 1.0:
                raise ValueError(f'--{name.replace("_", "-")} must be in [0, 1], got {v}')
        if self.iterations < 1 or self.seeds < 1:
            raise ValueError('--iterations and --seeds must be >= 1')
        if self.noise not in NOISE_MODELS:
            raise ValueError(f'--noise must be one of {", ".join(NOISE_MODELS)}, got {self.noise!r}')
        if self.drift_at is not None and not 0 < self.drift_at < self.iterations:
            raise ValueError(f'--drift-at must be in (0, iterations), got {self.drift_at}')


def _soft_accuracy(mu, K):
    """P(argmax(mu e_0 + N(0, I)) == 0) = integral phi(x - mu) Phi(x)^(K-1) dx, on a fine grid (the integrand
    is smooth and < 1e-31 beyond 12 standard deviations; the grid is 100x faster than adaptive quadrature)."""
    from scipy.special import ndtr
    x = np.linspace(mu - 12.0, mu + 12.0, 4001)
    f = np.exp(-0.5 * (x - mu) ** 2) / np.sqrt(2 * np.pi) * ndtr(x) ** (K - 1)
    return float(np.sum(f) * (x[1] - x[0]))


def soft_margin(accuracy, K):
    """The score margin mu that gives the 'soft' recogniser the requested label accuracy (>= 1/K)."""
    from scipy import optimize
    if accuracy <= 1.0 / K + 1e-9:
        return 0.0
    if accuracy >= _soft_accuracy(12.0, K):
        return 12.0
    return optimize.brentq(lambda m: _soft_accuracy(m, K) - accuracy, 0.0, 12.0, xtol=1e-6)


def _misperceive(truth, accuracy, n, u, offset):
    """Right with probability accuracy, otherwise one of the other n-1 values uniformly (u, offset pre-drawn)."""
    return np.where(u < accuracy, truth, (truth + offset) % n)


def _derangement(rng, K, B):
    """B random permutations of range(K) with no fixed point (rejection sampling; ~e tries per row)."""
    out = np.empty((B, K), dtype=np.int64)
    for b in range(B):
        while True:
            p = rng.permutation(K)
            if (p != np.arange(K)).all():
                out[b] = p
                break
    return out


@dataclasses.dataclass
class EmulationResult:
    config: EmulationConfig
    learner: str
    final_best: np.ndarray        # (B, K) reaction each row would get at the end
    mapping: np.ndarray           # (B, K) expected mapping at the end
    final_values: np.ndarray      # (B, K, R)
    rows_correct_curve: np.ndarray  # (N,) mean fraction of right rows after each interaction
    last_wrong: np.ndarray        # (B,) last interaction (1-based) after which the mapping was not all right
    last_wrong_after_drift: np.ndarray
    greens: np.ndarray            # (B,) greens the demonstrator showed
    greens_last100: np.ndarray
    correct_reactions: np.ndarray  # (B,) reactions that were actually right for the demonstrated gesture
    trace: np.ndarray = None      # (N + 1, K, R) values of the first run, if requested
    seconds: float = 0.0
    step: float = 1.0             # the confidence table's c (default margin of the learnability rule 1)
    kind: str = 'confidence_table'  # learner kind behind the (preset) name


def resolve_learner(name, cfg: EmulationConfig, params=None):
    """(kind, parameters) for a learner kind or preset name. A bayes learner is given the emulation's noise
    model (it is a known-model learner) unless the parameters say otherwise (to test misspecification)."""
    if name in PRESETS:
        kind, base = PRESETS[name]
    elif name in LEARNERS:
        kind, base = name, {}
    else:
        raise ValueError(f'unknown learner {name!r}; known: {", ".join(sorted(set(PRESETS) | set(LEARNERS)))}')
    out = {**base, **(params or {})}
    if kind == 'bayes':
        if cfg.noise == 'pairwise':
            out.setdefault('confusion', pairwise_confusion(cfg.accuracy, cfg.gestures).tolist())
        out.setdefault('accuracy', cfg.accuracy)
        out.setdefault('reaction_accuracy', cfg.accuracy if cfg.reaction_accuracy is None else cfg.reaction_accuracy)
        out.setdefault('feedback_error', cfg.feedback_error)
    return kind, out


def emulate(cfg: EmulationConfig, learner='confidence_table', learner_params=None):
    """Runs cfg.seeds runs of cfg.iterations interactions with the named learner (kind or preset); returns an
    EmulationResult."""
    import time
    cfg.validate()
    kind, params = resolve_learner(learner, cfg, learner_params)
    if cfg.noise == 'original':
        if kind != 'confidence_table':
            raise ValueError('the original emulator variant exists only for the confidence table')
        return emulate_original(cfg, **params)
    t0 = time.perf_counter()
    K = R = cfg.gestures
    B, N = cfg.seeds, cfg.iterations
    acc = cfg.accuracy
    racc = acc if cfg.reaction_accuracy is None else cfg.reaction_accuracy
    env = np.random.default_rng([cfg.seed, 1])
    lrn = make_learner(kind, K, R, batch=B, seed=[cfg.seed, 2], **params)
    b = np.arange(B)
    mapping = np.stack([env.permutation(R) for _ in range(B)])  # the demonstrator's expected reaction per gesture
    mu = soft_margin(acc, K) if cfg.noise == 'soft' else None
    last_wrong = np.zeros(B, dtype=np.int64)
    last_wrong_drift = np.full(B, cfg.drift_at or 0, dtype=np.int64)
    greens = np.zeros(B, dtype=np.int64)
    greens_last = np.zeros(B, dtype=np.int64)
    correct = np.zeros(B, dtype=np.int64)
    curve = np.zeros(N)
    trace = np.zeros((N + 1, K, R)) if cfg.trace else None
    if cfg.trace:
        trace[0] = lrn.values()[0]
    for t in range(1, N + 1):
        if cfg.drift_at is not None and t == cfg.drift_at + 1:
            mapping = np.take_along_axis(mapping, _derangement(env, K, B), axis=1)
        g = env.integers(K, size=B)
        u_g, off_g = env.random(B), env.integers(1, K, size=B)
        u_r, off_r = env.random(B), env.integers(1, R, size=B)
        u_f = env.random(B)
        if cfg.noise == 'pairwise':
            probs = None
            perceived = np.where(u_g < acc, g, (g + 1) % K)
        elif mu is None:
            probs = None
            perceived = _misperceive(g, acc, K, u_g, off_g)
        else:
            s = env.standard_normal((B, K))
            s[b, g] += mu
            perceived = np.argmax(s, axis=1)
            z = mu * s
            probs = np.exp(z - z.max(axis=1, keepdims=True))
            probs /= probs.sum(axis=1, keepdims=True)
        r = lrn.choose(perceived, probs)
        seen = _misperceive(r, racc, R, u_r, off_r)
        green = seen == mapping[b, g]
        lrn.update(perceived, r, green ^ (u_f < cfg.feedback_error), probs)
        greens += green
        if t > N - 100:
            greens_last += green
        correct += r == mapping[b, g]
        right = lrn.best() == mapping
        curve[t - 1] = right.mean()
        ok = right.all(axis=1)
        last_wrong = np.where(ok, last_wrong, t)
        if cfg.drift_at is not None and t > cfg.drift_at:
            last_wrong_drift = np.where(ok, last_wrong_drift, t)
        if cfg.trace:
            trace[t] = lrn.values()[0]
    return EmulationResult(cfg, learner, lrn.best(), mapping, lrn.values(), curve, last_wrong, last_wrong_drift,
                           greens, greens_last, correct, trace, time.perf_counter() - t0,
                           getattr(lrn, 'c', 1.0), kind)


def emulate_original(cfg: EmulationConfig, c=declared('confidence_table', 'c')):
    """The original emulator's loop (realtime_emulator/real_time_learning_emulator.py), vectorised, bugs kept:
    - with probability p demonstrator and learner agree on one uniform gesture, otherwise both are drawn
      independently uniformly (so P(perceived right) = p + (1 - p)/K, not p);
    - a row whose entries are all equal gets a uniform random reaction that the demonstrator perceives exactly;
    - otherwise the executed reaction is the *first* argmax; the demonstrator perceives it with weights
      int(1000 p) for each tied maximum and int((1000 - 1000 p)/(R - 1)) for every other reaction;
    - with tied maxima, a random tied index id_ is drawn, and the update gives every entry except id_ the "rest"
      change while the executed one also gets its own: net 0 for the executed when it differs from id_, and id_
      untouched (the tie-branch bug);
    - green iff the perceived reaction is the *actual* gesture's reaction; the expected mapping is the identity.
    The original ran range(1, 500) = 499 iterations; here cfg.iterations is used as given."""
    import time
    t0 = time.perf_counter()
    K = R = cfg.gestures
    B, N, p = cfg.seeds, cfg.iterations, cfg.accuracy
    env = np.random.default_rng([cfg.seed, 3])
    b = np.arange(B)
    table = np.zeros((B, K, R), dtype=np.int64)
    mapping = np.tile(np.arange(R), (B, 1))
    w_hit, w_miss = int(1000 * p), int((1000 - 1000 * p) / (R - 1))
    last_wrong = np.zeros(B, dtype=np.int64)
    greens = np.zeros(B, dtype=np.int64)
    greens_last = np.zeros(B, dtype=np.int64)
    correct = np.zeros(B, dtype=np.int64)
    curve = np.zeros(N)
    trace = np.zeros((N + 1, K, R)) if cfg.trace else None
    for t in range(1, N + 1):
        agree = env.random(B) < p
        common = env.integers(K, size=B)
        actual = np.where(agree, common, env.integers(K, size=B))
        perceived = np.where(agree, common, env.integers(K, size=B))
        row = table[b, perceived]
        top = row.max(axis=1, keepdims=True)
        tied = row == top
        all_equal = tied.all(axis=1)
        keys = env.random((B, R))
        uniform_pick = np.argmax(keys, axis=1)
        first = np.argmax(row, axis=1)
        executed = np.where(all_equal, uniform_pick, first)
        weights = np.where(tied, w_hit, w_miss).astype(float)
        cum = np.cumsum(weights, axis=1)
        u = env.random(B)[:, None] * cum[:, -1:]
        weighted = np.argmax(cum > u, axis=1)
        seen = np.where(all_equal, executed, weighted)
        tie_keys = np.where(tied, env.random((B, R)), -1.0)
        id_ = np.where(all_equal, executed, np.argmax(tie_keys, axis=1))
        green = seen == actual
        sign = np.where(green, 1, -1)
        rest = np.ones((B, R), dtype=bool)
        rest[b, id_] = False
        delta = np.where(rest, -sign[:, None], 0)
        delta[b, executed] += sign
        table[b, perceived] += delta
        greens += green
        if t > N - 100:
            greens_last += green
        correct += executed == actual
        best = np.where((table == table.max(axis=2, keepdims=True)).sum(axis=2) > 1, -1, np.argmax(table, axis=2))
        right = best == mapping
        curve[t - 1] = right.mean()
        last_wrong = np.where(right.all(axis=1), last_wrong, t)
        if cfg.trace:
            trace[t] = c * table[0]
    return EmulationResult(cfg, 'confidence_table', best, mapping, c * table.astype(float), curve, last_wrong,
                           np.zeros(B, dtype=np.int64), greens, greens_last, correct, trace,
                           time.perf_counter() - t0, c)


def learnability_rules(values, mapping, margin):
    """Thesis §7.4's two rules on a confidence table, per run. Rule 1: the cluster of right-mapping confidences
    is separated from the cluster of wrong ones (every right entry exceeds every wrong entry by >= margin).
    Rule 2: right mappings have positive confidence, wrong ones negative. Returns (rule1, rule2) bool (B,)."""
    B, K, R = values.shape
    right = np.zeros((B, K, R), dtype=bool)
    right[np.arange(B)[:, None], np.arange(K)[None, :], mapping] = True
    lo_right = np.where(right, values, np.inf).min(axis=(1, 2))
    hi_wrong = np.where(right, -np.inf, values).max(axis=(1, 2))
    rule1 = lo_right - hi_wrong >= margin
    rule2 = (lo_right > 0) & (hi_wrong < 0)
    return rule1, rule2


def _percentiles(x, q):
    with np.errstate(invalid='ignore'):  # inf (never reached) is a valid order statistic here...
        v = np.percentile(x, q)
    return np.where(np.isnan(v), np.inf, v)  # ...but interpolating between two infs gives nan


def _median_or_none(x):
    m = float(_percentiles(x, 50))
    return None if math.isinf(m) else m


def summarise(res: EmulationResult, rules_margin=None):
    """The metrics of one configuration over its seeds, as a JSON-able dict."""
    cfg = res.config
    N = cfg.iterations
    right = res.final_best == res.mapping
    rows = right.mean(axis=1)
    full = right.all(axis=1)
    first = np.where(full, res.last_wrong + 1, np.inf)
    out = {
        'learner': res.learner, 'gestures': cfg.gestures, 'accuracy': cfg.accuracy, 'iterations': N,
        'seeds': cfg.seeds, 'seed': cfg.seed, 'noise': cfg.noise,
        'reaction_accuracy': cfg.accuracy if cfg.reaction_accuracy is None else cfg.reaction_accuracy,
        'feedback_error': cfg.feedback_error, 'drift_at': cfg.drift_at,
        'rows_correct_mean': float(rows.mean()),
        'rows_correct_std': float(rows.std()),
        'full_mapping_rate': float(full.mean()),
        # interaction after which the whole mapping is right and stays right to the end (inf = never)
        'first_full_mapping_median': _median_or_none(first),
        'first_full_mapping_quartiles': [None if math.isinf(q) else float(q) for q in _percentiles(first, [25, 75])],
        'green_rate': float(res.greens.mean() / N),
        'green_rate_last100': float(res.greens_last100.mean() / min(100, N)),
        'correct_reaction_rate': float(res.correct_reactions.mean() / N),
        'rows_correct_curve_every_50': [float(x) for x in res.rows_correct_curve[49::50]],
        'seconds': res.seconds,
    }
    if cfg.drift_at is not None:
        rec = np.where(full, res.last_wrong_after_drift + 1 - cfg.drift_at, np.inf)
        out['recovery_median'] = _median_or_none(rec)
        out['recovered_rate'] = float(full.mean())
    if res.kind == 'confidence_table':
        margin = rules_margin if rules_margin is not None else res.step
        r1, r2 = learnability_rules(res.final_values, res.mapping, margin)
        out['rule1_separated_rate'] = float(r1.mean())
        out['rule2_signs_rate'] = float(r2.mean())
        out['learnable_rate'] = float((r1 & r2).mean())
    return out
