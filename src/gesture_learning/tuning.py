"""Live tuning: the dynamic_reconfigure entries of a node, made from the settings' one declaration (ROS-free).

A setting is declared once, with its key, type, default, unit and range: in C++ (common/settings.h, a group's
markLive) or in Python (gesture_learning.settings, `Setting(..., live=True)`). The .cfg scripts in cfg/ do not
repeat any of it: they hand the declarations to `add_to_generator`, which adds one dynamic_reconfigure parameter
per live setting (named by `tuning_name`, grouped by section, its range made closed), so the docs table, the YAML
and ROS parameter readers and rqt_reconfigure show the same default and range. C++ declarations reach the .cfg as
the YAML the build writes with the settings_declarations tool (liveSettingsYaml); Python ones directly
(`declarations`).

dynamic_reconfigure clamps a value to [min, max]; the node then sets it through its settings group, which refuses
what the range cannot state (rules between keys), and answers with the values in force.
"""
import math
from typing import Dict, List

from gesture_learning import settings as gs
from gesture_learning import yaml_text

# The private sub-namespace of a node's dynamic_reconfigure server (C++: ros/tuning.h kTuningNamespace): its
# parameters there are the server's copy of the live values, not settings, so the settings readers skip it.
TUNING_NAMESPACE = 'tuning'

# dynamic_reconfigure's types by the settings' types
_PY_TYPES = {'bool': 'bool', 'int': 'int', 'float': 'double', 'text': 'str'}
INT_MIN, INT_MAX = -2 ** 31, 2 ** 31 - 1


def tuning_name(key: str) -> str:
    """The dynamic_reconfigure name of a setting: its key with '/' and '.' as '_' (names are C++ identifiers)."""
    return key.replace('/', '_').replace('.', '_')


def _closed(r: gs.Range, integer: bool):
    lo, hi = r.lo, r.hi
    if integer:
        lo = None if lo is None else (math.floor(lo) + 1 if r.lo_open else math.ceil(lo))
        hi = None if hi is None else (math.ceil(hi) - 1 if r.hi_open else math.floor(hi))
        lo = None if lo is None or lo <= INT_MIN else lo
        hi = None if hi is None or hi >= INT_MAX else hi
    else:
        lo = None if lo is None else (math.nextafter(lo, math.inf) if r.lo_open else float(lo))
        hi = None if hi is None else (math.nextafter(hi, -math.inf) if r.hi_open else float(hi))
    return lo, hi


def declarations(group: gs.Group) -> List[Dict]:
    """The live settings of a Python group, in the form liveSettingsYaml writes for a C++ group."""
    out = []
    for s in group.settings:
        if not s.live:
            continue
        if s.type not in _PY_TYPES:
            raise ValueError(f"{group.name}: setting '{s.key}' of type {s.type} cannot be live")
        d = {'key': s.key, 'name': tuning_name(s.key), 'type': _PY_TYPES[s.type], 'default': s.default,
             'unit': s.unit, 'doc': s.doc, 'choices': list(s.choices)}
        if s.type in ('int', 'float'):
            d['min'], d['max'] = _closed(s.range, s.type == 'int')
        out.append(d)
    return out


def read_declarations(path: str) -> List[Dict]:
    """The YAML liveSettingsYaml wrote (a C++ group's live settings), each with its tuning name added."""
    decls = yaml_text.load_file(path, ValueError, 'a live settings table') or []
    for d in decls:
        d['name'] = tuning_name(d['key'])
    return decls


def _description(d: Dict) -> str:
    # dynamic_reconfigure refuses quotes in descriptions; the unit goes in brackets
    text = d['doc'] + (f" [{d['unit']}]" if d.get('unit') else '')
    return text.replace('"', '`').replace("'", '`')


def add_to_generator(gen, decls: List[Dict]) -> None:
    """One parameter of dynamic_reconfigure's ParameterGenerator `gen` per declaration, in a group per section
    (the key's first part). Names must be unique (two keys that differ only by '/' against '_' would clash)."""
    names = [d['name'] for d in decls]
    clashes = sorted({n for n in names if names.count(n) > 1})
    if clashes:
        raise ValueError(f"live settings with the same dynamic_reconfigure name: {', '.join(clashes)}")
    groups = {}
    for d in decls:
        section = d['key'].replace('.', '/').split('/')[0] if ('/' in d['key'] or '.' in d['key']) else 'general'
        if section not in groups:
            groups[section] = gen.add_group(section)
        edit = ''
        if d.get('choices'):
            edit = gen.enum([gen.const(f"{d['name']}_{c}", 'str', c, f'{c}') for c in d['choices']],
                            _description(d))
        kwargs = {}
        if d.get('min') is not None:
            kwargs['min'] = d['min']
        if d.get('max') is not None:
            kwargs['max'] = d['max']
        # level 0: the node reads every change itself (dynamic_reconfigure's levels would be a second declaration)
        groups[section].add(d['name'], d['type'], 0, _description(d), d['default'], edit_method=edit, **kwargs)


def changes(decls: List[Dict], config: Dict, current: Dict) -> Dict[str, object]:
    """{key: value} of the live settings whose value in the dynamic_reconfigure `config` (name -> value) differs
    from the nested settings `current`."""
    out = {}
    for d in decls:
        if d['name'] in config and config[d['name']] != gs.get(current, d['key']):
            out[d['key']] = config[d['name']]
    return out


def config_of(decls: List[Dict], current: Dict) -> Dict[str, object]:
    """name -> value of the live settings in the nested settings `current` (what a node answers with)."""
    return {d['name']: gs.get(current, d['key']) for d in decls}
