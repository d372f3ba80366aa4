#!/usr/bin/env python3
"""Example autopilot on wavefoil_twin.autopilot: switch to energy recovery once fast enough.

The first step at which the surge speed exceeds `speed_threshold_m_s` it commands
`target_mode` (default 'recovery') on control/mode; with --wait-for the command applies from the
next step, so the run is reproducible. Start the graph, then this with the domain it printed:

    wavefoil-twin graph config/fleur.yaml --wait-for example_autopilot &
    #   graph starting on ROS domain 17, namespace /: join with ROS_DOMAIN_ID=17 ...
    ROS_DOMAIN_ID=17 python scripts/example_autopilot.py --ros-args -p speed_threshold_m_s:=0.1
"""
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult

from wavefoil_twin.autopilot import Autopilot, TwinState, run_autopilot
from wavefoil_twin.core.control import MODES


class ExampleAutopilot(Autopilot):
    """Publishes one mode command when the speed threshold is crossed."""

    def __init__(self, **kwargs):
        super().__init__('example_autopilot', **kwargs)
        self.add_on_set_parameters_callback(self._check)
        self.declare_parameter('speed_threshold_m_s', 0.1, ParameterDescriptor(
            description='surge speed above which to switch [m/s]',
            floating_point_range=[FloatingPointRange(from_value=0.0, to_value=10.0)]))
        self.declare_parameter('target_mode', 'recovery', ParameterDescriptor(
            description=f'mode to command, one of {MODES}'))
        self.threshold = self.get_parameter('speed_threshold_m_s').value
        self.target = self.get_parameter('target_mode').value
        self.switched_at_s: float | None = None

    def _check(self, params):
        bad = [p.value for p in params if p.name == 'target_mode' and p.value not in MODES]
        return SetParametersResult(successful=not bad, reason=f'unknown mode {bad}')

    def on_state(self, state: TwinState) -> None:
        if self.switched_at_s is None and state.surge_speed_m_s > self.threshold:
            self.set_mode(self.target)
            self.switched_at_s = state.t_s
            self.get_logger().info(f'speed {state.surge_speed_m_s:.3f} m/s > {self.threshold} '
                                   f'm/s at t={state.t_s:.2f} s: mode -> {self.target}')


def main(args=None) -> int:
    return run_autopilot(ExampleAutopilot, args=args)


if __name__ == '__main__':
    raise SystemExit(main())
