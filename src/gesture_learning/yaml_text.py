"""The one YAML loader of the package's Python readers: PyYAML's safe loader, read as the C++ readers (yaml-cpp)
read the same files, so that both languages accept and refuse the same files (test_cross_language_readers):
- numbers as YAML 1.2 writes them: PyYAML follows YAML 1.1, where `1e308` and `1.0e9` (no exponent sign) are
  strings, which yaml-cpp, numpy and people read as numbers;
- a key twice in one mapping is an error: PyYAML keeps the last value and yaml-cpp the first, so a file with a
  duplicated key meant two different models in the two languages;
- integers as YAML 1.2 writes them (PyYAML reads `1:30` as 90 and `1_000` as 1000, yaml-cpp as text);
- a plain value over several lines is an error (the two parsers fold it differently inside [...] and {...});
- anchors and aliases are errors (yaml-cpp shares an aliased node, so a few lines can make a cycle).
The C++ side is common/yaml_file.cpp."""
import re

import yaml

# YAML 1.2 core schema floats (and YAML 1.1's .inf / .nan spellings, which both languages take)
_FLOAT = re.compile(r'''^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?
                       |[-+]?\.(?:inf|Inf|INF)
                       |\.(?:nan|NaN|NAN))$''', re.X)


_INT = re.compile(r'^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$')  # YAML 1.2: no 1:30 (base 60), no 1_000


class Loader(yaml.SafeLoader):
    """yaml.SafeLoader with YAML 1.2 numbers, and duplicate keys and plain values over several lines refused."""

    def compose_node(self, parent, index):
        # anchors and aliases are refused, as by the C++ readers (yaml-cpp shares aliased nodes: cycles, blow-ups)
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent) or getattr(event, 'anchor', None) is not None:
            raise yaml.composer.ComposerError(None, None, 'anchors and aliases are not supported: write the value '
                                              'out', event.start_mark)
        return super().compose_node(parent, index)

    def construct_scalar(self, node):
        # yaml-cpp and PyYAML fold a plain value over lines differently inside [...] and {...}: refused in both
        if isinstance(node, yaml.ScalarNode) and node.style is None and node.start_mark.line != node.end_mark.line:
            raise yaml.constructor.ConstructorError(None, None, 'a plain value spread over lines: quote it',
                                                    node.start_mark)
        return super().construct_scalar(node)

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=True)
                try:
                    duplicate = key in seen
                    seen.add(key)
                except TypeError:  # an unhashable key: the base class reports it
                    continue
                if duplicate:
                    raise yaml.constructor.ConstructorError(
                        'while constructing a mapping', node.start_mark, f'found the key {key!r} twice',
                        key_node.start_mark)
        return super().construct_mapping(node, deep)


def _construct_int(loader, node):
    """YAML 1.2 integers: 090 is ninety (PyYAML's 1.1 rule read it as octal and raised ValueError), 0o17 octal."""
    text = loader.construct_scalar(node)
    sign = -1 if text.startswith('-') else 1
    digits = text.lstrip('+-')
    if digits.startswith('0o'):
        return sign * int(digits[2:], 8)
    if digits.startswith('0x'):
        return sign * int(digits[2:], 16)
    return sign * int(digits, 10)


Loader.add_constructor('tag:yaml.org,2002:int', _construct_int)
# The int and float rules replaced by YAML 1.2's (first characters as PyYAML lists them); bool, null as before.
_NUMBERS = ('tag:yaml.org,2002:float', 'tag:yaml.org,2002:int')
Loader.yaml_implicit_resolvers = {
    ch: [(tag, regexp) for tag, regexp in resolvers if tag not in _NUMBERS]
    for ch, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
Loader.add_implicit_resolver('tag:yaml.org,2002:int', _INT, list('-+0123456789'))
Loader.add_implicit_resolver('tag:yaml.org,2002:float', _FLOAT, list('-+0123456789.'))


def load(text):
    """The document in `text` (str or bytes); yaml.YAMLError as PyYAML raises it, RecursionError when too deep."""
    return yaml.load(text, Loader=Loader)  # noqa: S506 - Loader is a SafeLoader subclass


class Dumper(yaml.SafeDumper):
    """yaml.SafeDumper that writes a value shared by two fields twice instead of as an anchor and an alias, which
    the readers refuse."""

    def ignore_aliases(self, data):
        return True


def dump(data, **kwargs):
    """yaml.safe_dump(data, **kwargs) without anchors and aliases."""
    return yaml.dump(data, Dumper=Dumper, **kwargs)


class RosparamLoader(Loader):
    """Loader with the numbers typed as rospy types them (PyYAML's YAML 1.1 resolvers: `1e-6` is text), for the
    files launch files load with <rosparam>: a Python reader of such a file then sees the values the node receives.
    Duplicate keys, aliases and plain values over several lines are still refused."""


RosparamLoader.yaml_implicit_resolvers = {ch: list(rs) for ch, rs in yaml.SafeLoader.yaml_implicit_resolvers.items()}
RosparamLoader.add_constructor('tag:yaml.org,2002:int', yaml.SafeLoader.construct_yaml_int)


def load_as_rosparam(text):
    """The document in `text` typed as rosparam types it (see RosparamLoader)."""
    return yaml.load(text, Loader=RosparamLoader)  # noqa: S506 - a SafeLoader subclass


def load_file(path, error, what, rosparam=False):
    """The document of the file at `path` (load, or load_as_rosparam); every problem reading it (unreadable, not
    UTF-8, not YAML, nested too deeply) raised as `error` (an exception type) naming the file; `what` says what
    the file should have been ('a model file')."""
    try:
        with open(path, 'rb') as f:
            text = f.read().decode('utf-8')
        return load_as_rosparam(text) if rosparam else load(text)
    except OSError as e:
        raise error(f'{path}: cannot read ({e.strerror})') from None
    except UnicodeDecodeError as e:
        raise error(f'{path}: not UTF-8 text (byte {e.start})') from None
    except yaml.YAMLError as e:
        raise error(f'{path}: not valid YAML ({e})') from None
    except RecursionError:   # PyYAML composes nested nodes by recursion
        raise error(f'{path}: nested too deeply to be {what}') from None
