"""Mode controller node: the control stepper plus the autopilot command topics.

/control/mode (std_msgs/String), /control/speed_setpoint, /control/pto_damping and
/control/rudder_angle (std_msgs/Float64) call the stepper's command() just before the step
they apply from (LockstepNode.take_command: the next step, or with --wait-for the step after
the outside nodes' next ack); an invalid command is rejected with the reason logged and the
previous command stays in force. When a helm runs (the controller follows it), the helm
node takes /control/rudder_angle instead.
"""
from std_msgs.msg import Float64, String

from wavefoil_twin.core.control import validate_command
from wavefoil_twin.core.signals import HELM
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros import qos
from wavefoil_twin.ros.nodes.lockstep import LockstepNode
from wavefoil_twin.ros.nodes.runner import run_node
from wavefoil_twin.ros.topics import (
    MODE_TOPIC,
    PTO_DAMPING_TOPIC,
    RUDDER_TOPIC,
    SPEED_SETPOINT_TOPIC,
)

STEPPER = 'control'


class ModeControllerNode(LockstepNode):
    """Lockstep node of the 'control' stepper that takes commands between steps."""

    takes_commands = True

    def __init__(self, **kwargs):
        super().__init__(STEPPER, **kwargs)
        self.accepted: list[tuple[str, object]] = []
        self.rejected: list[tuple[str, object, str]] = []
        self.create_subscription(String, MODE_TOPIC,
                                 lambda m: self._command('mode', m.data), qos.COMMAND)
        self.create_subscription(Float64, SPEED_SETPOINT_TOPIC,
                                 lambda m: self._command('speed_setpoint_m_s', m.data),
                                 qos.COMMAND)
        self.create_subscription(Float64, PTO_DAMPING_TOPIC,
                                 lambda m: self._command('pto_damping_n_s_m', m.data),
                                 qos.COMMAND)
        if HELM.rudder_angle_rad not in self.stepper.input_signals:     # no helm runs
            self.create_subscription(Float64, RUDDER_TOPIC,
                                     lambda m: self._command('rudder_angle_rad', m.data),
                                     qos.COMMAND)

    def _command(self, key: str, value) -> None:
        """Check a command now (a rejection is logged at once, the previous command stays in
        force); apply it from the step the lockstep rule gives (LockstepNode.take_command)."""
        try:
            validate_command(**{key: value})
        except (TwinConfigError, TypeError, ValueError) as exc:
            self.rejected.append((key, value, str(exc)))
            self.get_logger().warning(f'rejected {key}={value!r}: {exc}; previous command kept')
            return
        self.accepted.append((key, value))
        step = self.take_command(lambda _: self.stepper.command(**{key: value}))
        t_s = (step - 1) * self.core.dt_s
        self.get_logger().info(f'{key}={value!r} from step {step} (t={t_s:.3f} s)')

    def status(self) -> dict:
        return {**super().status(), 'accepted': self.accepted,
                'rejected': [list(r) for r in self.rejected]}


def main(args=None) -> int:
    return run_node(ModeControllerNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
