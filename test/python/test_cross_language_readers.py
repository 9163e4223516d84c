"""The C++ and Python readers accept and refuse the same files: seeded mutations of the fixtures (a matrix, a
sequence, a detector bank, a classifier of every kind) are read by both — the C++ side through the built check_files tool, in one
process per kind — and every file one side loads and the other refuses is a failure, shown with both verdicts."""
import os
import pathlib
import random
import subprocess

import pytest

from gesture_learning import baselines, classifier, datasets
from gesture_learning.evolution import bank
from package_tools import built_tool

ROOT = pathlib.Path(__file__).resolve().parents[2]
TINY = ROOT / 'test' / 'data' / 'recognition' / 'tiny_dataset'
COUNT = int(300 * float(os.environ.get('GL_FUZZ_SCALE') or 1))  # per kind: about 2 s in all at scale 1

# Tokens that reach both parsers' corner cases (the C++ fuzzer, test/cpp/test_fuzz_readers.cpp, uses the same kind).
TOKENS = ['[', ']', '{', '}', '- ', ': ', ',', '\n', '\n  ', '#', "'", '"', '~', 'null', '[]', '{}', '-1', '0', '1',
          '2', '1e308', '.nan', '.inf', '-.inf', '65536', '2147483647', '4294967297', '0.5', 'true', 'abc', '\t']


def mutate(text, rng):
    s = text
    for _ in range(rng.randint(1, 4)):
        at = rng.randrange(len(s) + 1)
        op = rng.randrange(5)
        if op == 0 and s:
            at = min(at, len(s) - 1)
            s = s[:at] + rng.choice('[]{}:,-#\'"!&*|>\n 0123456789.e') + s[at + 1:]
        elif op == 1:
            s = s[:at] + rng.choice(TOKENS) + s[at:]
        elif op == 2:
            s = s[:at] + s[at + rng.randint(1, 16):]
        elif op == 3:
            s = s[:at] + s[at:at + rng.randint(1, 64)] + s[at:]
        else:
            digits = [i for i in range(at, len(s)) if s[i].isdigit()][:1]
            if digits:
                d = digits[0]
                e = d
                while e < len(s) and (s[e].isdigit() or s[e] in '.e-'):
                    e += 1
                s = s[:d] + rng.choice(['-1', '0', '1e308', '.nan', '65536', '2147483647', '0.5']) + s[e:]
    return s


def _python_verdict(read, path, errors):
    try:
        read(str(path))
        return 'OK'
    except errors as e:
        return f'ERROR {e}'


KINDS = {
    # kind: (fixture, Python reader, the Python reader's own errors)
    'matrix': (TINY / 'hit_000.yaml', datasets.read_matrix, (datasets.DatasetError,)),
    'sequence': (next((TINY / 'sequences').iterdir()), baselines.read_sequence, (datasets.DatasetError,)),
    'detectors': (ROOT / 'test' / 'data' / 'recognition' / 'detectors.yaml', bank.read_bank, (bank.BankError,)),
    'classifier': (ROOT / 'test' / 'data' / 'recognition' / 'classifier.yaml', classifier.read,
                   (classifier.ModelError,)),
    # every classifier kind besides rprop_mlp (the file above): read by check_files' one 'classifier' reader
    'classifier_lda': (ROOT / 'test' / 'data' / 'recognition' / 'classifier_lda.yaml', classifier.read,
                       (classifier.ModelError,)),
}
TOOL_KIND = {'classifier_lda': 'classifier'}   # check_files' KIND where it differs from the fixture's name


@pytest.mark.parametrize('kind', sorted(KINDS))
def test_cpp_and_python_accept_and_refuse_the_same_files(kind, tmp_path):
    fixture, read, errors = KINDS[kind]
    text = fixture.read_text()
    rng = random.Random(f'cross-language {kind}')  # a fixed seed per kind: the same files on every run
    paths = []
    for i in range(COUNT):
        p = tmp_path / f'{i:04d}.yaml'
        p.write_bytes(mutate(text, rng).encode('utf-8', 'surrogateescape'))
        paths.append(p)
    out = subprocess.run([built_tool('check_files'), TOOL_KIND.get(kind, kind), *map(str, paths)], capture_output=True, text=True,
                         timeout=300, errors='replace')
    assert out.returncode in (0, 1), out.stderr
    cpp = {}
    for line in out.stdout.splitlines():
        verdict, _, rest = line.partition(' ')
        name, _, message = rest.partition(': ')
        cpp[name.rstrip(':')] = verdict if verdict == 'OK' else f'ERROR {message}'
    assert len(cpp) == COUNT, out.stdout[-2000:]
    disagree = []
    for p in paths:
        py = _python_verdict(read, p, errors)
        if (py == 'OK') != (cpp[str(p)] == 'OK'):
            disagree.append(f'{p.name}: C++ {cpp[str(p)][:160]!r}, Python {py[:160]!r}')
    loaded = sum(v == 'OK' for v in cpp.values())
    assert not disagree, (f'{len(disagree)} of {COUNT} {kind} files judged differently ({loaded} loaded by C++); '
                          f'first ones:\n' + '\n'.join(disagree[:8]))
