"""The running graph and msg_docs/topics.md agree: topics, types, publishers, subscribers."""
import re
import threading
import time

import pytest
import rclpy
from rclpy.context import Context

from wavefoil_twin.ros.graph.domain import domain_lock
from wavefoil_twin.ros.graph.launcher import run_graph
from wavefoil_twin.ros.topic_docs import DOC_CONFIG, DOC_PATH

# processes-layout graphs start their nodes as the console script does (node_forker.py)
pytestmark = pytest.mark.usefixtures('forked_nodes')

INFRASTRUCTURE = {'/rosout', '/parameter_events'}


def documented() -> dict:
    """{topic: (type, n publishers, n subscribers)} from the summary table of the doc."""
    rows = {}
    text = DOC_PATH.read_text()
    for line in text[:text.index('## JointState indices')].splitlines():
        m = re.match(r'\| (/\S+) \| (\S+) \| \S+ \| ([^|]+) \| ([^|]+) \|$', line)
        if m:
            pub = m.group(3).strip()
            subs = [s for s in m.group(4).strip().split(', ') if s != '-']
            rows[m.group(1)] = (m.group(2), 0 if pub == '(external)' else 1, len(subs))
    return rows


def live(probe) -> dict:
    out = {}
    for name, types in probe.get_topic_names_and_types():
        if name not in INFRASTRUCTURE:
            out[name] = (types[0], probe.count_publishers(name), probe.count_subscribers(name))
    return out


@pytest.mark.parametrize('layout', ['processes'])
def test_live_graph_matches_msg_docs(layout, tmp_path):
    expected = documented()
    assert len(expected) > 25
    stop = threading.Event()
    result = {}
    with domain_lock() as domain:
        thread = threading.Thread(target=lambda: result.update(run_graph(
            DOC_CONFIG, layout=layout, mode='realtime', duration_s=600.0, dt_s=0.01,
            bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run', domain_id=domain,
            max_wall_s=90, stop=stop)), daemon=True)
        thread.start()
        context = Context()
        rclpy.init(context=context, domain_id=domain)
        probe = rclpy.create_node('doc_probe', context=context)
        try:
            deadline = time.monotonic() + 60
            seen = {}
            while time.monotonic() < deadline and seen != expected:
                time.sleep(0.5)
                seen = live(probe)
        finally:
            probe.destroy_node()
            rclpy.try_shutdown(context=context)
            stop.set()
            thread.join(60)
    assert not thread.is_alive()
    problems = [f'{t}: doc {expected.get(t)} live {seen.get(t)}'
                for t in sorted(set(expected) | set(seen)) if expected.get(t) != seen.get(t)]
    assert not problems, '\n'.join(problems)
    assert result['error'] == 'stopped by the caller'
