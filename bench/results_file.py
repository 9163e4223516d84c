"""bench/results.json: one JSON object, one key per metric, each {value, unit, compared_with, ...}."""
import json
import os
import platform
import time

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'results.json')


def metric(value, unit, compared_with, **extra):
    """One entry: the measured value, its unit, and what it was compared with (a reference or a target)."""
    entry = {'value': value, 'unit': unit, 'compared_with': compared_with,
             'measured_at': time.strftime('%Y-%m-%dT%H:%M:%S'), 'machine': f'{platform.node()} ({os.cpu_count()} cores)'}
    entry.update(extra)
    return entry


def merge(metrics: dict) -> None:
    """Adds or replaces the given metrics, keeping every other metric already in the file."""
    current = {}
    if os.path.exists(RESULTS):
        with open(RESULTS) as f:
            current = json.load(f)
    current.update(metrics)
    tmp = RESULTS + '.tmp'
    with open(tmp, 'w') as f:
        json.dump(dict(sorted(current.items())), f, indent=2)
        f.write('\n')
    os.replace(tmp, RESULTS)
