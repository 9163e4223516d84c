"""Renders labelled simulator camera views with the simulator's `render_views` tool (ground truth is used only as
training labels and for measuring accuracy, never by perception at run time)."""
import os
import subprocess
from typing import Optional

from gesture_learning import package_paths, yaml_text


def primitive_duration(name: str, primitives_file: Optional[str] = None) -> float:
    """Seconds from a primitive's start to its return to rest: last waypoint time + return time, x time_scale.
    primitives_file: the package's config/primitives.yaml when not given."""
    primitives_file = primitives_file or package_paths.path('config/primitives.yaml')
    with open(primitives_file) as f:
        lib = yaml_text.load(f)
    try:
        p = lib['primitives'][name]
    except KeyError:
        raise KeyError(f'{primitives_file}: no primitive {name!r}') from None
    peak = max((w['t'] for track in p.get('tracks', []) for w in track.get('waypoints', [])), default=0.0)
    return (peak + float(p.get('return', 1.0))) * float(lib.get('time_scale', 1.0))  # the simulator's default return: 1 s


def render(out: str, primitive: str, seed: int, distance: float, leds: str = 'off', seconds: float = 2.0,
           randomise: bool = True) -> str:
    """Renders a --sequence of both cameras while `primitive` runs; returns the output folder."""
    cmd = [package_paths.tool('render_views'), '--primitive', primitive, '--time', f'{seconds:.3f}', '--sequence',
           '--seed', str(seed), '--distance', f'{distance}', '--leds', leds, '--out', out]
    if randomise:
        cmd.append('--randomise')
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return out


def render_grid(root: str, primitives, distances, leds, first_seed: int, seconds: float = 2.0):
    """Every primitive x distance x LED colour, each with its own seed; returns the folders."""
    dirs, seed = [], first_seed
    for p in primitives:
        for d in distances:
            for led in leds:
                dirs.append(render(os.path.join(root, f'{p}_{d}_{led}_{seed}'), p, seed, d, led, seconds))
                seed += 1
    return dirs
