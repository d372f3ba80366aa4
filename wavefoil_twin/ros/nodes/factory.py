"""Which node class and executable run a stepper (one table for both layouts)."""
from __future__ import annotations

from wavefoil_twin.ros.topics import node_name


def executable(stepper_name: str) -> tuple[str, dict]:
    """(module under wavefoil_twin.ros.nodes, node-specific parameters) for a stepper."""
    if stepper_name == 'wave':
        return 'wave_source', {}
    if stepper_name == 'hull':
        return 'hull_dynamics', {}
    if stepper_name == 'control':
        return 'mode_controller', {}
    if stepper_name == 'helm':
        return 'helm', {}
    kind, _, ident = stepper_name.partition('.')
    if kind == 'foil' and ident:
        return 'foil', {'foil_id': ident}
    if kind == 'pto' and ident:
        return 'pto_generator', {'pto_id': ident}
    return 'lockstep_main', {'stepper': stepper_name}


def make_node(stepper_name: str, **kwargs):
    """The node object for a stepper (in-process layout); kwargs go to the Node constructor."""
    module, extra = executable(stepper_name)
    name = node_name(stepper_name)
    if module == 'foil':
        from wavefoil_twin.ros.nodes.foil import FoilNode
        return FoilNode(extra['foil_id'], node_name=name, **kwargs)
    if module == 'pto_generator':
        from wavefoil_twin.ros.nodes.pto_generator import PtoNode
        return PtoNode(extra['pto_id'], node_name=name, **kwargs)
    if module == 'mode_controller':
        from wavefoil_twin.ros.nodes.mode_controller import ModeControllerNode
        return ModeControllerNode(**kwargs)
    if module == 'helm':
        from wavefoil_twin.ros.nodes.helm import HelmNode
        return HelmNode(**kwargs)
    from wavefoil_twin.ros.nodes.lockstep import LockstepNode
    return LockstepNode(stepper_name, name, **kwargs)
