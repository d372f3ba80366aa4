"""The topic contract: which signal travels in which field of which standard message.

ONE map for the whole graph. Each template names a relative topic, a standard message type, a QoS
constant from `wavefoil_twin.ros.qos`, the publishing stepper and the signal carried by each field.
`build_topics(steppers)` expands the templates for the steppers of a run (foil/PTO ids are taken
from the stepper names), keeps only the fields whose signal some stepper produces, and fails at
start-up if a stepper outputs a signal no topic carries. msg_docs/topics.md is rendered from here
(`python -m wavefoil_twin.ros.topics --write`); a test fails when the two disagree.

Exactness: every signal is a float64 field written and read bit for bit. Pitch travels exactly in
/hull/attitude (roll, pitch, yaw); the quaternion in /hull/pose is derived from it for viewers and
is never read back. Signals with no natural geometric home travel as "named scalars": a
sensor_msgs/JointState whose `name` lists the quantities (the signal name without the publisher's
prefix) and whose `position` holds their values (velocity and effort empty).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

from wavefoil_twin.core.control import MODES
from wavefoil_twin.core.helm import STATION_CODES, STATION_METHODS
from wavefoil_twin.core.navigation import quaternion_xyzw
from wavefoil_twin.core.signals import (
    CONTROL,
    HELM,
    HULL,
    WAVE,
    foil_signals,
    orbital_signals,
    pto_signals,
)
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros.cdr import IMU, NAV_SAT_FIX, ODOMETRY

POSE = 'geometry_msgs/msg/PoseStamped'
TWIST = 'geometry_msgs/msg/TwistStamped'
ACCEL = 'geometry_msgs/msg/AccelStamped'
WRENCH = 'geometry_msgs/msg/WrenchStamped'
POINT = 'geometry_msgs/msg/PointStamped'
VECTOR = 'geometry_msgs/msg/Vector3Stamped'
JOINTS = 'sensor_msgs/msg/JointState'
CLOCK = 'rosgraph_msgs/msg/Clock'
FLOAT = 'std_msgs/msg/Float64'
STRING = 'std_msgs/msg/String'
NAVSATFIX = 'sensor_msgs/msg/NavSatFix'

HEADER = 'std_msgs/msg/Header'

CLOCK_TOPIC = '/clock'            # absolute: a namespaced graph still runs on the global clock
ACK_TOPIC = 'control/ack'
PROGRESS_TOPIC = 'recorder/progress'
MODE_TOPIC = 'control/mode'
SPEED_SETPOINT_TOPIC = 'control/speed_setpoint'
PTO_DAMPING_TOPIC = 'control/pto_damping'
RUDDER_TOPIC = 'control/rudder_angle'
# the helm's commands (ros/nodes/helm.py)
HEADING_TOPIC = 'control/heading'
GOAL_TOPIC = 'control/goal'
GOAL_FIX_TOPIC = 'control/goal/fix'
STATION_KEEPING_TOPIC = 'control/station_keeping'


@dataclass(frozen=True)
class Field:
    """One signal in one message field. `slot` is the field path; for named scalars the name."""

    slot: str
    signal: str
    unit: str
    meaning: str


@dataclass(frozen=True)
class Template:
    """A topic before expansion; '{id}' in any string is replaced by each id of `each`."""

    name: str
    type_name: str
    publisher: str
    fields: tuple[Field, ...]
    frame: str = ''
    each: str = ''                    # 'foil' or 'pto': one topic per stepper '<each>.<id>'
    kind: str = 'geometry'            # 'geometry' | 'joints' | 'scalars'
    joints: tuple[str, ...] = ()
    description: str = ''
    qos: str = 'LOCKSTEP'


@dataclass(frozen=True)
class TopicSpec:
    """A concrete lockstep topic of one run (fields restricted to the signals produced)."""

    name: str
    type_name: str
    publisher: str                    # stepper name
    fields: tuple[Field, ...]
    frame: str
    kind: str
    joints: tuple[str, ...]
    description: str
    qos: str
    subscribers: tuple[str, ...] = ()  # stepper names reading any of the fields

    @property
    def signals(self) -> tuple[str, ...]:
        return tuple(f.signal for f in self.fields)


@dataclass(frozen=True)
class ExtraTopic:
    """A topic outside the per-step stepper exchange (clock, commands, recorder progress)."""

    name: str
    type_name: str
    qos: str
    publisher: str                    # node name ('' for external publishers)
    subscribers: tuple[str, ...]
    unit: str
    meaning: str
    recorded: bool = True


F = Field
# the names of the per-foil steppers' signals with '{id}' for the foil, expanded per run
FOIL, ORB, PTO = foil_signals('{id}'), orbital_signals('{id}'), pto_signals('{id}')


def _hull() -> tuple[Template, ...]:
    return (
        Template('hull/pose', POSE, 'hull', frame='water', fields=(
            F('pose.position.x', HULL.x_m, 'm', 'position of the LCG through the water, '
              '+x east (ENU), 0 at start'),
            F('pose.position.y', HULL.y_m, 'm', 'position of the LCG through the water, '
              '+y north'),
            F('pose.position.z', HULL.heave_m, 'm', 'heave of the LCG, +z up from the calm '
              'waterline')),
            description='Hull position in the water\'s ENU frame. orientation = yaw-pitch '
            'quaternion derived from /hull/attitude (for viewers only: read the exact angles '
            'from /hull/attitude).'),
        Template('hull/attitude', VECTOR, 'hull', frame='world', fields=(
            F('vector.y', HULL.pitch_rad, 'rad', 'pitch eta5 about +y (thesis 3.1), bow '
              'down +; vector is (roll, pitch, yaw), roll 0'),
            F('vector.z', HULL.yaw_rad, 'rad', 'yaw about +z, counter-clockwise from east '
              '(REP-103)')),
            description='Hull attitude as Euler angles, exact float64.'),
        Template('hull/twist', TWIST, 'hull', frame='hull', fields=(
            F('twist.linear.x', HULL.surge_speed_m_s, 'm/s', 'surge speed through the water, '
              '+ forward'),
            F('twist.linear.y', HULL.sway_speed_m_s, 'm/s', 'sway speed, + to port'),
            F('twist.linear.z', HULL.heave_rate_m_s, 'm/s', 'heave rate, + up'),
            F('twist.angular.y', HULL.pitch_rate_rad_s, 'rad/s', 'pitch rate, sign as pitch'),
            F('twist.angular.z', HULL.yaw_rate_rad_s, 'rad/s', 'yaw rate, + counter-'
              'clockwise')),
            description='Hull velocities in its own axes (x forward, y port, z up).'),
        Template('hull/accel', ACCEL, 'hull', frame='hull', fields=(
            F('accel.linear.x', HULL.surge_accel_m_s2, 'm/s^2', 'surge acceleration, + fwd'),
            F('accel.linear.y', HULL.sway_accel_m_s2, 'm/s^2', 'sway acceleration, + port'),
            F('accel.linear.z', HULL.heave_accel_m_s2, 'm/s^2', 'heave acceleration, + up'),
            F('accel.angular.y', HULL.pitch_accel_rad_s2, 'rad/s^2', 'pitch acceleration'),
            F('accel.angular.z', HULL.yaw_accel_rad_s2, 'rad/s^2', 'yaw acceleration')),
            description='Hull accelerations.'),
        Template('hull/ground/position', POINT, 'hull', frame='world', fields=(
            F('point.x', HULL.east_m, 'm', 'LCG over ground, + east of the start'),
            F('point.y', HULL.north_m, 'm', 'LCG over ground, + north of the start')),
            description='Hull position over ground: through the water plus the current\'s '
            'set.'),
        Template('hull/ground/velocity', VECTOR, 'hull', frame='world', fields=(
            F('vector.x', HULL.velocity_east_m_s, 'm/s', 'velocity over ground, + east'),
            F('vector.y', HULL.velocity_north_m_s, 'm/s', 'velocity over ground, + north')),
            description='Hull velocity over ground (ENU).'),
        Template('hull/state', JOINTS, 'hull', kind='scalars', fields=(
            F('resistance_n', HULL.resistance_n, 'N', 'calm-water resistance, + opposing '
              'forward motion (eq. 3.52)'),
            F('added_resistance_n', HULL.added_resistance_n, 'N', 'added resistance in '
              'waves, + opposing forward motion (eq. 3.55)'),
            F('wave_surge_force_n', HULL.wave_surge_force_n, 'N', 'Froude-Krylov surge '
              'force, + forward'),
            F('encounter_frequency_rad_s', HULL.encounter_frequency_rad_s, 'rad/s',
              'encounter frequency used for the strip-theory coefficients'),
            F('rudder_angle_rad', HULL.rudder_angle_rad, 'rad', 'rudder angle as applied '
              '(rate and angle limited), + turns to port')),
            description='Hull surge-force breakdown and rudder (named scalars).'),
    )


def _wave() -> tuple[Template, ...]:
    return (
        Template('wave/elevation', POINT, 'wave', frame='world', fields=(
            F('point.z', WAVE.elevation_m, 'm', 'free-surface elevation at the hull reference '
              'point, + up from the calm waterline'),),
            description='Wave elevation at the hull.'),
        Template('wave/encounter', JOINTS, 'wave', kind='scalars', fields=(
            F('encounter_phase_rad', WAVE.encounter_phase_rad, 'rad', 'encounter phase '
              '(eq. 3.62-3.64)'),
            F('encounter_frequency_rad_s', WAVE.encounter_frequency_rad_s, 'rad/s',
              'Doppler-shifted encounter frequency'),
            F('ramp', WAVE.ramp, '1', 'start-up ramp factor, 0 -> 1')),
            description='Encounter phase, frequency and ramp (named scalars).'),
        Template('wave/orbital/{id}', TWIST, 'wave', each='foil', frame='hull', fields=(
            F('twist.linear.x', ORB.u_m_s, 'm/s', 'horizontal orbital velocity '
              'at the foil along the hull\'s axis (averaged over the span), + forward (eq. '
              '3.28-3.30)'),
            F('twist.linear.z', ORB.w_m_s, 'm/s', 'vertical orbital velocity '
              'at the foil, + up')),
            description='Orbital velocity at foil {id}.'),
        Template('wave/orbital_accel/{id}', ACCEL, 'wave', each='foil', frame='hull', fields=(
            F('accel.linear.x', ORB.u_accel_m_s2, 'm/s^2', 'horizontal orbital '
              'acceleration, + forward'),
            F('accel.linear.z', ORB.w_accel_m_s2, 'm/s^2', 'vertical orbital '
              'acceleration, + up')),
            description='Orbital acceleration at foil {id}.'),
        Template('wave/elevation/{id}', POINT, 'wave', each='foil', frame='world', fields=(
            F('point.z', ORB.elevation_m, 'm', 'free-surface elevation above the pivot of '
              'foil {id}, + up from the calm waterline (eq. 3.1)'),),
            description='Wave elevation above foil {id} (its immersion, core/foil.py).'),
    )


def _foil() -> tuple[Template, ...]:
    return (
        Template('foil/{id}/wrench', WRENCH, 'foil.{id}', each='foil', frame='hull', fields=(
            F('wrench.force.x', FOIL.force_x_n, 'N', 'force on the hull, + forward (thrust)'),
            F('wrench.force.z', FOIL.force_z_n, 'N', 'force on the hull, + up'),
            F('wrench.torque.y', FOIL.moment_y_nm, 'N m', 'moment about the LCG, sign as '
              'pitch (eq. 3.48-3.51)')),
            description='Force and moment foil {id} applies to the hull.'),
        Template('foil/{id}/joint_states', JOINTS, 'foil.{id}', each='foil', kind='joints',
                 joints=('foil_{id}_pitch', 'foil_{id}_heave'), fields=(
            F('position.foil_{id}_pitch', FOIL.pitch_rad, 'rad', 'foil pitch about the '
              'leading-edge pivot, sign as hull pitch (eq. 3.47)'),
            F('velocity.foil_{id}_pitch', FOIL.pitch_rate_rad_s, 'rad/s', 'foil pitch rate'),
            F('effort.foil_{id}_pitch', FOIL.spring_moment_nm, 'N m', 'spring moment'),
            F('position.foil_{id}_heave', FOIL.relative_heave_m, 'm', 'PTO joint: heave '
              'relative to the hull, + up (eq. 3.58)'),
            F('velocity.foil_{id}_heave', FOIL.relative_heave_rate_m_s, 'm/s', 'relative '
              'heave rate'),
            F('effort.foil_{id}_heave', FOIL.pto_force_n, 'N', 'PTO force on the foil, + up')),
            description='Foil {id} joints: pitch and PTO (relative heave).'),
        Template('foil/{id}/position', POINT, 'foil.{id}', each='foil', frame='water', fields=(
            F('point.x', FOIL.x_m, 'm', 'pivot position through the water, + east'),
            F('point.y', FOIL.y_m, 'm', 'pivot position through the water, + north'),
            F('point.z', FOIL.z_m, 'm', 'pivot depth coordinate, + up from the waterline')),
            description='Foil {id} pivot position.'),
        Template('foil/{id}/state', JOINTS, 'foil.{id}', each='foil', kind='scalars', fields=(
            F('inertia_z_kg', FOIL.inertia_z_kg, 'kg', 'heave inertia (mass + added mass) '
              'the hull treats implicitly'),
            F('heave_rate_m_s', FOIL.heave_rate_m_s, 'm/s', 'absolute heave rate, + up '
              '(eq. 3.27)'),
            F('pitch_accel_rad_s2', FOIL.pitch_accel_rad_s2, 'rad/s^2', 'pitch acceleration'),
            F('relative_heave_accel_m_s2', FOIL.relative_heave_accel_m_s2, 'm/s^2',
              'relative heave acceleration'),
            F('lift_n', FOIL.lift_n, 'N', 'circulatory lift, normal to the chord (to the '
              'flow with foil.lift_direction: flow)'),
            F('drag_n', FOIL.drag_n, 'N', 'drag, along the relative flow'),
            F('angle_of_attack_rad', FOIL.angle_of_attack_rad, 'rad', 'angle of attack'),
            F('strut_stiffness_n_m', FOIL.strut_stiffness_n_m, 'N/m', 'k of the strut force '
              'k h_e + c h_e\' on the hull (0 when locked), solved with the hull\'s motion'),
            F('strut_damping_n_s_m', FOIL.strut_damping_n_s_m, 'N s/m', 'c of the strut force '
              '(PTO, friction and the engaging lock)'),
            F('immersion_m', FOIL.immersion_m, 'm', 'depth of the quarter chord below the '
              'local free surface at the step start, + submerged'),
            F('immersion_chords', FOIL.immersion_chords, '1', 'the same in chords'),
            F('wetted_fraction', FOIL.wetted_fraction, '1', 'wetted fraction phi (1 '
              'submerged, 0 out of the water), scaling every fluid force with '
              'foil.free_surface'),
            F('surface_lift_factor', FOIL.surface_lift_factor, '1', 'circulatory-lift factor '
              'of surface proximity and ventilation (1 deep, 1/4 fully ventilated)')),
            description='Foil {id} hydrodynamics (named scalars).'),
    )


def _pto() -> tuple[Template, ...]:
    state = ('damping_n_s_m', 'N s/m', 'equivalent linear damping the foil treats implicitly '
             '(eq. 3.69)'), ('generator_damping_n_s_m', 'N s/m', 'generator part of it'), (
        'load_resistance_ohm', 'ohm', 'load resistance'), (
        'force_n', 'N', 'generator force on the foil, + up'), (
        'damping_clipped', '1', '1 when the commanded damping was clipped to its range')
    phases = [(f'{q}_{c}_{u}', unit, f'phase {c} {q}') for q, u, unit in
              (('current', 'a', 'A'), ('voltage', 'v', 'V'), ('emf', 'v', 'V')) for c in 'uvw']
    energy = [('energy_j', 'J', 'electrical energy delivered to the load'),
              ('mechanical_work_j', 'J', 'mechanical work absorbed'),
              ('copper_loss_j', 'J', 'copper loss'), ('conversion_loss_j', 'J', 'conversion '
                                                       'loss'),
              ('friction_loss_j', 'J', 'friction loss'),
              ('magnetic_energy_j', 'J', 'energy stored in the inductance')]

    def scalars(rows):
        return tuple(F(q, getattr(PTO, q), unit, meaning) for q, unit, meaning in rows)
    return (
        Template('pto/{id}/state', JOINTS, 'pto.{id}', each='pto', kind='scalars',
                 fields=scalars(state), description='PTO {id} damping and force (named '
                 'scalars).'),
        Template('pto/{id}/electrical', JOINTS, 'pto.{id}', each='pto', kind='scalars',
                 fields=scalars([('power_w', 'W', 'electrical power into the load')] + phases),
                 description='PTO {id} PMTLG electrics (eq. 3.65-3.68, named scalars).'),
        Template('pto/{id}/energy', JOINTS, 'pto.{id}', each='pto', kind='scalars',
                 fields=scalars(energy), description='PTO {id} energy balance since t=0 '
                 '(named scalars).'),
    )


def _control() -> tuple[Template, ...]:
    return (Template('control/state', JOINTS, 'control', kind='scalars', fields=(
        F('mode', CONTROL.mode, '1', 'mode code: ' + ', '.join(
            f'{i} {m}' for i, m in enumerate(MODES))),
        F('heave_lock', CONTROL.heave_lock, '1', '1 = foil relative heave locked'),
        F('pto_damping_n_s_m', CONTROL.pto_damping_n_s_m, 'N s/m', 'commanded PTO damping; '
          'NaN: none (not in hybrid mode)'),
        F('speed_setpoint_m_s', CONTROL.speed_setpoint_m_s, 'm/s', 'speed setpoint; NaN: '
          'none (no speed hold)'),
        F('rudder_angle_rad', CONTROL.rudder_angle_rad, 'rad', 'commanded rudder angle, '
          '+ turns to port')),
        description='Controller outputs (named scalars).'),)


def _helm() -> tuple[Template, ...]:
    codes = ', '.join(f'{int(v)} {k}' for k, v in STATION_CODES.items())
    return (Template('helm/state', JOINTS, 'helm', kind='scalars', fields=(
        F('rudder_angle_rad', HELM.rudder_angle_rad, 'rad', 'rudder angle the helm asks, + '
          'turns to port; NaN: the helm does not steer'),
        F('heading_setpoint_rad', HELM.heading_setpoint_rad, 'rad', 'ENU yaw the heading loop '
          'steers to; NaN: none'),
        F('speed_setpoint_m_s', HELM.speed_setpoint_m_s, 'm/s', 'speed hold asked of the '
          'controller (station keeping by hold); NaN: none'),
        F('cross_track_m', HELM.cross_track_m, 'm', 'signed distance from the track line (+ to '
          'port of it; on a station circle + inside); NaN: no track'),
        F('distance_to_target_m', HELM.distance_to_target_m, 'm', 'to the active waypoint or '
          'the station point; NaN: none'),
        F('leg_index', HELM.leg_index, '1', 'plan leg in force from the next step (0, 1, ...)'),
        F('outside_command', HELM.outside_command, '1', '1 while an outside command steers'),
        F('fallbacks', HELM.fallbacks, '1', 'times the command watchdog returned to the plan'),
        F('station_method', HELM.station_method, '1', f'station keeping in use: {codes}')),
        description='Helm outputs: guidance, heading setpoint and the rudder it asks (named '
        'scalars).'),)


TEMPLATES: tuple[Template, ...] = (_wave() + _hull() + _foil() + _pto() + _control()
                                   + _helm())

EXTRA_TOPICS: tuple[ExtraTopic, ...] = (
    ExtraTopic(CLOCK_TOPIC, CLOCK, 'CLOCK', 'sim_clock', ('every lockstep node',), 's',
               'sim time t(n) = n dt; every stepper node computes step n on it'),
    ExtraTopic(MODE_TOPIC, STRING, 'COMMAND', '', ('mode_controller',), '-',
               "mode command: 'propulsion', 'recovery' or 'hybrid' (the mode-switch topic)"),
    ExtraTopic(SPEED_SETPOINT_TOPIC, FLOAT, 'COMMAND', '', ('mode_controller',), 'm/s',
               'speed setpoint command, >= 0'),
    ExtraTopic(PTO_DAMPING_TOPIC, FLOAT, 'COMMAND', '', ('mode_controller',), 'N s/m',
               'PTO damping command, >= 0'),
    ExtraTopic(RUDDER_TOPIC, FLOAT, 'COMMAND', '', ('mode_controller', 'helm'), 'rad',
               'rudder angle command, + turns to port, |angle| <= pi/2 (the rudder clips it '
               'to its own limit); when a helm runs the helm takes it (an override of its '
               'steering), else mode_controller'),
    ExtraTopic(HEADING_TOPIC, FLOAT, 'COMMAND', '', ('helm',), 'rad',
               'heading to hold: ENU yaw, counter-clockwise from east'),
    ExtraTopic(GOAL_TOPIC, POINT, 'COMMAND', '', ('helm',), 'm',
               'goal point in odom (point.x east, point.y north of the start): the helm goes '
               'there and keeps station at it'),
    ExtraTopic(GOAL_FIX_TOPIC, NAVSATFIX, 'COMMAND', '', ('helm',), 'deg',
               'the same goal as WGS-84 latitude/longitude (navigation.origin_* is odom\'s '
               'origin)'),
    ExtraTopic(STATION_KEEPING_TOPIC, STRING, 'COMMAND', '', ('helm',), '-',
               f'keep station at the goal (or here if none) by one of {STATION_METHODS}'),
    ExtraTopic(ACK_TOPIC, HEADER, 'ACK', '', ('sim_clock', 'mode_controller', 'helm'), 's',
               'lockstep acknowledgement of an outside node (--wait-for): stamp = t(n) of the '
               'step it has handled, frame_id = its node name; publish it after the step\'s '
               'commands (a helm, when one runs, takes commands too)'),
    ExtraTopic(PROGRESS_TOPIC, CLOCK, 'LOCKSTEP', 'recorder', ('sim_clock',), 's',
               'newest step the recorder holds completely (lockstep flow control)',
               recorded=False),
)

# -- navigation output (core/navigation.py, ros/nodes/navigation.py) --------------------------
# Not per-step signals of the engine: the navigation node makes them from the hull's topics at
# the rates of the config's `navigation` section, so they stay out of build_topics.
TF_MESSAGE = 'tf2_msgs/msg/TFMessage'
ODOM_TOPIC, IMU_TOPIC, GPS_TOPIC = 'odom', 'imu/data', 'gps/fix'
TF_TOPIC = 'tf'      # /tf in the root namespace, /NS/tf under --namespace (as Nav2's robots)
NAVIGATION_NODE = 'navigation'
ODOM_FRAME, BASE_FRAME = 'odom', 'base_link'


@dataclass(frozen=True)
class NavTopic:
    """A navigation topic: its sensor ('odom' | 'imu' | 'gps': the rate key), header frame,
    child frame (Odometry) and the documented fields (slot, unit, meaning)."""

    name: str
    type_name: str
    sensor: str
    frame: str
    child_frame: str
    fields: tuple[tuple[str, str, str], ...]
    description: str
    qos: str = 'LOCKSTEP'


NAV_TOPICS: tuple[NavTopic, ...] = (
    NavTopic(ODOM_TOPIC, ODOMETRY, 'odom', ODOM_FRAME, BASE_FRAME, (
        ('pose.pose.position', 'm', 'LCG over ground in odom (ENU from the start point): x = '
         'hull.east_m, y = hull.north_m, z = hull.heave_m'),
        ('pose.pose.orientation', '1', 'quaternion of R = Rz(yaw) Ry(pitch), roll 0; pitch = '
         'hull.pitch_rad (bow down +, the thesis sign, which is REP-103\'s about +y), yaw = '
         'hull.yaw_rad (0 = east, counter-clockwise +)'),
        ('pose.covariance', 'm^2, rad^2', 'diagonal (x, y, z, roll, pitch, yaw) of the '
         'configured noise variances; 0 = exact (simulated truth)'),
        ('twist.twist.linear', 'm/s', 'velocity over ground in base_link (surge, sway, heave '
         'rate with no current and no pitch)'),
        ('twist.twist.angular', 'rad/s', 'body rates in base_link: (-r sin pitch, pitch rate, '
         'r cos pitch), r = hull.yaw_rate_rad_s'),
        ('twist.covariance', '(m/s)^2, (rad/s)^2', 'diagonal of the noise variances; 0 = '
         'exact')),
        'Odometry of the hull (REP-105: frame odom, child base_link).'),
    NavTopic(IMU_TOPIC, IMU, 'imu', BASE_FRAME, '', (
        ('orientation', '1', 'ENU orientation of base_link (yaw 0 = east), as in odom'),
        ('angular_velocity', 'rad/s', 'body-frame rates, as odom\'s twist.angular'),
        ('linear_acceleration', 'm/s^2', 'specific force in the body frame, R^T (a - g): '
         '(0, 0, +g) at rest; a = (surge accel - v r, sway accel + u r, heave accel) in the '
         'heading frame'),
        ('*_covariance', 'rad^2, (rad/s)^2, (m/s^2)^2', 'diagonals of the noise variances; 0 '
         '= exact')),
        'IMU at the LCG.'),
    NavTopic(GPS_TOPIC, NAV_SAT_FIX, 'gps', BASE_FRAME, '', (
        ('latitude, longitude', 'deg', 'WGS-84 position of the LCG (core/geodesy.py, from '
         'navigation.origin_latitude_deg / origin_longitude_deg)'),
        ('altitude', 'm', 'ellipsoidal height: navigation.origin_altitude_m + heave'),
        ('status', '1', 'status STATUS_FIX (0), service SERVICE_GPS (1)'),
        ('position_covariance', 'm^2', 'ENU diagonal of the noise variances, '
         'COVARIANCE_TYPE_DIAGONAL_KNOWN; 0 = exact')),
        'GPS fix of the LCG.'),
)


def nav_topic(sensor: str) -> NavTopic:
    """The navigation topic of a sensor ('odom', 'imu', 'gps')."""
    return next(t for t in NAV_TOPICS if t.sensor == sensor)


NODE_NAMES = {'wave': 'wave_source', 'hull': 'hull_dynamics', 'control': 'mode_controller'}
# names an outside node must not take (foil_<id>, pto_<id> too)
GRAPH_NODE_NAMES = frozenset({'sim_clock', 'recorder', 'helm', *NODE_NAMES.values()})


def absolute(topic: str, namespace: str = '') -> str:
    """The topic's full name in a run's namespace ('' or '/ns'): /clock stays /clock."""
    return topic if topic.startswith('/') else f'{namespace}/{topic}'


def node_name(stepper_name: str) -> str:
    """ROS node name of the node running a stepper: 'foil.fwd' -> 'foil_fwd'."""
    return NODE_NAMES.get(stepper_name, stepper_name.replace('.', '_'))


def _expand(t: Template, key: str) -> Template:
    def sub(s: str) -> str:
        return s.replace('{id}', key)
    return Template(sub(t.name), t.type_name, sub(t.publisher),
                    tuple(Field(sub(f.slot), sub(f.signal), f.unit, sub(f.meaning))
                          for f in t.fields),
                    t.frame, '', t.kind, tuple(sub(j) for j in t.joints), sub(t.description),
                    t.qos)


def _ids(steppers: Sequence, prefix: str) -> list[str]:
    return [s.name.split('.', 1)[1] for s in steppers if s.name.startswith(prefix + '.')]


def build_topics(steppers: Sequence, templates: Iterable[Template] = TEMPLATES
                 ) -> list[TopicSpec]:
    """The lockstep topics of a run; TwinConfigError if a signal has no topic or two."""
    producer = {sig: s.name for s in steppers for sig in s.output_signals}
    readers: dict[str, list[str]] = {}
    for s in steppers:
        for sig in s.input_signals:
            readers.setdefault(sig, []).append(s.name)
    specs, carried = [], {}
    for t in templates:
        keys = _ids(steppers, t.each) if t.each else ['']
        for key in keys:
            e = _expand(t, key)
            fields = tuple(f for f in e.fields if f.signal in producer)
            if not fields:
                continue
            wrong = [f.signal for f in fields if producer[f.signal] != e.publisher]
            if wrong:
                raise TwinConfigError(f'topic {e.name}: signals {wrong} are produced by '
                                      f'{sorted({producer[w] for w in wrong})}, not '
                                      f'{e.publisher!r}')
            for f in fields:
                if f.signal in carried:
                    raise TwinConfigError(f'signal {f.signal} is carried by {carried[f.signal]} '
                                          f'and {e.name}')
                carried[f.signal] = e.name
            subs = sorted({r for f in fields for r in readers.get(f.signal, ())})
            specs.append(TopicSpec(e.name, e.type_name, e.publisher, fields, e.frame, e.kind,
                                   e.joints, e.description, e.qos, tuple(subs)))
    orphans = sorted(set(producer) - set(carried))
    if orphans:
        by = sorted({producer[o] for o in orphans})
        raise TwinConfigError(f'steppers {by} output signals {orphans} that no topic carries; '
                              'add them to wavefoil_twin.ros.topics.TEMPLATES')
    return specs


def pose_quaternion(pitch_rad: float, yaw_rad: float = 0.0) -> tuple[float, float, float, float]:
    """(x, y, z, w) of yaw about +z then pitch about the new +y, roll 0 (display only, never
    read back; core/navigation.py quaternion_xyzw)."""
    return quaternion_xyzw(0.0, pitch_rad, yaw_rad)


if __name__ == '__main__':  # pragma: no cover - doc generation entry point
    from wavefoil_twin.ros.topic_docs import main
    raise SystemExit(main())
