"""HyperNEAT substrate and vectorised CPPN decoding.

A detector is a single-layer network: S x S inputs (one per cell of the preprocessed affinity matrix, row-major)
and one tanh output with a bias (thesis §2.8.4). Its weights are not evolved directly: a CPPN (a neat-python
genome) is queried at every substrate coordinate and its answer becomes the connection weight. HyperNEAT's point is
that the CPPN does not care about S, so the same genome decodes at 10, 16 or 32.

CPPN inputs (4): x, y of the substrate input cell in [-1, 1] (col, row), d = distance of the cell from the
centre / sqrt(2) in [0, 1], and a constant 1 (bias input). The output neuron sits at the centre, so its
coordinates are constants and need no input of their own.
CPPN outputs (2): output 0 = connection weight of the queried cell; output 1, queried at the output neuron's
position (0, 0, d=0), = the detector's bias.
Expression (HyperNEAT): the CPPN answer a is clamped to [-1, 1]; |a| <= threshold expresses nothing (weight 0);
otherwise w = sign(a) * (|a| - threshold) / (1 - threshold) * max_weight.

Decoding evaluates the phenotype neat-python's ``neat.nn.FeedForwardNetwork`` would build (same required nodes,
same links, same bias/response/aggregation) but over all S*S + 1 query points at once with numpy, instead of one
``activate`` call per point; ``test_evolution_cppn.py`` checks both give the same numbers on grown genomes.
"""
from typing import Dict, List, Sequence, Tuple

import numpy as np
import neat
import neat.graphs

CPPN_INPUTS = 4
CPPN_OUTPUTS = 2


# Vectorised twins of neat.activations (same clamps and gains, so results match neat-python's scalar versions).
# np.clip is avoided: its Python-level argument checks cost more than the arithmetic on ~100 points.
def _clip(z, lo, hi):
    return np.minimum(np.maximum(z, lo), hi)


def _sigmoid(z):
    z = _clip(5.0 * z, -60.0, 60.0)
    return 1.0 / (1.0 + np.exp(-z))


def _tanh(z):
    return np.tanh(_clip(2.5 * z, -60.0, 60.0))


def _sin(z):
    return np.sin(_clip(5.0 * z, -60.0, 60.0))


def _gauss(z):
    z = _clip(z, -3.4, 3.4)
    return np.exp(-5.0 * z ** 2)


VECTOR_ACTIVATIONS = {
    'sigmoid': _sigmoid, 'tanh': _tanh, 'sin': _sin, 'gauss': _gauss,
    'abs': np.abs, 'identity': lambda z: z, 'relu': lambda z: np.maximum(z, 0.0),
    'clamped': lambda z: _clip(z, -1.0, 1.0), 'hat': lambda z: np.maximum(0.0, 1.0 - np.abs(z)),
    'square': lambda z: z ** 2, 'cube': lambda z: z ** 3, 'exp': lambda z: np.exp(_clip(z, -60.0, 60.0)),
}
# Aggregations of an empty input list follow neat-python (product of nothing is 1, everything else 0).
VECTOR_AGGREGATIONS = {'sum', 'product', 'max', 'min', 'mean'}


MAX_POPULATION, MAX_INITIAL_HIDDEN = 10_000, 1000


def check_neat_config(config: neat.Config, source: str) -> None:
    """Refuses a neat-python config that the substrate or the vectorised decoder cannot use."""
    gc = config.genome_config
    # the population and the initial hidden nodes size what every generation allocates and queries
    if not 1 <= config.pop_size <= MAX_POPULATION:
        raise ValueError(f'{source}: [NEAT] pop_size must be in 1..{MAX_POPULATION}, got {config.pop_size}')
    if not 0 <= gc.num_hidden <= MAX_INITIAL_HIDDEN:
        raise ValueError(f'{source}: [DefaultGenome] num_hidden must be in 0..{MAX_INITIAL_HIDDEN}, got {gc.num_hidden}')
    if gc.num_inputs != CPPN_INPUTS or gc.num_outputs != CPPN_OUTPUTS:
        raise ValueError(f'{source}: [DefaultGenome] num_inputs must be {CPPN_INPUTS} (x, y, d, bias) and '
                         f'num_outputs {CPPN_OUTPUTS} (weight, bias); got {gc.num_inputs} and {gc.num_outputs}')
    if not gc.feed_forward:
        raise ValueError(f'{source}: [DefaultGenome] feed_forward must be True (a CPPN is queried once per point)')
    bad = [a for a in gc.activation_options if a not in VECTOR_ACTIVATIONS]
    if bad:
        raise ValueError(f'{source}: activation_options {bad} have no vectorised version; '
                         f'use some of {sorted(VECTOR_ACTIVATIONS)}')
    bad = [a for a in gc.aggregation_options if a not in VECTOR_AGGREGATIONS]
    if bad:
        raise ValueError(f'{source}: aggregation_options {bad} have no vectorised version; '
                         f'use some of {sorted(VECTOR_AGGREGATIONS)}')


def substrate_queries(size: int) -> np.ndarray:
    """(S*S + 1, 4) CPPN inputs: one row per input cell (row-major), then the output neuron at the centre."""
    if size < 1:
        raise ValueError(f'substrate size must be >= 1, got {size}')
    axis = np.linspace(-1.0, 1.0, size) if size > 1 else np.zeros(1)
    yy, xx = np.meshgrid(axis, axis, indexing='ij')          # yy = row coordinate, xx = column coordinate
    x, y = xx.reshape(-1), yy.reshape(-1)
    d = np.sqrt(x * x + y * y) / np.sqrt(2.0)
    q = np.stack([x, y, d, np.ones_like(x)], axis=1)
    return np.vstack([q, [[0.0, 0.0, 0.0, 1.0]]])


def compile_cppn(genome, config: neat.Config) -> List[Tuple]:
    """The evaluation plan of the network neat-python's FeedForwardNetwork.create builds, in O(connections): the
    same required nodes (neat.graphs.required_for_output), the same links in the same order (so sums add up in the
    same order as neat's), each node with its depth (inputs 0, a node 1 + the deepest of its inputs).
    Returns [(node, depth, activation, aggregation, bias, response, [(input, weight), ...])] in topological order."""
    gc = config.genome_config
    inputs = gc.input_keys
    enabled = [cg for cg in genome.connections.values() if cg.enabled]
    required = neat.graphs.required_for_output(inputs, gc.output_keys, [cg.key for cg in enabled])
    usable = required.union(inputs)
    links: Dict[int, List[Tuple[int, float]]] = {n: [] for n in required}
    for cg in enabled:
        i, o = cg.key
        if o in required and i in usable:
            links[o].append((i, cg.weight))
    # Kahn's algorithm: a node is ready once every node it reads from has a depth.
    depth = {k: 0 for k in inputs}
    waiting = {}
    readers: Dict[int, List[int]] = {}
    for n in required:
        deps = {i for i, _ in links[n] if i not in depth}
        waiting[n] = len(deps)
        for i in deps:
            readers.setdefault(i, []).append(n)
    ready = sorted(n for n, c in waiting.items() if c == 0)
    order = []
    while ready:
        n = ready.pop()
        ln = links[n]
        depth[n] = 1 + max([depth[i] for i, _ in ln]) if ln else 1
        ng = genome.nodes[n]
        order.append((n, depth[n], ng.activation, ng.aggregation, ng.bias, ng.response, ln))
        for r in readers.get(n, ()):
            waiting[r] -= 1
            if waiting[r] == 0:
                ready.append(r)
    if len(order) != len(required):
        raise ValueError(f'CPPN genome {genome.key} has a cycle among nodes {sorted(set(required) - set(depth))}')
    return order


_REDUCE = {'sum': np.add, 'product': np.multiply, 'max': np.maximum, 'min': np.minimum, 'mean': np.add}


def query_cppns(genomes: Sequence, config: neat.Config, queries: np.ndarray) -> np.ndarray:
    """CPPN outputs of many genomes at every query point: (n_genomes, n_queries, CPPN_OUTPUTS).

    All nodes of all genomes form one table of rows (one row = one node's value at every query point); nodes of
    equal depth are evaluated together: gather their inputs, weight them, reduce each node's links in order with
    ufunc.reduceat (left to right, like neat's sum()), then bias + response * s and one call per activation kind.
    So the cost in numpy calls is per depth level of the whole population, not per node and never per point."""
    gc = config.genome_config
    n_in = len(gc.input_keys)
    n = queries.shape[0]
    row_of_input = {k: i for i, k in enumerate(gc.input_keys)}
    levels: Dict[int, List] = {}
    out_rows = np.empty((len(genomes), len(gc.output_keys)), dtype=np.int64)
    next_row = n_in
    for gi, g in enumerate(genomes):
        rows = dict(row_of_input)
        for node, depth, act, agg, bias, response, links in compile_cppn(g, config):
            rows[node] = next_row
            levels.setdefault(depth, []).append((next_row, act, agg, bias, response,
                                                 [(rows[i], w) for i, w in links]))
            next_row += 1
        for j, k in enumerate(gc.output_keys):
            out_rows[gi, j] = rows[k]
    V = np.empty((next_row, n))
    V[:n_in] = queries.T
    for depth in sorted(levels):
        items = levels[depth]
        tgt = np.array([it[0] for it in items], dtype=np.int64)
        bias = np.array([it[3] for it in items])
        resp = np.array([it[4] for it in items])
        S = np.empty((len(items), n))
        for agg in {it[2] for it in items}:
            idx = [j for j, it in enumerate(items) if it[2] == agg]
            with_links = [j for j in idx if items[j][5]]
            without = [j for j in idx if not items[j][5]]
            if without:  # neat-python: product of nothing is 1, every other aggregation of nothing is 0
                S[without] = 1.0 if agg == 'product' else 0.0
            if with_links:
                src, w, starts, counts = [], [], [], []
                for j in with_links:
                    starts.append(len(src))
                    counts.append(len(items[j][5]))
                    for r, wt in items[j][5]:
                        src.append(r)
                        w.append(wt)
                contrib = V[np.array(src, dtype=np.int64)] * np.array(w)[:, None]
                red = _REDUCE[agg].reduceat(contrib, np.array(starts, dtype=np.int64), axis=0)
                if agg == 'mean':
                    red = red / np.array(counts, dtype=np.float64)[:, None]
                S[with_links] = red
        Z = bias[:, None] + resp[:, None] * S
        for act in {it[1] for it in items}:
            idx = [j for j, it in enumerate(items) if it[1] == act]
            V[tgt[idx]] = VECTOR_ACTIVATIONS[act](Z[idx])
    return V[out_rows].transpose(0, 2, 1)


def query_cppn(genome, config: neat.Config, queries: np.ndarray) -> np.ndarray:
    """All CPPN outputs of one genome for every query row at once: (n_queries, CPPN_OUTPUTS)."""
    return query_cppns([genome], config, queries)[0]


def express(a: np.ndarray, threshold: float, max_weight: float) -> np.ndarray:
    """HyperNEAT weight expression: clamp to [-1, 1], cut |a| <= threshold, rescale the rest to max_weight."""
    a = _clip(np.asarray(a, dtype=np.float64), -1.0, 1.0)
    mag = np.abs(a)
    w = np.sign(a) * (mag - threshold) / (1.0 - threshold) * max_weight
    return np.where(mag > threshold, w, 0.0)


class Substrate:
    """An S x S -> 1 substrate with its query points computed once."""

    def __init__(self, size: int, weight_threshold: float, max_weight: float):
        if not 0.0 <= weight_threshold < 1.0:
            raise ValueError(f'substrate.weight_threshold must be in [0, 1), got {weight_threshold}')
        if max_weight <= 0:
            raise ValueError(f'substrate.max_weight must be > 0, got {max_weight}')
        self.size = int(size)
        self.weight_threshold = float(weight_threshold)
        self.max_weight = float(max_weight)
        self.queries = substrate_queries(self.size)

    def decode(self, genome, config: neat.Config) -> Tuple[np.ndarray, float]:
        """(weights (S*S,), bias) of the detector this CPPN encodes."""
        W, b = self.decode_population([genome], config)
        return W[0], float(b[0])

    def decode_population(self, genomes: Sequence, config: neat.Config) -> Tuple[np.ndarray, np.ndarray]:
        """(W (n, S*S), b (n,)) for many genomes, all decoded together (query_cppns)."""
        if not len(genomes):
            return np.empty((0, self.size * self.size)), np.empty(0)
        out = query_cppns(genomes, config, self.queries)
        raw = np.concatenate([out[:, :-1, 0], out[:, -1:, 1]], axis=1)
        e = express(raw, self.weight_threshold, self.max_weight)
        return np.ascontiguousarray(e[:, :-1]), np.ascontiguousarray(e[:, -1])


def decode_one_query_at_a_time(genome, config: neat.Config, substrate: Substrate) -> Tuple[np.ndarray, float]:
    """The slow reference: neat-python's FeedForwardNetwork.activate once per substrate point (bench, tests)."""
    net = neat.nn.FeedForwardNetwork.create(genome, config)
    raw = np.array([net.activate(list(q)) for q in substrate.queries])
    weights = express(raw[:-1, 0], substrate.weight_threshold, substrate.max_weight)
    bias = float(express(raw[-1:, 1], substrate.weight_threshold, substrate.max_weight)[0])
    return weights, bias


def detector_outputs(W: np.ndarray, b: np.ndarray, X: np.ndarray) -> np.ndarray:
    """tanh(b + X W^T): (n_examples, n_detectors) outputs of detectors (rows of W) on preprocessed inputs X."""
    return np.tanh(np.asarray(X) @ np.asarray(W).T + np.asarray(b)[None, :])


def cppn_size(genome) -> Tuple[int, int]:
    """(nodes, enabled connections) of a CPPN genome: neat-python's own measure."""
    return genome.size()
