# FLEUR tank model (thesis Table 4.1): 2.27 m waterline, two spring-loaded NACA 0012 foils.
# SI units throughout. Any key can be changed with `--set dotted.key=value`.
name: FLEUR

environment:
  rho_kg_m3: 1000.0                # tank fresh water (Table 4.1)
  g_m_s2: 9.81
  kinematic_viscosity_m2_s: 1.14e-6  # fresh water at 15 C (ITTC'57 Reynolds number)

hull:
  # Geometry. FLEUR's lines plan is not published; the stations are a smooth parametric hull
  # (beam B(1-|u|^p), draft T(1-|u|^q), section coefficient C_M, u = 2x/L, with its own
  # exponents fore and aft) solved so that L, B, T, C_B, C_WP, C_M and LCB = LCG match Table
  # 4.1. Table 4.1 is not self-consistent: C_B must equal C_P x C_M (0.521 vs 0.704 x 0.804 =
  # 0.566). We honour C_B = 0.521 (with C_WP and C_M it fixes the sections), so C_P comes out
  # 0.648, and rho L B T C_B = 43.0 kg of displacement. The dynamics use the weighed mass
  # 44.8 kg: a 4 % heavier model than its lines, which we read as a draft slightly above the
  # nominal 0.107 m. LCB is put at the LCG (-0.156 m) so that the model floats level.
  form: coefficients               # coefficients | wigley | stations
  length_m: 2.27                   # waterline length L
  beam_m: 0.34                     # B
  draft_m: 0.107                   # T
  block_coefficient: 0.521         # C_B
  waterplane_coefficient: 0.745    # C_WP
  midship_coefficient: 0.804       # C_M
  lcb_from_midship_m: -0.156       # longitudinal centre of buoyancy, + forward of amidships
  lcg_from_midship_m: -0.156       # LCG (Table 4.1); the origin of x for everything else
  n_stations: 31
  mass_kg: 44.8                    # displacement excluding foils (Table 4.1)
  # Pitch radius of gyration k5 of the model with both foils fitted, measured for three foil
  # positions (Table 4.1); interpolated at the mean |x| of the foils. I5 = (M + sum m_f) k5^2.
  pitch_radius_of_gyration_m: {foil_x_m: [0.6, 1.2, 1.8], value_m: [0.563, 0.664, 0.807]}
  surge: free                      # free | locked (restrained, tank 4.6) | towed (constant speed)
  towed_speed_m_s: 0.0             # speed when surge is towed
  initial_speed_m_s: 0.0
  froude_krylov_exponent: 1.6      # m in mu_d = 1/k^m for k >= 1 (Appendix B)
  # Joosen's added resistance (eq. 3.55) with the thesis' foil terms F_L/U added to B33, B35,
  # B55. The foils' lift damping is not wave radiation, and its energy already shows in the
  # foils' own thrust and drag, so false is arguably the cleaner physics; true is the thesis.
  added_resistance_foil_terms: true
  form_factor: 0.1                 # (1 + k) on the ITTC'57 line (viscous resistance only)
  following_added_resistance: none # the thesis (3.2.4) | gerritsma_beukelman (README)
  # Calm-water wave-making resistance: michell (Michell's thin-ship integral over these
  # stations, core/wave_resistance.py, tabulated once per hull; a run steeper than 20 deg
  # ends as a transom) | none. 0.02 x the friction at Fn 0.1, 0.34 x at Fn 0.2, 1.18 x at
  # Fn 0.4 (README, "Wave making"; `python scripts/readme_figures.py wave-resistance`).
  wave_resistance: michell
  wetted_surface_m2: null          # null: Denny-Mumford 1.7 L T + V/T
  strut_chord_m: 0.06              # foil struts (Hoerner drag, eq. 3.56-3.57); assumed
  strut_thickness_m: 0.012
  strut_submerged_span_m: 0.25     # down to the foil depth

foil:                              # common to every foil; foils.<id> may override any key
  depth_m: 0.25                    # d_f, pivot below the waterline (Table 4.1)
  chord_m: 0.23                    # c
  span_m: 1.0                      # s
  mass_kg: 5.2                     # m_f, neutrally buoyant
  pivot_position: -1.0             # a: leading edge
  cg_from_pivot_m: 0.097           # 0.42 c: centroid of a solid NACA 0012 section; assumed
  pitch_inertia_kg_m2: 0.075       # about the pivot: m_f (0.42^2 + 0.26^2... ) c^2, solid foil
  spring_constant_nm_per_rad: 10.0 # k_theta (Table 4.1)
  pitch_damping_nm_s_per_rad: 0.0
  heave_spring_n_per_m: 1000.0     # k_z restoring spring of the relative heave (recovery)
  lift_deficiency: theodorsen      # theodorsen: |C(k)| at the encounter frequency | steady
  lift_direction: chord            # chord: lift normal to the chord, as the thesis resolves it
  #                                  (eq. 3.48-3.49; reproduces Table 6.1) | flow: normal to the
  #                                  quarter-chord relative flow (textbook thin-aerofoil)
  finite_span: true                # lifting-line factor AR/(AR+2) (eq. 3.42)
  free_surface: false              # the thesis' model (3.3.2); true: proximity, ventilation, emergence

foils:
  fwd: {x_m: 1.2}                  # pivot x from the LCG, + forward ("foils at +-1.2 m")
  aft: {x_m: -1.2}

pto:                               # permanent-magnet tubular linear generator per foil
  load_resistance_ohm: 0.47        # tank load per phase (section 4.6)
  friction_damping_n_s_m: 100.0    # c_f (thesis 5.1)

waves:
  type: regular
  frequency_hz: 0.65
  amplitude_m: 0.06                # zeta_0
  heading: head                    # head | following
  ramp_periods: 5.0                # amplitude ramp over this many wave periods (3.3.3)

control:
  mode: propulsion                 # propulsion | recovery | hybrid
  pto_damping_n_s_m: null          # hybrid damping command [N s/m], >= 0; null: none
  speed_setpoint_m_s: null         # hybrid speed hold [m/s], 0-20 (0: station keeping); null: none
  speed_kp_n_s2_m2: 4000.0         # speed hold PI: damping per speed error
  speed_ki_n_s_m3: 1500.0          #   and per integrated speed error
  speed_filter_s: 5.0              # low-pass of the measured speed: a few wave periods, so the
  #                                  loop follows the mean speed, not each wave's surge
  transition_s: 2.0                # heave lock ramp on a mode change
  command_timeout_s: null          # helm watchdog [s], > 0: this long without an outside
  #                                  command (control/heading, rudder_angle, goal, station_keeping)
  #                                  the helm returns to the plan and counts it; null: none
  damping_rate_n_s_m_per_s: 500.0  # damping command rate limit

simulation:
  duration_s: 60.0
  dt_s: 0.01                       # macro step (thesis 3.3.3)
  settle_s: 30.0                   # averages start here (see README, "convergence")

# Navigation sensors of the node graph (core/navigation.py; topics odom, imu/data, gps/fix and
# /tf in bags). The engine does not run them. A rate must divide the step rate 1/dt; null takes
# the nominal rate (odom 10, imu 10, gps 1 Hz) rounded down to a divisor of it.
navigation:
  enabled: true                    # false: no navigation node, no odom/imu/gps topics
  odom_rate_hz: null               # nav_msgs/Odometry on odom [Hz]
  imu_rate_hz: null                # sensor_msgs/Imu on imu/data [Hz]
  gps_rate_hz: null                # sensor_msgs/NavSatFix on gps/fix [Hz]
  origin_latitude_deg: 50.70       # WGS-84 latitude of the odom origin (the start point)
  origin_longitude_deg: -0.80      # WGS-84 longitude, + east
  origin_altitude_m: 0.0           # ellipsoidal height of the calm waterline there [m]
  seed: 0                          # noise seed (each sample: seed, step index, sensor)
  noise:                           # white Gaussian noise, standard deviations (0: exact)
    position_m: 0.0                # odom pose x, y, z [m]
    orientation_rad: 0.0           # odom and imu roll, pitch, yaw [rad]
    linear_velocity_m_s: 0.0       # odom twist linear [m/s]
    angular_velocity_rad_s: 0.0    # odom twist angular and imu angular velocity [rad/s]
    linear_acceleration_m_s2: 0.0  # imu specific force [m/s^2]
    gps_horizontal_m: 0.0          # gps east and north [m]
    gps_vertical_m: 0.0            # gps up [m]

# Horizontal plane (sway/yaw; core/maneuvering.py). FLEUR had a remote-controlled rudder
# forward of the aft foil (thesis Fig. 4.2, free-running tests) whose size the thesis does not
# give, so this file has none (no section: no rudder). The keys, at model scale like the hull:
# rudder:
#   x_m: -0.86                     # quarter chord from the LCG [m], + forward
#   chord_m: 0.09                  # [m]
#   span_m: 0.18                   # immersed span below the hull bottom [m]
#   depth_m: 0.12                  # span centre below the waterline [m]; default draft + span/2
#   stall_angle_deg: 19.5          # default: the section stall x (AR_eff + 2)/AR_eff
#   aspect_ratio_factor: 2.0       # AR_eff = factor x span/chord: 2 = the hull as a mirror
#   max_angle_deg: 35.0            # angle limit [deg]
#   max_rate_deg_s: 10.0           # rate limit [deg/s] (x scale^-1/2)
#   angle_deg: 0.0                 # commanded angle [deg]; + = trailing edge to port
# maneuvering:
#   cross_flow_drag_coefficient: 0.7  # Hoerner's 2-D cross-flow C_D, [0, 3]
#   strut_chord_m: 0.06            # the foil struts as keels; default hull.strut_chord_m
#   linear_derivatives: clarke1983 # Clarke, Gedling & Hine (1983) | none
#
# The helm (core/helm.py): heading autopilot, line-of-sight guidance, station keeping. A helm
# section (or a mission with goto/route/station_keep legs or leg headings) runs one; it needs a
# rudder section (a helm without a rudder is a config error) and hull.horizontal_plane free.
# Values are full scale (not scaled by hull.scale); the rudder's limits are the rudder's.
# helm:
#   heading_kp_rad_per_rad: 3.0    # heading PID: rudder [rad] per heading error [rad]
#   heading_ki_per_s: 0.03         #   per integrated error [rad/(rad s)] (conditional integration)
#   heading_kd_s: 4.0              #   per yaw rate [rad/(rad/s)], on the measured rate (no kick)
#   lookahead_m: 25.0              # LOS lookahead distance [m] (5 L of the 5 m vessel)
#   acceptance_radius_m: 5.0       # a waypoint is reached inside it [m]
#   station_radius_m: 40.0         # station keeping radius [m]: circle orbit, hold limit
#   station_method: circle         # circle | hold | auto (default of station keeping)
#   orbit_fraction: 0.8            # circle: orbit radius / station radius, in [0.1, 1]
#   drift_correction: true         # LOS steers the course over ground (crab angle from the
#   #                                measured current and drift angle); false: the heading
#   course_filter_s: 20.0          # low-pass of the measured current, speed and sway [s]
#   max_crab_deg: 30.0             # largest crab angle the correction applies [deg], [0, 90)
#   hold_kp_m_s_per_m: 0.02        # hold: speed setpoint per m of upwave offset [m/s per m]
#   hold_max_speed_m_s: 1.0        # hold: largest speed setpoint [m/s]
#   auto_min_drift_ratio: 0.8      # auto: hold when the measured current against the waves
#   #                                is at least this times the speed through the water
#   auto_patience_s: 120.0         # auto: holding but outside the radius this long -> circle
