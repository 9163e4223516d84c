"""Every command-line tool of the package answers -h / --help with its usage on stdout and exit status 0, and does
nothing else (no bench run, no file written, no "unknown argument"): the C++ tools through common/cli.h, the Python
tools through argparse."""
import os
import subprocess

import pytest

from package_tools import built_tool

TOOLS = ['check_files', 'classify_dataset', 'dataset_info', 'dtw_baseline', 'export_primitive', 'extract_dataset',
         'perception_bench', 'perception_video', 'recognition_bench', 'render_views', 'settings_declarations',
         'sim_bench', 'sim_workspace', 'synthetic_dataset', 'train_subject_detector', 'check_dataset',
         'emulate_learning', 'evaluate_dataset', 'evolve_detectors', 'export_detector_frames', 'generate_nao_urdf',
         'make_digits_dataset', 'record_bag', 'sweep', 'train_nao_detector']


@pytest.mark.parametrize('tool', TOOLS)
@pytest.mark.parametrize('flag', ['--help', '-h'])
def test_help_prints_usage_and_exits_0(tool, flag, tmp_path):
    r = subprocess.run([built_tool(tool), flag], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 0, f'{tool} {flag}: exit {r.returncode}: {r.stderr[-400:]}'
    assert r.stdout.lower().startswith('usage:'), f'{tool} {flag} printed: {r.stdout[:200]!r}'
    assert os.listdir(tmp_path) == [], f'{tool} {flag} wrote {os.listdir(tmp_path)}'


def test_every_installed_tool_is_listed():
    """A new tool must answer --help too: the cmake targets and Python scripts installed as tools are all listed."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import re
    cpp = set()
    for name in os.listdir(os.path.join(root, 'cmake')):
        with open(os.path.join(root, 'cmake', name)) as f:
            cpp |= set(re.findall(r'^add_executable\((\w+) src/tools/', f.read(), re.M))
    nodes = {'learner_node', 'demonstrator_node', 'experiment_monitor', 'perform_gestures', 'playback_monitor'}
    scripts = {n for n in os.listdir(os.path.join(root, 'scripts'))
               if os.path.isfile(os.path.join(root, 'scripts', n)) and n not in nodes}
    assert cpp and scripts
    assert (cpp | scripts) - set(TOOLS) == set(), f'tools without a --help test: {sorted((cpp | scripts) - set(TOOLS))}'
