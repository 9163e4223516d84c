"""JSON checkpoints of a neat-python evolution, so that a run resumes exactly where it stopped.

neat-python's own Checkpointer pickles (population, config, species, random state); unpickling a file runs
arbitrary code, so a checkpoint picked up from a shared folder would be a hazard. This module writes the same state
as plain JSON instead: genomes (every gene attribute by name), species, the innovation tracker, the three id
counters and the state of the random.Random that neat-python draws from (evolve.private_random). Dict orders are kept, because neat-python iterates dicts and sets built from them.
"""
import itertools
import random
from typing import Dict, List, Tuple

import neat
from neat.species import Species


def _peek(counter) -> int:
    """Next value of an itertools.count without losing it (returns it; the caller re-creates the counter)."""
    return next(counter)


def genome_to_json(g) -> Dict:
    node_attrs = [a.name for a in g.nodes[next(iter(g.nodes))]._gene_attributes] if g.nodes else []
    conn_attrs = ['weight', 'enabled']
    return {
        'key': g.key, 'fitness': g.fitness,
        'nodes': [[k] + [getattr(n, a) for a in node_attrs] for k, n in g.nodes.items()],
        'node_attributes': node_attrs,
        'connections': [[c.key[0], c.key[1], c.innovation] + [getattr(c, a) for a in conn_attrs]
                        for c in g.connections.values()],
    }


def genome_from_json(d: Dict, config: neat.Config):
    gc = config.genome_config
    g = config.genome_type(d['key'])
    g.fitness = d['fitness']
    attrs = d['node_attributes']
    for row in d['nodes']:
        n = gc.node_gene_type(int(row[0]))
        for a, v in zip(attrs, row[1:]):
            setattr(n, a, v)
        g.nodes[n.key] = n
    for row in d['connections']:
        c = gc.connection_gene_type((int(row[0]), int(row[1])), innovation=int(row[2]))
        c.weight = float(row[3])
        c.enabled = bool(row[4])
        g.connections[c.key] = c
    return g


def population_to_json(pop: neat.Population, rng: random.Random) -> Dict:
    """Everything the next generation depends on (call between generations)."""
    gc = pop.config.genome_config
    genome_next = _peek(pop.reproduction.genome_indexer)
    pop.reproduction.genome_indexer = itertools.count(genome_next)
    species_next = _peek(pop.species.indexer)
    pop.species.indexer = itertools.count(species_next)
    node_next = None
    if gc.node_indexer is not None:
        node_next = _peek(gc.node_indexer)
        gc.node_indexer = itertools.count(node_next)
    tracker = pop.reproduction.innovation_tracker
    rstate = rng.getstate()
    return {
        'generation': pop.generation,
        'population': [genome_to_json(g) for g in pop.population.values()],
        'species': [{'key': s.key, 'created': s.created, 'last_improved': s.last_improved,
                     'representative': s.representative.key, 'members': list(s.members.keys()),
                     'fitness': s.fitness, 'adjusted_fitness': s.adjusted_fitness,
                     'fitness_history': list(s.fitness_history)} for s in pop.species.species.values()],
        'genome_to_species': [[k, v] for k, v in pop.species.genome_to_species.items()],
        'genome_indexer_next': genome_next, 'species_indexer_next': species_next, 'node_indexer_next': node_next,
        'innovation': {'global_counter': tracker.global_counter,
                       'generation_innovations': [[a, b, t, n] for (a, b, t), n in
                                                  tracker.generation_innovations.items()]},
        'random_state': [rstate[0], list(rstate[1]), rstate[2]],
    }


def population_from_json(d: Dict, config: neat.Config, rng: random.Random) -> neat.Population:
    """Re-creates the Population saved by population_to_json and puts rng back in the saved state."""
    genomes = [genome_from_json(g, config) for g in d['population']]
    population = {g.key: g for g in genomes}
    species_set = config.species_set_type(config.species_set_config, None)
    for sd in d['species']:
        s = Species(sd['key'], sd['created'])
        s.last_improved = sd['last_improved']
        s.representative = population[sd['representative']]
        s.members = {k: population[k] for k in sd['members']}
        s.fitness = sd['fitness']
        s.adjusted_fitness = sd['adjusted_fitness']
        s.fitness_history = list(sd['fitness_history'])
        species_set.species[s.key] = s
    species_set.genome_to_species = {int(k): int(v) for k, v in d['genome_to_species']}
    species_set.indexer = itertools.count(d['species_indexer_next'])
    pop = neat.Population(config, initial_state=(population, species_set, d['generation']))
    pop.reproduction.genome_indexer = itertools.count(d['genome_indexer_next'])
    tracker = pop.reproduction.innovation_tracker
    tracker.global_counter = d['innovation']['global_counter']
    tracker.generation_innovations = {(a, b, t): n for a, b, t, n in d['innovation']['generation_innovations']}
    config.genome_config.innovation_tracker = tracker
    gc = config.genome_config
    gc.node_indexer = None if d['node_indexer_next'] is None else itertools.count(d['node_indexer_next'])
    rs = d['random_state']
    rng.setstate((rs[0], tuple(rs[1]), rs[2]))
    return pop
