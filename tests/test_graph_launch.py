"""The launch file (runnable only on a full ROS install) is valid Python naming every node."""
import ast
from pathlib import Path

from wavefoil_twin.ros.nodes.factory import executable
from wavefoil_twin.ros.topic_docs import doc_steppers
from wavefoil_twin.ros.topics import node_name

LAUNCH = Path(__file__).resolve().parents[1] / 'launch' / 'twin_launch.py'


def test_launch_file_compiles_and_starts_every_node():
    source = LAUNCH.read_text()
    compile(source, str(LAUNCH), 'exec')
    calls = [n for n in ast.walk(ast.parse(source)) if isinstance(n, ast.Call)
             and getattr(n.func, 'id', '') == 'node']
    started = {(c.args[0].value, c.args[1].value) for c in calls}
    expected = {(executable(s.name)[0], node_name(s.name)) for s in doc_steppers()}
    assert expected | {('recorder', 'recorder'), ('sim_clock', 'sim_clock'),
                       ('navigation', 'navigation')} == started


def test_every_console_script_node_has_main():
    import importlib
    import re
    setup = (LAUNCH.parents[1] / 'setup.py').read_text()
    names = re.search(r"NODES = \[([^\]]*)\]", setup).group(1)
    for name in re.findall(r"'(\w+)'", names):
        assert callable(importlib.import_module(f'wavefoil_twin.ros.nodes.{name}').main), name
