"""Renders labelled simulator camera views with the simulator's `render_views` tool (ground truth is used only as
training labels and for measuring accuracy, never by perception at run time)."""
import os
import subprocess

from gesture_learning import yaml_text

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def tool(name: str) -> str:
    """Path of a C++ tool of this package in the workspace's devel space."""
    ws = os.environ.get('GL_WS', os.path.join(ROOT, 'build', '.ws'))
    path = os.path.join(ws, 'devel', 'lib', 'gesture_learning', name)
    if not os.access(path, os.X_OK):
        raise FileNotFoundError(f'{path}: not built (run make build)')
    return path


def primitive_duration(name: str, primitives_file: str = os.path.join(ROOT, 'config', 'primitives.yaml')) -> float:
    """Seconds from a primitive's start to its return to rest: last waypoint time + return time, x time_scale."""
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
    cmd = [tool('render_views'), '--primitive', primitive, '--time', f'{seconds:.3f}', '--sequence',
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
