# A 5 m AutoNaut-size wave-propelled vessel: FLEUR (config/fleur.yaml, thesis Table 4.1) Froude
# scaled by lambda = 5.0 / 2.27 = 2.2026 (thesis 5.4, Table 5.2: lengths x lambda, masses x
# lambda^3, times x sqrt(lambda)). SI units; any key can be changed with `--set`.
#
# HOW TO READ THIS FILE: every vessel particular below is FLEUR's, at MODEL scale, and
# `hull.scale` makes the model build the full-scale vessel (wavefoil_twin/sim/model.py,
# FOIL_SCALING / PTO_SCALING / CONTROL_SCALING). Operating conditions are NOT scaled: the
# waves, speeds, speed setpoints, damping commands and the time step are full-scale values.
#
#   quantity (unit)                         factor        model (FLEUR)     full scale
#   hull length, beam, draft (m)            lambda        2.27/0.34/0.107   5.00/0.749/0.236
#   LCG / LCB from midship (m)              lambda        -0.156            -0.344
#   hull mass (kg)                          lambda^3      45.92 (*)         490.7
#   pitch radius of gyration (m)            lambda        0.563-0.807       1.24-1.78
#   struts: chord/thickness/span (m)        lambda        0.06/0.012/0.25   0.132/0.026/0.551
#   foil x, depth, chord, span (m)          lambda        1.2/0.25/0.23/1.0 2.64/0.551/0.507/2.20
#   foil mass (kg)                          lambda^3      5.33 (*)          57.0
#   foil pitch inertia (kg m^2)             lambda^5      0.0769 (*)        3.99
#   foil torsion spring (N m/rad)           lambda^4      10                235.4
#   foil heave spring (N/m)                 lambda^2      1000              4852
#   PTO friction damping (N s/m)            lambda^2.5    100               720
#   PMTLG EMF constant (V s/m)              lambda^1.25   20                53.7 (damping ~ e_c^2)
#   PMTLG pole width (m), inductance (H)    lambda, ^0.5  0.03, 2e-3        0.066, 2.97e-3
#   speed-hold gains kp, ki; damping rate   ^2, ^1.5, ^2  defaults          (scaled defaults)
#   wave frequency (Hz), amplitude (m)      ^-0.5, ^1     0.65, 0.06        0.438, 0.132
#   time step (s)                           ^0.5          0.01              0.015
#
# (*) sea water: FLEUR's tank masses x 1025/1000 so that the scaled vessel floats at the same
# draft in sea water (rho 1025 instead of 1000). For an exact Froude copy of FLEUR (the
# tests' check), override rho back to 1000 and the three starred masses to FLEUR's.
# The Reynolds number is not scaled (Froude scaling never can): the ITTC'57 friction coefficient
# falls from about 5.2e-3 to 4.3e-3 between the scales, so the full-scale vessel is slightly
# faster in Froude terms (about 1 % at the tank's best condition; see tests/test_mission.py).
# The commercial AutoNaut 5 m is lighter (about 250-300 kg); this is FLEUR's fuller form.
name: AutoNaut 5 m (FLEUR x 2.2026)

environment:
  rho_kg_m3: 1025.0                # sea water
  g_m_s2: 9.81
  kinematic_viscosity_m2_s: 1.19e-6  # sea water at 15 C

hull:
  scale: 2.202643171806167         # lambda = 5.0 / 2.27 (full-scale / FLEUR waterline length)
  form: coefficients
  length_m: 2.27                   # model scale: 5.00 m at full scale
  beam_m: 0.34
  draft_m: 0.107
  block_coefficient: 0.521
  waterplane_coefficient: 0.745
  midship_coefficient: 0.804
  lcb_from_midship_m: -0.156
  lcg_from_midship_m: -0.156
  n_stations: 31
  mass_kg: 45.92                   # 44.8 kg x 1.025 (sea water), x lambda^3 = 490.7 kg
  pitch_radius_of_gyration_m: {foil_x_m: [0.6, 1.2, 1.8], value_m: [0.563, 0.664, 0.807]}
  surge: free
  towed_speed_m_s: 0.0             # full scale (not scaled)
  initial_speed_m_s: 0.0           # full scale (not scaled)
  froude_krylov_exponent: 1.6
  form_factor: 0.1                 # viscous (1 + k) only; wave making is wave_resistance
  following_added_resistance: none # the thesis (3.2.4) | gerritsma_beukelman (README)
  wave_resistance: michell          # michell (thin-ship integral) | none, see fleur.yaml
  wetted_surface_m2: null          # Denny-Mumford of the scaled stations
  strut_chord_m: 0.06
  strut_thickness_m: 0.012
  strut_submerged_span_m: 0.25

  # Above-water profile for the wind (core/windage.py). ASSUMED (no AutoNaut profile is
  # published): at full scale 0.45 m^2 frontal (0.75 m beam x 0.35 m freeboard and deck gear,
  # a 0.1 m x 1.0 m mast) and 2.0 m^2 lateral (5 m x 0.3 m, the mast and solar-panel edges),
  # its centre at the LCG; bluff-body drag coefficients (Blendermann 1994: 0.6-1.0).
  windage: {frontal_area_m2: 0.0928, lateral_area_m2: 0.4122, lateral_centre_x_m: 0.0,
            drag_coefficient_x: 0.7, drag_coefficient_y: 0.9}     # x lambda^2: 0.45, 2.0 m^2

foil:
  depth_m: 0.25
  chord_m: 0.23
  span_m: 1.0
  mass_kg: 5.33                    # 5.2 kg x 1.025, neutrally buoyant in sea water
  pivot_position: -1.0
  cg_from_pivot_m: 0.097
  pitch_inertia_kg_m2: 0.0769      # 0.075 x 1.025
  spring_constant_nm_per_rad: 10.0 # x lambda^4 = 235 N m/rad at full scale
  pitch_damping_nm_s_per_rad: 0.0
  heave_spring_n_per_m: 1000.0
  lift_deficiency: theodorsen
  lift_direction: chord            # chord (thesis eq. 3.48-3.49) | flow (see fleur.yaml)
  finite_span: true
  free_surface: true               # at sea the foils meet the trough (README: foils near the surface)

foils:
  fwd: {x_m: 1.2}                  # 2.64 m forward of the LCG at full scale
  aft: {x_m: -1.2}

pto:
  load_resistance_ohm: 0.47        # resistances are kept; the EMF constant is scaled
  friction_damping_n_s_m: 100.0    # x lambda^2.5 = 720 N s/m

waves:                             # full scale: FLEUR's 0.65 Hz / 0.06 m wave, Froude scaled
  type: regular
  frequency_hz: 0.438
  amplitude_m: 0.132
  heading: head
  ramp_periods: 5.0

control:
  mode: propulsion
  pto_damping_n_s_m: null          # full scale when given; null: none
  speed_setpoint_m_s: null         # full scale when given; null: none
  command_timeout_s: null          # helm watchdog [s] (config/fleur.yaml); null: none

rudder:                            # model scale like the hull (x lambda), angles unscaled
  # Thesis Fig. 4.2: FLEUR's rudder sits forward of the aft foil; its size is not given, nor
  # is an AutoNaut's. ASSUMED: a spade rudder 0.20 m x 0.40 m at full scale (0.08 m^2,
  # 6.8 % of L T; geometric AR 2, effective 4 with the hull above its root), its quarter
  # chord 1.90 m aft of the LCG (0.26 m forward of the transom, 0.74 m forward of the aft
  # foil's pivot). Stall: by default from the section stall and the aspect ratio (19.5 deg).
  x_m: -0.8626                     # -1.90 m at full scale
  chord_m: 0.0908                  # 0.20 m
  span_m: 0.1816                   # 0.40 m below the hull bottom
  max_angle_deg: 35.0
  max_rate_deg_s: 14.84            # x lambda^-1/2: 10 deg/s at full scale (assumed)
  angle_deg: 0.0                   # commanded angle; + = trailing edge to port, turns to port

maneuvering:                       # sway/yaw model (core/maneuvering.py)
  cross_flow_drag_coefficient: 0.7 # Hoerner's 2-D curve at B/2T = 1.6
  linear_derivatives: clarke1983   # Clarke, Gedling & Hine (1983) | none
  # strut_chord_m: the foil struts' chord as keels; default hull.strut_chord_m

# The helm (core/helm.py; every key in config/fleur.yaml): full-scale values. No section: no
# helm unless a mission's legs need one (`--set helm.lookahead_m=25` or a `helm: {}` runs one
# with these defaults, tuned on this vessel: it turns at about 1.5 deg/s with 35 deg of rudder,
# on a circle of about 22 m).
# helm:
#   heading_kp_rad_per_rad: 3.0
#   heading_ki_per_s: 0.03
#   heading_kd_s: 4.0
#   lookahead_m: 25.0
#   acceptance_radius_m: 5.0
#   station_radius_m: 40.0
#   station_method: circle
#   orbit_fraction: 0.8            # circle: orbit radius / station radius, in [0.1, 1]

simulation:
  duration_s: 90.0                 # 60 s x sqrt(lambda)
  dt_s: 0.015                      # 0.01 s x sqrt(lambda)
  settle_s: 45.0
