"""Shared test set-up: keep DDS on this machine; one BLAS thread (the matrices are tiny, and on a
loaded 2-core machine threaded BLAS made the section tables 50x slower)."""
import os

import pytest

os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

# Test fixtures such as toy_model.py live here; node processes the graph tests start import them
# by module name, so they inherit this folder on their path.
_HERE = os.path.dirname(os.path.abspath(__file__))
os.environ['PYTHONPATH'] = os.pathsep.join(
    p for p in (_HERE, os.environ.get('PYTHONPATH', '')) if p)


@pytest.fixture
def ctx():
    """A private rclpy Context on a DDS domain of its own (node tests run in-process)."""
    import rclpy
    from rclpy.context import Context

    from wavefoil_twin.ros.graph.domain import domain_lock
    with domain_lock() as domain:
        context = Context()
        rclpy.init(context=context, domain_id=domain)
        yield context
        rclpy.try_shutdown(context=context)


@pytest.fixture(scope='module')
def steppers():
    """FLEUR's steppers as the graph's nodes build them."""
    from wavefoil_twin.ros.nodes.params import load_model
    return load_model('config/fleur.yaml', [])


@pytest.fixture(scope='session')
def node_forker():
    """This worker's server that forks graph nodes from a clean interpreter (node_forker.py)."""
    from node_forker import NodeForker
    forker = NodeForker()
    yield forker
    forker.close()


@pytest.fixture(scope='module')
def forked_nodes(node_forker):
    """Processes-layout graphs of this module start their nodes as the console script does,
    forked after the imports (node_forker.py), instead of as fresh interpreters."""
    from wavefoil_twin.ros.graph import multiprocess
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(multiprocess, 'start_node', node_forker.start_node)
        yield
