"""The learner node's own settings (the `node:` section of config/learning.yaml, as ROS parameters), checked
before the node uses any of them (ROS-free, so tests need no master).

ROS parameters arrive as whatever the YAML or a `<param>` said: `feedback_timeout: abc` is a string,
`table_origin: [0, 1]` has two numbers, `perturb: 'false'` is a non-empty (so true) string. Each is refused with
a ConfigError naming the source and the field, which the node reports before it exits, instead of a traceback
(or, for the string 'false', silently meaning true).
"""
import math

from .session import ConfigError

# field: (default, lowest, highest, lowest included); seconds, confidences 0..1, metres
NUMBERS = {
    'min_classification_confidence': (0.0, 0.0, 1.0, True),
    'min_light_confidence': (0.5, 0.0, 1.0, True),
    'feedback_timeout': (20.0, 0.0, 86400.0, False),
    'action_timeout': (60.0, 0.0, 86400.0, False),
    'ego_motion_settle': (0.5, 0.0, 3600.0, True),
    'light_settle': (0.5, 0.0, 3600.0, True),
    'cell_size': (0.2, 0.0, 100.0, False),
}
POINTS = {'table_origin': [0.0, -1.5, 1.5], 'light_position': [1.0, 0.0, 0.75]}   # [x, y, z] in m
NAMES = {'marker_frame': 'world', 'gesture_topic': 'gesture', 'light_topic': 'feedback_light',
         'table_topic': 'confidence_table', 'marker_topic': 'learner_markers', 'action': 'execute_primitive'}
FLAGS = {'perturb': True}


def _number(value, field, source):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(f'{source}: field "{field}" must be a finite number, got {value!r}')
    return float(value)


def read_node_settings(node, source):
    """The node options (defaults filled in), or ConfigError naming `source` and the field (node.<field>)."""
    if node is None:
        node = {}
    if not isinstance(node, dict):
        raise ConfigError(f'{source}: field "node" must be a mapping, got {node!r}')
    out = {}
    for key, (default, low, high, low_included) in NUMBERS.items():
        v = _number(node.get(key, default), f'node.{key}', source)
        if not ((v >= low if low_included else v > low) and v <= high):
            raise ConfigError(f'{source}: field "node.{key}" must be in {"[" if low_included else "("}{low:g}, '
                              f'{high:g}], got {v:g}')
        out[key] = v
    for key, default in POINTS.items():
        v = node.get(key, default)
        if not isinstance(v, (list, tuple)) or len(v) != 3:
            raise ConfigError(f'{source}: field "node.{key}" must be [x, y, z] (3 numbers, m), got {v!r}')
        out[key] = [_number(x, f'node.{key}[{i}]', source) for i, x in enumerate(v)]
    for key, default in NAMES.items():
        v = node.get(key, default)
        if not isinstance(v, str) or not v:
            raise ConfigError(f'{source}: field "node.{key}" must be a non-empty name, got {v!r}')
        out[key] = v
    for key, default in FLAGS.items():
        v = node.get(key, default)
        if not isinstance(v, bool):
            raise ConfigError(f'{source}: field "node.{key}" must be true or false, got {v!r}')
        out[key] = v
    return out
