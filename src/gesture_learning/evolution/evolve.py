"""One detector's evolution: HyperNEAT CPPNs (neat-python) selected by novelty search, optionally mixed with an
objective; checkpointed as JSON every few generations so an interrupted run resumes to the same result.

A task is fully determined by (training inputs, labels, settings, NEAT config text, run seed, detector id), so
the bank comes out byte-identical whatever the number of workers or where they run.
"""
import contextlib
import hashlib
import json
import os
import random
import tempfile
import threading
from typing import Dict, List, Optional

import neat
import numpy as np

from . import cppn, state
from .novelty import NoveltyArchive, fisher_separation, novelty_scores

FORMAT = 'gesture_learning/detector_checkpoint'

# neat-python 2.0 draws every random number from the global `random` module (Population(seed=...) calls
# random.seed). Anything else in the process that draws from it -- Dask's scheduler and worker threads do -- would
# shift the stream and break reproducibility. So each evolution gets a private random.Random, bound in place of
# the module-level functions neat-python imported (genome, genes, attributes: `from random import ...`;
# reproduction: `random.choice`), and evolutions in one process take turns (the lock).
_RANDOM_LOCK = threading.Lock()
_NEAT_RANDOM_NAMES = {'neat.genome': ('choice', 'random', 'shuffle'), 'neat.genes': ('random',),
                      'neat.attributes': ('choice', 'gauss', 'random', 'uniform', 'randint')}


@contextlib.contextmanager
def private_random(rng: random.Random):
    """Makes neat-python draw from `rng` (and only from it) inside the block."""
    import importlib
    saved = []
    try:
        for mod_name, names in _NEAT_RANDOM_NAMES.items():
            mod = importlib.import_module(mod_name)
            for n in names:
                saved.append((mod, n, getattr(mod, n)))
                setattr(mod, n, getattr(rng, n))
        repro = importlib.import_module('neat.reproduction')
        saved.append((repro, 'random', repro.random))
        repro.random = rng
        yield rng
    finally:
        for mod, n, v in reversed(saved):
            setattr(mod, n, v)


class EvolutionInterrupted(RuntimeError):
    """Raised by the test hook `stop_after_generation` after the checkpoint of that generation is written."""


def detector_seed(run_seed: int, detector_id: int) -> int:
    """A detector's own seed, derived from the run seed (independent streams per detector)."""
    return int(np.random.SeedSequence([int(run_seed), int(detector_id)]).generate_state(1)[0])


def make_neat_config(ini_text: str, source: str = 'cppn_neat.ini') -> neat.Config:
    """neat.Config from the ini text (neat-python reads only files, so the text goes through a temporary file:
    the text, not a path, travels to remote workers)."""
    with tempfile.NamedTemporaryFile('w', suffix='.ini', delete=False) as f:
        f.write(ini_text)
        path = f.name
    try:
        config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                             neat.DefaultStagnation, path)
    except Exception as e:  # neat-python raises bare Exception/RuntimeError on bad items
        raise ValueError(f'{source}: {e}') from None
    finally:
        os.unlink(path)
    cppn.check_neat_config(config, source)
    return config


def task_digest(shared: Dict, spec: Dict) -> str:
    """Identifies what a checkpoint belongs to: a checkpoint of another run is refused, never silently reused."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(shared['X'], dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(shared['y'], dtype=np.int64).tobytes())
    h.update(np.ascontiguousarray(shared['descriptor_rows'], dtype=np.int64).tobytes())
    h.update(json.dumps(shared['settings'], sort_keys=True).encode())
    h.update(shared['neat_ini'].encode())
    h.update(json.dumps([spec['detector_id'], spec['seed'], spec['positive_classes']]).encode())
    if spec.get('objective_rows') is not None:
        h.update(json.dumps(spec['objective_rows']).encode())
    return h.hexdigest()


def _write_json_atomic(path: str, obj) -> None:
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        json.dump(obj, f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _read_checkpoint(path: str, digest: str) -> Optional[Dict]:
    if not os.path.exists(path):
        return None
    try:
        with open(path) as f:
            d = json.load(f)
    except (OSError, ValueError) as e:
        raise ValueError(f'{path}: unreadable checkpoint ({e}); delete it to start this detector again') from None
    if d.get('format') != FORMAT or d.get('version') != 1:
        raise ValueError(f"{path}: field 'format'/'version' is not {FORMAT} version 1")
    if d.get('digest') != digest:
        raise ValueError(f"{path}: checkpoint of a different run (field 'digest' differs: other data, settings, "
                         f'seed or NEAT config); use another --out folder or delete the checkpoints')
    return d


def evolve_detector(shared: Dict, spec: Dict) -> Dict:
    """Evolves one detector; returns its result (JSON-compatible). See evolve_bank for the fields."""
    from threadpoolctl import threadpool_limits
    rng = random.Random(int(spec['seed']))
    with _RANDOM_LOCK, private_random(rng), threadpool_limits(1):
        # one core per task; also keeps BLAS summation order independent of the number of workers
        return _evolve(shared, spec, rng)


def _evolve(shared: Dict, spec: Dict, rng: random.Random) -> Dict:
    settings = shared['settings']
    sub, nov, bank = settings['substrate'], settings['novelty'], settings['bank']
    X = np.asarray(shared['X'], dtype=np.float64)
    y = np.asarray(shared['y'], dtype=np.int64)
    rows = np.asarray(shared['descriptor_rows'], dtype=np.int64)
    positive = np.isin(y, spec['positive_classes'])
    # the objective's rows (objective.sample_fraction, bank.objective_rows); novelty always sees the descriptor rows
    orows = np.arange(len(y)) if spec.get('objective_rows') is None else np.asarray(spec['objective_rows'],
                                                                                    dtype=np.int64)
    digest = task_digest(shared, spec)
    ckpt_dir = spec.get('checkpoint_dir')
    ckpt_path = result_path = None
    if ckpt_dir:
        ckpt_path = os.path.join(ckpt_dir, f"detector_{spec['detector_id']:03d}.checkpoint.json")
        result_path = os.path.join(ckpt_dir, f"detector_{spec['detector_id']:03d}.result.json")
        done = _read_checkpoint(result_path, digest)
        if done is not None:
            return done['result']

    config = make_neat_config(shared['neat_ini'])
    substrate = cppn.Substrate(sub['size'], sub['weight_threshold'], sub['max_weight'])
    archive = NoveltyArchive(nov['archive_threshold'], nov['lower_after'], nov['lower_factor'],
                             nov['raise_above'], nov['raise_factor'], nov['archive_max_size'])
    mix = float(nov['objective_mix'])
    generations = int(bank['generations'])
    every = int(bank['checkpoint_every'])
    history: List[Dict] = []
    champion = None

    saved = _read_checkpoint(ckpt_path, digest) if ckpt_path else None
    if saved is not None:
        pop = state.population_from_json(saved['neat'], config, rng)
        archive.restore(saved['archive'])
        history = saved['history']
        champion = saved['champion']
    else:
        pop = neat.Population(config)      # draws from rng (private_random), seeded with the detector's seed

    while pop.generation < generations:
        genomes = list(pop.population.values())
        W, b = substrate.decode_population(genomes, config)
        Y = cppn.detector_outputs(W, b, X)                 # (n_train, pop)
        descriptors = Y[rows].T                            # (pop, n_descriptor)
        novelty = novelty_scores(descriptors, archive.array(descriptors.shape[1]), int(nov['k']))
        objective = fisher_separation(Y[orows], positive[orows])
        top = float(novelty.max())
        fitness = (1.0 - mix) * (novelty / top if top > 0 else novelty) + mix * objective
        for g, f in zip(genomes, fitness):
            g.fitness = float(f)
        added = archive.update(descriptors, novelty)
        best = int(np.argmax(objective))
        if champion is None or objective[best] > champion['objective']:
            g = genomes[best]
            champion = {'objective': float(objective[best]), 'generation': pop.generation,
                        'genome': state.genome_to_json(g), 'bias': float(b[best]),
                        'weights': [float(v) for v in W[best]], 'size': list(g.size())}
        sizes = np.array([g.size() for g in genomes], dtype=np.float64)
        history.append({'generation': pop.generation, 'fitness_mean': float(fitness.mean()),
                        'fitness_max': float(fitness.max()), 'objective_mean': float(objective.mean()),
                        'objective_max': float(objective.max()), 'novelty_mean': float(novelty.mean()),
                        'novelty_max': top, 'archive_size': len(archive.entries),
                        'archive_threshold': archive.threshold, 'archive_added': added,
                        'cppn_nodes_mean': float(sizes[:, 0].mean()), 'cppn_nodes_max': int(sizes[:, 0].max()),
                        'cppn_connections_mean': float(sizes[:, 1].mean()),
                        'cppn_connections_max': int(sizes[:, 1].max()), 'species': len(pop.species.species)})
        _next_generation(pop)
        if ckpt_path and (pop.generation % every == 0 or pop.generation == generations):
            _write_json_atomic(ckpt_path, {'format': FORMAT, 'version': 1, 'digest': digest,
                                           'neat': state.population_to_json(pop, rng), 'archive': archive.state(),
                                           'history': history, 'champion': champion})
        stop = spec.get('stop_after_generation')
        if stop is not None and pop.generation >= stop:
            raise EvolutionInterrupted(f"detector {spec['detector_id']}: stopped after generation {pop.generation}")

    result = {'id': spec['detector_id'], 'seed': spec['seed'], 'positive_classes': list(spec['positive_classes']),
              'bias': champion['bias'], 'weights': champion['weights'], 'objective': champion['objective'],
              'champion_generation': champion['generation'], 'cppn_nodes': champion['size'][0],
              'cppn_connections': champion['size'][1], 'history': history,
              'archive_size': len(archive.entries), 'archive_threshold': archive.threshold}
    if result_path:
        _write_json_atomic(result_path, {'format': FORMAT, 'version': 1, 'digest': digest, 'result': result})
        if os.path.exists(ckpt_path):
            os.remove(ckpt_path)
    return result


def _next_generation(pop: neat.Population) -> None:
    """neat.Population.run's steps after evaluation (reproduce, extinction, speciate), one generation."""
    config = pop.config
    pop.population = pop.reproduction.reproduce(config, pop.species, config.pop_size, pop.generation)
    if not pop.species.species:
        if not config.reset_on_extinction:
            raise neat.CompleteExtinctionException()
        pop.population = pop.reproduction.create_new(config.genome_type, config.genome_config, config.pop_size)
    pop.species.speciate(config, pop.population, pop.generation)
    pop.reproduction.ancestors.clear()   # bookkeeping neat-python never reads back; would grow without bound
    pop.generation += 1
