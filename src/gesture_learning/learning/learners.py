"""Learners of the gesture -> reaction mapping from green/red feedback (thesis chapter 7), ROS-free.

Every learner is *batched*: it holds B independent runs side by side (B = 1 in the learner node, B = number of
seeds in the emulator), so the emulator advances 200 seeds with one numpy call per step instead of 200 Python
loops. One interface for all of them:

    choose(rows, probs=None) -> reactions       rows: (B,) perceived gesture index per run
    update(rows, reactions, green, probs=None)  green: (B,) bool, the light the learner saw
    values() -> (B, K, R)                       what the ConfidenceTable message shows (meaning per learner)
    best() -> (B, K)                            reaction each row would get now, -1 = undecided (tie)
    state_dict() / load_state_dict(d)           JSON-able state for persistence (includes the RNG state)

`probs` (B, K) are the recogniser's class probabilities of the demonstrated gesture when it has them; learners
that model the recogniser's confusion use them, the others ignore them.

Why hand-written rather than a bandit library (MABWiser, Vowpal Wabbit): the research point here is the noise
model (the context *and* the reward are misperceived), which those libraries do not model, and none is in Debian.
"""
import itertools

import numpy as np

from .settings import LEARNING

_TIE_TOL = 1e-12
SEED = LEARNING.default('learner.seed')


def declared(kind, name):
    """The declared default of learner.<kind>.<name> (learning/settings.py LEARNING), the one place it is written:
    the constructors below default to it, so a learner built without a setting runs what the node runs."""
    return LEARNING.default(f'learner.{kind}.{name}')


def _argmax_unique(x):
    """Row-wise argmax over the last axis, -1 where the maximum is attained more than once (undecided)."""
    idx = np.argmax(x, axis=-1)
    top = np.take_along_axis(x, idx[..., None], axis=-1)
    ties = (x >= top - _TIE_TOL * np.maximum(1.0, np.abs(top))).sum(axis=-1)
    return np.where(ties > 1, -1, idx)


def _uniform_among(mask, rng):
    """Index of a uniformly chosen True entry in each row of mask (B, R); rows must have at least one True."""
    keys = rng.random(mask.shape)
    keys[~mask] = -1.0
    return np.argmax(keys, axis=1)


def _rng_state(rng):
    return rng.bit_generator.state


def _set_rng_state(rng, state):
    rng.bit_generator.state = state


class Learner:
    """Base class: shapes, RNG and (de)serialisation of the numpy arrays named in `_arrays`."""
    kind = 'base'
    _arrays = ()

    def __init__(self, n_gestures, n_reactions, batch=1, seed=SEED):
        if n_gestures < 1 or n_reactions < 2:
            raise ValueError(f'need >= 1 gesture and >= 2 reactions, got {n_gestures} and {n_reactions}')
        self.K, self.R, self.B = int(n_gestures), int(n_reactions), int(batch)
        self.rng = np.random.default_rng(seed)
        self.updates = 0
        self._b = np.arange(self.B)

    def params(self):
        """The constructor parameters beyond the shapes (stored with the state, checked on resume)."""
        return {}

    def choose(self, rows, probs=None):
        raise NotImplementedError

    def update(self, rows, reactions, green, probs=None):
        raise NotImplementedError

    def values(self):
        raise NotImplementedError

    def best(self):
        return _argmax_unique(self.values())

    def state_dict(self):
        d = {'kind': self.kind, 'n_gestures': self.K, 'n_reactions': self.R, 'batch': self.B,
             'params': self.params(), 'updates': self.updates, 'rng': _rng_state(self.rng)}
        for name in self._arrays:
            a = getattr(self, name)
            d[name] = {'dtype': str(a.dtype), 'shape': list(a.shape), 'data': a.ravel().tolist()}
        return d

    def load_state_dict(self, d):
        """Loads a state_dict (from a file: anything may be in it). Every field is checked before it is used, so a
        state that does not fit raises ValueError naming the field, never another exception (the learner node
        reports that and starts afresh instead of dying at every start). On ValueError this learner may be half
        loaded: callers load into a fresh learner and keep it only on success (LearnerSession.resume)."""
        if not isinstance(d, dict):
            raise ValueError(f'the learner state is a {type(d).__name__}, not a mapping')
        for key, want in (('kind', self.kind), ('n_gestures', self.K), ('n_reactions', self.R), ('batch', self.B)):
            if d.get(key) != want:
                raise ValueError(f'state field "{key}" is {d.get(key)!r}, this learner has {want!r}')
        arrays = {name: self._load_array(name, d.get(name)) for name in self._arrays}
        updates = d.get('updates')
        if not isinstance(updates, int) or isinstance(updates, bool) or updates < 0:
            raise ValueError(f'state field "updates" is {updates!r}, not an integer >= 0')
        try:
            _set_rng_state(self.rng, d.get('rng'))
        except (TypeError, ValueError, KeyError, OverflowError) as e:   # what numpy's setter raises for junk
            raise ValueError(f'state field "rng" is not a {type(self.rng.bit_generator).__name__} state '
                             f'({type(e).__name__}: {e})') from None
        for name, arr in arrays.items():
            setattr(self, name, arr)
        self.updates = updates

    def _load_array(self, name, e):
        """One saved array, checked against this learner's own: same dtype and shape, finite, in range."""
        a = getattr(self, name)
        if not isinstance(e, dict) or not isinstance(e.get('data'), list) or not isinstance(e.get('shape'), list):
            raise ValueError(f'state array "{name}" is not a mapping with "dtype", "shape" and "data" lists')
        if e.get('dtype') != str(a.dtype):
            raise ValueError(f'state array "{name}" has dtype {e.get("dtype")!r}, expected {str(a.dtype)!r}')
        if e['shape'] != list(a.shape):
            raise ValueError(f'state array "{name}" has shape {e["shape"]}, expected {list(a.shape)}')
        data = e['data']
        kinds = (bool,) if a.dtype == bool else (int,) if a.dtype.kind == 'i' else (int, float)
        if len(data) != a.size or not all(isinstance(v, kinds) and (a.dtype == bool or not isinstance(v, bool))
                                          for v in data):
            raise ValueError(f'state array "{name}" must hold {a.size} values of type {str(a.dtype)}')
        try:
            arr = np.asarray(data, dtype=a.dtype).reshape(a.shape)
        except OverflowError:
            raise ValueError(f'state array "{name}" holds a value out of the range of {str(a.dtype)}') from None
        if arr.dtype.kind == 'f' and not np.all(np.isfinite(arr)):
            raise ValueError(f'state array "{name}" holds NaN or infinite values')
        self._check_array(name, arr)
        return arr

    def _check_array(self, name, arr):
        """Learner-specific ranges of a loaded array (ValueError when out of range); the base has none."""


class ConfidenceTable(Learner):
    """Thesis §7.1: argmax of the perceived gesture's row (uniform random among tied maxima); on green the
    executed reaction's entry +c and every other entry of that row -c, on red the reverse.

    The table is kept as integer multiples of c, so ties are exact whatever c is (0.1 added ten times is not 1.0
    in floating point, and an inexact tie would silently turn the uniform tie-break into a biased one)."""
    kind = 'confidence_table'
    _arrays = ('counts',)

    def __init__(self, n_gestures, n_reactions, batch=1, seed=SEED, c=declared('confidence_table', 'c')):
        super().__init__(n_gestures, n_reactions, batch, seed)
        if not c > 0:
            raise ValueError(f'confidence step c must be > 0, got {c}')
        self.c = float(c)
        self.counts = np.zeros((self.B, self.K, self.R), dtype=np.int64)

    def params(self):
        return {'c': self.c}

    def choose(self, rows, probs=None):
        row = self.counts[self._b, rows]
        return _uniform_among(row == row.max(axis=1, keepdims=True), self.rng)

    def update(self, rows, reactions, green, probs=None):
        sign = np.where(green, 1, -1)
        self.counts[self._b, rows] -= sign[:, None]
        self.counts[self._b, rows, reactions] += 2 * sign
        self.updates += 1

    def values(self):
        return self.c * self.counts

    def best(self):
        return _argmax_unique(self.counts.astype(float))


class Thompson(Learner):
    """Beta-Bernoulli Thompson sampling over (perceived gesture, reaction) success counts (Chapelle & Li 2011).

    discount < 1 multiplies the updated row's counts by it before adding the new outcome, so old evidence fades
    (discounted TS, Raj & Kalyani 2017): the learner then follows a demonstrator that changes its mapping."""
    kind = 'thompson'
    _arrays = ('successes', 'failures')

    def __init__(self, n_gestures, n_reactions, batch=1, seed=SEED, prior_alpha=declared('thompson', 'prior_alpha'),
                 prior_beta=declared('thompson', 'prior_beta'), discount=declared('thompson', 'discount')):
        super().__init__(n_gestures, n_reactions, batch, seed)
        if not (prior_alpha > 0 and prior_beta > 0 and 0 < discount <= 1):
            raise ValueError('thompson needs prior_alpha > 0, prior_beta > 0 and 0 < discount <= 1')
        self.a0, self.b0, self.discount = float(prior_alpha), float(prior_beta), float(discount)
        self.successes = np.zeros((self.B, self.K, self.R))
        self.failures = np.zeros((self.B, self.K, self.R))

    def params(self):
        return {'prior_alpha': self.a0, 'prior_beta': self.b0, 'discount': self.discount}

    def _check_array(self, name, arr):
        if (arr < 0).any():   # counts of greens and reds: a negative one makes the Beta sample fail
            raise ValueError(f'state array "{name}" holds negative counts')

    def choose(self, rows, probs=None):
        s, f = self.successes[self._b, rows], self.failures[self._b, rows]
        return np.argmax(self.rng.beta(self.a0 + s, self.b0 + f), axis=1)

    def update(self, rows, reactions, green, probs=None):
        if self.discount < 1.0:
            self.successes[self._b, rows] *= self.discount
            self.failures[self._b, rows] *= self.discount
        g = np.asarray(green, dtype=float)
        self.successes[self._b, rows, reactions] += g
        self.failures[self._b, rows, reactions] += 1.0 - g
        self.updates += 1

    def values(self):
        return (self.a0 + self.successes) / (self.a0 + self.b0 + self.successes + self.failures)


class Elimination(Learner):
    """Never repeats a reaction it saw fail for a row; keeps a reaction once it got green. With bijection it
    also never tries, for another row, a reaction already confirmed for one row. At 100 % accuracy this is the
    fastest possible learner (each failure rules a reaction out for good), so it is the yardstick; under noise
    it is fooled, and when every reaction of a row has been ruled out the row starts over.

    It tries a row's candidates in a random order drawn once per run (`priority`), so its best() -- the reaction
    it would play now -- is also its guess for undecided rows, like every other learner's argmax."""
    kind = 'elimination'
    _arrays = ('failed', 'confirmed', 'priority')

    def __init__(self, n_gestures, n_reactions, batch=1, seed=SEED, bijection=declared('elimination', 'bijection')):
        super().__init__(n_gestures, n_reactions, batch, seed)
        self.bijection = bool(bijection) and self.K == self.R
        self.failed = np.zeros((self.B, self.K, self.R), dtype=bool)
        self.confirmed = np.full((self.B, self.K), -1, dtype=np.int64)
        self.priority = self.rng.random((self.B, self.K, self.R))

    def params(self):
        return {'bijection': self.bijection}

    def _check_array(self, name, arr):
        if name == 'confirmed' and ((arr < -1) | (arr >= self.R)).any():   # -1 = none yet, else a reaction index
            raise ValueError(f'state array "confirmed" holds a reaction index outside -1..{self.R - 1}')

    def _taken_elsewhere(self):
        """(B, K, R): reaction r is confirmed for some row other than k."""
        if not self.bijection:
            return np.zeros((self.B, self.K, self.R), dtype=bool)
        onehot = np.zeros((self.B, self.K, self.R + 1), dtype=bool)
        onehot[self._b[:, None], np.arange(self.K)[None, :], self.confirmed] = True  # -1 lands in column R
        onehot = onehot[:, :, :self.R]
        return onehot.any(axis=1, keepdims=True) & ~onehot

    def _plan(self):
        """(B, K): the reaction each row gets now: the confirmed one, else the first candidate by priority."""
        cand = ~self.failed & ~self._taken_elsewhere()
        cand_any = cand.any(axis=2, keepdims=True)
        cand = np.where(cand_any, cand, True)  # everything ruled out (only under noise): consider all again
        pick = np.argmax(np.where(cand, self.priority, -1.0), axis=2)
        return np.where(self.confirmed >= 0, self.confirmed, pick)

    def choose(self, rows, probs=None):
        cand_left = (~self.failed[self._b, rows]).any(axis=1)
        self.failed[self._b[~cand_left], rows[~cand_left]] = False  # start the row over
        return self._plan()[self._b, rows]

    def update(self, rows, reactions, green, probs=None):
        green = np.asarray(green, dtype=bool)
        b, r = self._b, rows
        was = self.confirmed[b, r]
        self.confirmed[b, r] = np.where(green, reactions, np.where(was == reactions, -1, was))
        self.failed[b[~green], r[~green], reactions[~green]] = True
        self.failed[b[green], r[green], reactions[green]] = False
        self.updates += 1

    def values(self):
        """1 for the reaction the row gets now, 0 for the others."""
        v = np.zeros((self.B, self.K, self.R))
        v[self._b[:, None], np.arange(self.K)[None, :], self._plan()] = 1.0
        return v

    def best(self):
        return self._plan()


def confusion_posterior(accuracy, n_gestures):
    """P(actual gesture | perceived gesture) under the thesis' uniform confusion and a uniform gesture prior:
    accuracy on the diagonal, the rest spread evenly."""
    K = n_gestures
    if K == 1:
        return np.ones((1, 1))
    m = np.full((K, K), (1.0 - accuracy) / (K - 1))
    np.fill_diagonal(m, accuracy)
    return m


class BayesMapping(Learner):
    """Exact Bayesian posterior over the demonstrator's mapping, given the noise model (the recogniser's
    confusion, the demonstrator's misperception of the reaction, and light errors). It plays, for the
    perceived row, the most probable reaction (policy 'greedy', the default), or samples by Thompson sampling
    from the posterior (sample a whole mapping, play its reaction), by top-two Thompson sampling, or by
    information-directed sampling ('ids'). Greedy is enough here because every light on the leading reaction
    tests exactly the hypothesis "the leader is right": a wrong leader loses probability until another
    reaction leads (the table's failure is its update rule, not its greediness). Measured in docs/LEARNING.md:
    greedy matches or beats the exploring policies on both the final mapping and the greens.

    Likelihood of one interaction (perceived row g', class probabilities w over the actual gesture, executed
    reaction r) under a mapping pi:  P(demonstrator sees pi(actual)) = sum_g w_g q(r == pi(g)), with
    q(hit) = reaction_accuracy, q(miss) = (1 - reaction_accuracy)/(R - 1); the light is then misread with
    probability feedback_error. Unlike counting greens, this knows that a red on the right reaction is expected
    at low accuracy, and that greens on a wrong reaction are partly caused by misperceived gestures: the counts
    are de-biased by the known confusion.

    hypotheses='bijection': every mapping is a permutation (each reaction belongs to exactly one gesture, as in
    the thesis' experiments); the posterior is kept over all K! permutations (K <= 8).
    hypotheses='independent': each row's reaction is unknown independently (R^K mappings, factorised per row).
    Drift, two ways: hazard > 0 is the exact Bayes filter for a demonstrator that, before any interaction,
    replaces its mapping by a random one with probability `hazard` (posterior <- (1 - h) posterior + h prior,
    then the likelihood); discount < 1 instead tempers the log-posterior towards the prior at every update.
    `probs` given to choose/update are used as w (the recogniser's calibrated class probabilities) unless
    use_probabilities is false; without them w is the confusion posterior row for the perceived gesture (from
    `accuracy` or `confusion`)."""
    kind = 'bayes'
    _arrays = ('logpost',)
    MAX_PERMUTATIONS_K = 8
    CHALLENGER_TRIES = 10
    POLICIES = LEARNING.by_key['learner.bayes.policy'].choices
    HYPOTHESES = LEARNING.by_key['learner.bayes.hypotheses'].choices

    # Not settings of the learner node (learning/settings.py), only of the emulator's presets and experiments; the
    # constructor is the one place their defaults are written (test_learners checks every other one is declared).
    EMULATOR_ONLY = ('confusion', 'top_two_beta', 'use_probabilities')

    def __init__(self, n_gestures, n_reactions, batch=1, seed=SEED, accuracy=declared('bayes', 'accuracy'),
                 reaction_accuracy=declared('bayes', 'reaction_accuracy'),
                 feedback_error=declared('bayes', 'feedback_error'), hypotheses=declared('bayes', 'hypotheses'),
                 discount=declared('bayes', 'discount'), confusion=None, policy=declared('bayes', 'policy'),
                 top_two_beta=0.5, use_probabilities=True, hazard=declared('bayes', 'hazard')):
        super().__init__(n_gestures, n_reactions, batch, seed)
        if hypotheses not in self.HYPOTHESES:
            raise ValueError(f'hypotheses must be "bijection" or "independent", got {hypotheses!r}')
        if hypotheses == 'bijection' and (self.K != self.R or self.K > self.MAX_PERMUTATIONS_K):
            raise ValueError(f'bijection hypotheses need K == R <= {self.MAX_PERMUTATIONS_K}, got {self.K}x{self.R}')
        if policy not in self.POLICIES:
            raise ValueError(f'policy must be one of {", ".join(self.POLICIES)}, got {policy!r}')
        if not 0 < top_two_beta <= 1:
            raise ValueError(f'top_two_beta must be in (0, 1], got {top_two_beta}')
        self.top_two_beta = float(top_two_beta)
        self.use_probabilities = bool(use_probabilities)
        if not 0 <= hazard < 1:
            raise ValueError(f'hazard must be in [0, 1), got {hazard}')
        self.hazard = float(hazard)
        if not (0 < discount <= 1 and 0 <= feedback_error < 0.5):
            raise ValueError('bayes needs 0 < discount <= 1 and 0 <= feedback_error < 0.5')
        self.accuracy = float(accuracy)
        self.reaction_accuracy = float(accuracy if reaction_accuracy is None else reaction_accuracy)
        self.feedback_error, self.hypotheses, self.discount, self.policy = \
            float(feedback_error), hypotheses, float(discount), policy
        self._noise_model(confusion)
        self._hypothesis_space()
        self._cache_post = self._cache_marg = None

    def _noise_model(self, confusion):
        """_w_of_row[g'] = P(actual gesture | perceived g'), from `confusion` or from `accuracy`; _q1, _q0 =
        P(the demonstrator perceives reaction r | r is, is not, what it expects)."""
        # A model that claims certainty turns one noisy observation into log(0); clip it just inside (0, 1).
        eps = 1e-6
        acc = min(max(self.accuracy, eps), 1 - eps)
        racc = min(max(self.reaction_accuracy, eps), 1 - eps)
        self.confusion = None if confusion is None else np.asarray(confusion, dtype=float)
        if self.confusion is not None:
            if self.confusion.shape != (self.K, self.K):
                raise ValueError(f'confusion matrix must be {self.K}x{self.K}, got {self.confusion.shape}')
            # confusion[actual, perceived] -> posterior over actual given perceived (uniform gesture prior)
            post = self.confusion / np.maximum(self.confusion.sum(axis=0, keepdims=True), 1e-300)
            self._w_of_row = np.clip(post.T, eps, None)
            self._w_of_row /= self._w_of_row.sum(axis=1, keepdims=True)
        else:
            self._w_of_row = confusion_posterior(acc, self.K)
        self._q1, self._q0 = racc, (1 - racc) / (self.R - 1)

    def _hypothesis_space(self):
        """The mappings the posterior is over, and its flat log-posterior (uniform prior): all K! permutations
        (H, its inverse Hinv and the one-hot table that turns it into row marginals), or R choices per row."""
        if self.hypotheses == 'bijection':
            self.H = np.array(list(itertools.permutations(range(self.R))), dtype=np.int64)  # (M, K)
            self.Hinv = np.argsort(self.H, axis=1)  # Hinv[h, r] = gesture mapped to r under h
            M = len(self.H)
            self._onehot = np.zeros((M, self.K, self.R))
            self._onehot[np.arange(M)[:, None], np.arange(self.K)[None, :], self.H] = 1.0
            self._onehot = self._onehot.reshape(M, self.K * self.R)
            self.logpost = np.zeros((self.B, M))
        else:
            self.logpost = np.zeros((self.B, self.K, self.R))

    def params(self):
        return {'accuracy': self.accuracy, 'reaction_accuracy': self.reaction_accuracy,
                'feedback_error': self.feedback_error, 'hypotheses': self.hypotheses,
                'discount': self.discount, 'policy': self.policy, 'top_two_beta': self.top_two_beta,
                'use_probabilities': self.use_probabilities, 'hazard': self.hazard,
                'confusion': None if self.confusion is None else self.confusion.tolist()}

    def _w(self, rows, probs):
        if probs is None or not self.use_probabilities:
            return self._w_of_row[rows]
        w = np.clip(np.asarray(probs, dtype=float), 1e-6, None)
        return w / w.sum(axis=1, keepdims=True)

    def _posterior(self):
        # cached until the next update: the emulator asks for choose() and best() once per step each
        if self._cache_post is None:
            p = np.exp(self.logpost - self.logpost.max(axis=-1, keepdims=True))
            self._cache_post = p / p.sum(axis=-1, keepdims=True)
        return self._cache_post

    def _marginals(self):
        if self._cache_marg is None:
            post = self._posterior()
            self._cache_marg = (post @ self._onehot).reshape(self.B, self.K, self.R) \
                if self.hypotheses == 'bijection' else post
        return self._cache_marg

    def load_state_dict(self, d):
        super().load_state_dict(d)
        self._cache_post = self._cache_marg = None

    def _sample(self, rows):
        """One Thompson sample per run: the reaction for the perceived row under a mapping drawn from the
        posterior (bijection), or drawn from the row's marginal posterior (independent rows)."""
        post = self._posterior() if self.hypotheses == 'bijection' else self._posterior()[self._b, rows]
        u = self.rng.random(self.B)[:, None]
        h = np.argmax(np.cumsum(post, axis=1) > u * post.sum(axis=1, keepdims=True), axis=1)
        return self.H[h, rows] if self.hypotheses == 'bijection' else h

    def _regret_and_information(self, rows, probs):
        """(B, R) each: expected regret of playing each reaction now for the perceived row (P(best guess
        right) - P(r right)) and the expected information gain, i.e. the expected drop in the entropy of the
        posterior (over mappings, or over the row's reaction) from seeing the light."""
        post = self._posterior() if self.hypotheses == 'bijection' else self._posterior()[self._b, rows]
        w = self._w(rows, probs)
        m = self._marginals()[self._b, rows]

        def entropy(p):
            return -(p * np.log(np.maximum(p, 1e-300))).sum(axis=-1)
        h0 = entropy(post)
        info = np.empty((self.B, self.R))
        for r in range(self.R):
            pg = self._p_seen_green(self._p_green(rows, np.full(self.B, r), w))
            py = np.clip((post * pg).sum(axis=1, keepdims=True), 1e-300, 1 - 1e-16)
            info[:, r] = h0 - (py[:, 0] * entropy(post * pg / py)
                               + (1 - py[:, 0]) * entropy(post * (1 - pg) / (1 - py)))
        return m.max(axis=1, keepdims=True) - m, np.maximum(info, 0.0)

    _IDS_Q = np.linspace(0.0, 1.0, 41)

    def _ids(self, rows, probs):
        """Information-directed sampling (Russo & Van Roy 2018): the distribution over reactions minimising
        (expected regret)^2 / (expected information gain). An optimum mixes at most two reactions, so it is
        searched over all pairs (i, j) and mixing weights q on a grid; then i is played with probability q."""
        regret, info = self._regret_and_information(rows, probs)
        i, j = np.triu_indices(self.R, k=1)
        q = self._IDS_Q[None, None, :]
        d = q * regret[:, i, None] + (1 - q) * regret[:, j, None]    # (B, pairs, Q)
        g = q * info[:, i, None] + (1 - q) * info[:, j, None]
        ratio = np.where(g > 1e-15, d ** 2 / np.maximum(g, 1e-15), np.where(d > 1e-15, np.inf, 0.0))
        flat = ratio.reshape(self.B, -1)
        # among (near-)optimal pairs pick one uniformly, so that symmetric situations (the start) stay unbiased
        best = _uniform_among(flat <= flat.min(axis=1, keepdims=True) * (1 + 1e-9) + 1e-15, self.rng)
        pair, qi = np.divmod(best, len(self._IDS_Q))
        take_i = self.rng.random(self.B) < self._IDS_Q[qi]
        return np.where(take_i, i[pair], j[pair])

    def choose(self, rows, probs=None):
        if self.policy == 'greedy':
            m = self._marginals()[self._b, rows]
            return _uniform_among(m >= m.max(axis=1, keepdims=True) - _TIE_TOL, self.rng)
        if self.policy == 'ids':
            return self._ids(rows, probs)
        first = self._sample(rows)
        if self.policy == 'thompson':
            return first
        return self._top_two(rows, first)

    def _top_two(self, rows, first):
        """Top-two Thompson sampling (Russo 2016), a best-arm-identification rule: with probability 1 - beta
        play a challenger, i.e. re-sample until the reaction differs from the first sample (a few tries), so
        the runner-up keeps being tested instead of the leader being played over and over."""
        challenge = self.rng.random(self.B) >= self.top_two_beta
        out = first.copy()
        pending = challenge.copy()
        for _ in range(self.CHALLENGER_TRIES):
            if not pending.any():
                break
            s = self._sample(rows)
            hit = pending & (s != first)
            out[hit] = s[hit]
            pending &= ~hit
        return out

    def _p_seen_green(self, p_green):
        e = self.feedback_error
        return p_green * (1 - e) + (1 - p_green) * e

    def _p_green(self, rows, reactions, w):
        """P(the demonstrator perceives the expected reaction) per hypothesis: (B, M) or (B, R)."""
        if self.hypotheses == 'bijection':
            # sum_g w_g q(r == h(g)) = q0 + (q1 - q0) * w[h^-1(r)] for permutations h
            w_of_r = np.take_along_axis(w, self.Hinv[:, reactions].T, axis=1)  # (B, M)
            return self._q0 + (self._q1 - self._q0) * w_of_r
        # Row g' (the perceived gesture) maps to r' (hypothesis). Other rows are unknown; the terms they add
        # are taken at their bijective values (exact under bijection, a close approximation otherwise).
        wr = w[self._b, rows][:, None]  # (B, 1)
        hit = (np.arange(self.R)[None, :] == reactions[:, None])  # (B, R): hypothesis r' == executed r
        p_hit = wr * self._q1 + (1 - wr) * self._q0
        other = (self._q1 + (self.K - 2) * self._q0) / max(1, self.K - 1)
        p_miss = wr * self._q0 + (1 - wr) * other
        return np.where(hit, p_hit, p_miss)

    def update(self, rows, reactions, green, probs=None):
        w = self._w(rows, probs)  # (B, K) over the actual gesture
        green = np.asarray(green, dtype=bool)[:, None]
        pg = self._p_green(rows, reactions, w)
        self._cache_post = self._cache_marg = None
        ps = self._p_seen_green(pg)
        ll = np.where(green, np.log(ps), np.log1p(-ps))
        if self.hazard > 0:  # the mapping may have been replaced since the last interaction
            self._mix_in_prior(rows)
        self._add_log_likelihood(rows, ll)
        self.updates += 1

    def _mix_in_prior(self, rows):
        """The exact Bayes filter's prediction step for a mapping replaced with probability `hazard`:
        posterior <- (1 - hazard) posterior + hazard prior (over mappings, or over the perceived row's reaction)."""
        lp = self.logpost if self.hypotheses == 'bijection' else self.logpost[self._b, rows]
        p = np.exp(lp - lp.max(axis=-1, keepdims=True))
        p /= p.sum(axis=-1, keepdims=True)
        mixed = np.log((1 - self.hazard) * p + self.hazard / p.shape[-1])
        if self.hypotheses == 'bijection':
            self.logpost = mixed
        else:
            self.logpost[self._b, rows] = mixed

    def _add_log_likelihood(self, rows, ll):
        """Bayes' rule in log space, after tempering towards the prior by `discount`; renormalised so the
        largest log-posterior is 0 (the values stay finite however many interactions come)."""
        if self.hypotheses == 'bijection':
            if self.discount < 1.0:
                self.logpost *= self.discount
            self.logpost += ll
            self.logpost -= self.logpost.max(axis=1, keepdims=True)
        else:
            if self.discount < 1.0:
                self.logpost[self._b, rows] *= self.discount
            self.logpost[self._b, rows] += ll
            self.logpost[self._b, rows] -= self.logpost[self._b, rows].max(axis=1, keepdims=True)

    def values(self):
        """Posterior probability that reaction r is the right one for gesture g."""
        return self._marginals()


LEARNERS = {cls.kind: cls for cls in (ConfidenceTable, Thompson, Elimination, BayesMapping)}

# Named variants used by the emulator's experiments: name -> (kind, parameters). The bayes variants get the
# noise model (accuracy, reaction_accuracy, feedback_error) from the emulation unless given here. The emulator's
# bayes variants run without the drift filter (hazard 0, every table of docs/LEARNING.md and bench/learning.py);
# switching_bayes is the learner node's setting (the declared hazard).
NO_HAZARD = {'hazard': 0.0}
PRESETS = {
    'confidence_table': ('confidence_table', {}),
    'thompson': ('thompson', {}),
    'discounted_thompson': ('thompson', {'discount': 0.9}),
    'elimination': ('elimination', {}),
    'bayes': ('bayes', NO_HAZARD),
    'bayes_independent': ('bayes', {**NO_HAZARD, 'hypotheses': 'independent'}),
    'bayes_thompson': ('bayes', {**NO_HAZARD, 'policy': 'thompson'}),
    'bayes_top_two': ('bayes', {**NO_HAZARD, 'policy': 'top_two'}),
    'bayes_ids': ('bayes', {**NO_HAZARD, 'policy': 'ids'}),
    'bayes_hard_labels': ('bayes', {**NO_HAZARD, 'use_probabilities': False}),
    'bayes_uniform_confusion': ('bayes', {**NO_HAZARD, 'confusion': None}),
    'discounted_bayes': ('bayes', {**NO_HAZARD, 'discount': 0.97}),
    'switching_bayes': ('bayes', {'hazard': declared('bayes', 'hazard')}),
}


def make_learner(kind, n_gestures, n_reactions, batch=1, seed=SEED, **params):
    """The one factory used by the emulator, the node and the tests; unknown kinds or parameters fail loudly."""
    if kind not in LEARNERS:
        raise ValueError(f'unknown learner kind {kind!r}; known: {", ".join(sorted(LEARNERS))}')
    try:
        return LEARNERS[kind](n_gestures, n_reactions, batch=batch, seed=seed, **params)
    except TypeError as e:
        raise ValueError(f'bad parameters for learner {kind!r}: {e}') from None
