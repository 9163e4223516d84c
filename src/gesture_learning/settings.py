"""Settings declared once per group, the Python half of include/gesture_learning/common/settings.h.

A group (the learner node's, the experiment's, the detector evolution's) is one list of `Setting`s: dotted key,
type, default, unit, range, meaning. The defaults live only there. Every reader goes through the group: the
config/*.yaml readers, the nodes' ROS parameter readers, the tools' `--set SECTION.KEY=VALUE` overrides and the
settings tables in docs/ (`table`; test_settings_py keeps them in step). So a misspelt key, a value of the wrong
type (a bool for an int or a number, text for a number) or out of its range is refused, with the file or parameter
namespace and the key named, the same way by every reader.

A table rather than dataclasses: the groups are nested (learner.bayes.hazard), the readers hand the settings on as
the nested mappings the rest of the code already takes (learner parameters as keyword arguments, the evolution
settings written into models), and one flat list of keys is what the docs table and the error messages need.
"""
import copy
import dataclasses
import math
from typing import Any, Dict, Iterable, Optional, Sequence, Tuple


from gesture_learning import yaml_text

# Types: what a value must be. 'int' takes an integral float too (YAML `3.0`), never a bool; 'float' takes an int,
# never a bool or text; 'float_or_null' is 'float' or absent-meaning null (~).
TYPES = ('bool', 'int', 'float', 'float_or_null', 'text', 'texts', 'ints', 'point', 'mapping')
TYPE_NAMES = {'bool': 'bool', 'int': 'int', 'float': 'double', 'float_or_null': 'double or ~', 'text': 'text',
              'texts': 'list of text', 'ints': 'list of int', 'point': '[x, y, z]', 'mapping': 'map'}


class SettingsError(ValueError):
    """A setting that cannot be read: the message names the source (file or parameter namespace) and the key."""


@dataclasses.dataclass(frozen=True)
class Range:
    """An interval of numbers, each end closed, open or absent (None)."""
    lo: Optional[float] = None
    hi: Optional[float] = None
    lo_open: bool = False
    hi_open: bool = False

    def contains(self, v) -> bool:
        return ((self.lo is None or (v > self.lo if self.lo_open else v >= self.lo)) and
                (self.hi is None or (v < self.hi if self.hi_open else v <= self.hi)))

    def text(self) -> str:
        if self.lo is None and self.hi is None:
            return 'any'
        if self.hi is None:
            return f"{'>' if self.lo_open else '>='} {_number(self.lo)}"
        if self.lo is None:
            return f"{'<' if self.hi_open else '<='} {_number(self.hi)}"
        return (f"{'(' if self.lo_open else '['}{_number(self.lo)}, {_number(self.hi)}"
                f"{')' if self.hi_open else ']'}")


def _number(v) -> str:
    """Short (1e6 as 1e+06) unless that rounds: 2^32 as 4294967296, not 4.29497e+09, which is another bound."""
    short = f'{v:g}'
    return short if float(short) == v or not float(v).is_integer() else str(int(v))


ANY = Range()


def closed(lo, hi):
    return Range(lo, hi)


def open_closed(lo, hi):
    return Range(lo, hi, lo_open=True)


def closed_open(lo, hi):
    return Range(lo, hi, hi_open=True)


@dataclasses.dataclass(frozen=True)
class Setting:
    key: str                  # dotted path in the file / under the node's namespace: 'learner.bayes.hazard'
    type: str                 # one of TYPES
    default: Any
    unit: str = ''
    range: Range = ANY        # numbers (and each item of 'ints' / 'point')
    doc: str = ''
    choices: Tuple[str, ...] = ()   # text: the allowed values (() = any non-empty text)
    live: bool = False        # the node applies a change while it runs (dynamic_reconfigure: gesture_learning.tuning)


def _show(value) -> str:
    if value is None:
        return '~'
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return f'{value:g}'
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(_show(v) for v in value) + ']'
    if isinstance(value, dict):
        return '{' + ', '.join(f'{k}: {_show(v)}' for k, v in value.items()) + '}'
    return str(value)


def _describe(value) -> str:
    if isinstance(value, bool):
        return f'bool {_show(value)}'
    if isinstance(value, str):
        return f'text {value!r}'
    if isinstance(value, (int, float)):
        return f'{type(value).__name__} {value!r}'
    return f'{type(value).__name__} {value!r}'


def check(setting: Setting, value, source: str):
    """`value` converted to the setting's type, or SettingsError naming `source` and the key."""
    def fail(what):
        raise SettingsError(f"{source}: field '{setting.key}' {what}, got {_describe(value)}")

    def number(v, integer, where=''):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            fail(f"{where}must be {'an integer' if integer else 'a number'}")
        if integer:
            if isinstance(v, float) and not v.is_integer():
                fail(f'{where}must be an integer')
            v = int(v)
        else:
            v = float(v)
            if not math.isfinite(v):
                fail(f'{where}must be a finite number')
        if not setting.range.contains(v):
            fail(f'{where}must be in {setting.range.text()}')
        return v

    t = setting.type
    if t == 'bool':
        if not isinstance(value, bool):
            fail('must be true or false')
        return value
    if t == 'int':
        return number(value, True)
    if t == 'float':
        return number(value, False)
    if t == 'float_or_null':
        return None if value is None else number(value, False)
    if t == 'text':
        if not isinstance(value, str) or not value:
            fail('must be a non-empty text')
        if setting.choices and value not in setting.choices:
            fail(f"must be one of {', '.join(setting.choices)}")
        return value
    if t == 'texts':
        if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
            fail('must be a list of names')
        return list(value)
    if t in ('ints', 'point'):
        if not isinstance(value, list) or (t == 'point' and len(value) != 3):
            fail('must be [x, y, z] (3 numbers)' if t == 'point' else 'must be a list of integers')
        return [number(v, t == 'ints', f'[{i}] ') for i, v in enumerate(value)]
    if t == 'mapping':
        if not isinstance(value, dict):
            fail('must be a mapping')
        return copy.deepcopy(value)
    raise AssertionError(t)


class Group:
    """One settings group: its declarations, in the order of the docs table."""

    def __init__(self, name: str, settings: Sequence[Setting]):
        self.name = name
        self.settings = list(settings)
        self.by_key = {s.key: s for s in self.settings}
        assert len(self.by_key) == len(self.settings), 'a key declared twice'
        # the sections: every proper prefix of a key ('learner', 'learner.bayes')
        self.sections = {'.'.join(s.key.split('.')[:i]) for s in self.settings for i in range(1, s.key.count('.') + 1)}

    def default(self, key: str):
        """The declared default of `key` (a copy): what a constructor or a node falls back on, so that no other
        place writes the value again."""
        return copy.deepcopy(self.by_key[key].default)

    def defaults(self) -> Dict:
        """The nested mapping of every default."""
        out: Dict = {}
        for s in self.settings:
            _put(out, s.key, copy.deepcopy(s.default))
        return out

    def read(self, given, source: str, base: Optional[Dict] = None, ignore: Iterable[str] = ()) -> Dict:
        """`given` (a nested mapping as a file or the parameter server holds it) over `base` (default: the
        defaults): every value checked; SettingsError names `source` and the key for an unknown key, a wrong
        type or a value out of range. Top-level keys in `ignore` are the launch file's wiring of one node, read by
        that node itself."""
        out = copy.deepcopy(base) if base is not None else self.defaults()
        if given is None:
            return out
        if not isinstance(given, dict):
            raise SettingsError(f'{source}: the file must be a mapping, got {_describe(given)}')
        ignore = set(ignore)
        self._walk(given, '', source, out, ignore)
        return out

    def _walk(self, node: Dict, where: str, source: str, out: Dict, ignore):
        for k, v in node.items():
            key = f'{where}{k}'
            if not where and k in ignore:
                continue
            if key in self.by_key:
                _put(out, key, check(self.by_key[key], v, source))
            elif key in self.sections:
                if not isinstance(v, dict):
                    raise SettingsError(f"{source}: field '{key}' must be a mapping (a section), got {_describe(v)}")
                self._walk(v, key + '.', source, out, ignore)
            else:
                near = sorted(s for s in self.by_key if s.startswith(where)) or sorted(self.by_key)
                raise SettingsError(f"{source}: unknown field '{key}' (known here: {', '.join(near)})")

    def table(self) -> str:
        """The markdown table of docs/ (between <!-- settings:NAME --> and <!-- /settings:NAME -->)."""
        rows = ['| key | type | default | unit | range | meaning |', '|---|---|---|---|---|---|']
        for s in self.settings:
            rng = s.range.text() if s.type in ('int', 'float', 'float_or_null', 'ints', 'point') else ''
            if s.choices:
                rng = ' \\| '.join(s.choices)
            rows.append(f'| `{s.key}` | {TYPE_NAMES[s.type]} | `{_show(s.default)}` | {s.unit} | {rng} | '
                        f'{s.doc.replace("|", chr(92) + "|")}{" (live)" if s.live else ""} |')
        return '\n'.join(rows) + '\n'


def put(tree: Dict, key: str, value):
    """Sets the dotted `key` in the nested mapping `tree`."""
    _put(tree, key, value)


def _put(tree: Dict, key: str, value):
    parts = key.split('.')
    for p in parts[:-1]:
        tree = tree.setdefault(p, {})
    tree[parts[-1]] = value


def get(tree: Dict, key: str):
    for p in key.split('.'):
        tree = tree[p]
    return tree


def load_yaml(path: str, rosparam: bool = False):
    """The document of a settings file, or SettingsError naming the file.

    rosparam=True for the files launch files load with <rosparam>: rospy types their values with PyYAML's YAML 1.1
    rules (`1e-6` is text there, as in the C++ settings reader), so this reader types them the same way
    (yaml_text.RosparamLoader) and a value the node would refuse as text is refused here too."""
    return yaml_text.load_file(path, SettingsError, 'a settings file', rosparam)
