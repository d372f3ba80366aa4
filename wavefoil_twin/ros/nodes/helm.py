"""Helm node: the helm stepper (core/helm.py) plus its command topics.

control/heading (std_msgs/Float64, ENU yaw [rad]), control/rudder_angle (std_msgs/Float64 [rad],
an override of the helm's steering), control/goal (geometry_msgs/PointStamped in ``odom``: the
point's x east, y north [m]), control/goal/fix (sensor_msgs/NavSatFix: the same goal as WGS-84
latitude/longitude) and control/station_keeping (std_msgs/String: 'circle', 'hold' or 'auto')
call the stepper's command(); an invalid command is rejected with the reason logged and the
previous one stays in force. Commands take effect from the next macro step; the stepper's
watchdog (control.command_timeout_s) returns to the plan when they stop coming.
"""
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import NavSatFix
from std_msgs.msg import Float64, String

from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros import qos
from wavefoil_twin.ros.nodes.lockstep import LockstepNode
from wavefoil_twin.ros.nodes.runner import run_node
from wavefoil_twin.ros.topics import (
    GOAL_FIX_TOPIC,
    GOAL_TOPIC,
    HEADING_TOPIC,
    RUDDER_TOPIC,
    STATION_KEEPING_TOPIC,
)

STEPPER = 'helm'
GOAL_FRAMES = ('', 'odom')        # a goal point is in odom (an empty frame_id is taken as odom)


class HelmNode(LockstepNode):
    """Lockstep node of the 'helm' stepper that takes steering commands between steps."""

    def __init__(self, **kwargs):
        super().__init__(STEPPER, **kwargs)
        self.accepted: list[tuple[str, object]] = []
        self.rejected: list[tuple[str, object, str]] = []
        subscribe = [
            (Float64, HEADING_TOPIC, lambda m: self._command('heading_rad', m.data)),
            (Float64, RUDDER_TOPIC, lambda m: self._command('rudder_angle_rad', m.data)),
            (PointStamped, GOAL_TOPIC, self._goal),
            (NavSatFix, GOAL_FIX_TOPIC, lambda m: self._command(
                'goal_fix_deg', (m.latitude, m.longitude))),
            (String, STATION_KEEPING_TOPIC, lambda m: self._command('station_method', m.data)),
        ]
        for kind, topic, callback in subscribe:
            self.create_subscription(kind, topic, callback, qos.COMMAND)

    def _goal(self, msg: PointStamped) -> None:
        frame = msg.header.frame_id
        if frame not in GOAL_FRAMES:
            self._reject('goal_m', frame, f"goal frame_id must be 'odom' (or empty), got "
                         f'{frame!r}')
            return
        self._command('goal_m', (msg.point.x, msg.point.y))

    def _command(self, key: str, value) -> None:
        try:
            self.stepper.command(**{key: value})
        except (TwinConfigError, TypeError, ValueError) as exc:
            self._reject(key, value, str(exc))
            return
        self.accepted.append((key, value))
        t_s = max(self.core.n, 0) * self.core.dt_s
        self.get_logger().info(f'{key}={value!r} from step {self.core.n + 1} (t={t_s:.3f} s)')

    def _reject(self, key: str, value, reason: str) -> None:
        self.rejected.append((key, value, reason))
        self.get_logger().warning(f'rejected {key}={value!r}: {reason}; previous command kept')

    def status(self) -> dict:
        return {**super().status(), 'accepted': [list(a) for a in self.accepted],
                'rejected': [list(r) for r in self.rejected],
                'leg_log': [list(e) for e in getattr(self.stepper, 'leg_log', [])],
                'station_log': [list(e) for e in getattr(self.stepper, 'station_log', [])]}


def main(args=None) -> int:
    return run_node(HelmNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
