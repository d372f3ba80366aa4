# The 5 m AutoNaut at sea (issue 18): free-running mean speed over a grid of long-crested
# JONSWAP sea states, significant height x peak period x relative heading. The vessel is the
# one built from AutoNaut's published particulars (config/autonaut.yaml, 250 kg, head-sea added
# resistance after Gerritsma-Beukelman); to sail the Froude-scaled FLEUR (490 kg) instead, copy
# this file with `base: ../autonaut5m.yaml`.
#
# Headings: waves.relative_heading_deg 180 (head), 90 (beam, waves travelling to port), 0
# (following), with the vessel's heading held (hull.horizontal_plane: held, an ideal helm
# without leeway, as polar_5m.yaml). The model has no roll: in beam seas the response is heave
# and pitch only.
#
# Seas: Hs 0.25-2.5 m x Tp 3-10 s, less the corner beyond breaking. A sea whose significant
# steepness S_p = 2 pi Hs / (g Tp^2) exceeds DNV-RP-C205 3.5.5.4's limit (sim/validity.py,
# irregular_steepness_limit: 1/15 for Tp <= 8 s) does not occur: Tp 3 s with Hs 1, 1.75 and
# 2.5 m (S_p 0.071, 0.125, 0.178) are left out. Tp 5 s x Hs 2.5 m (S_p 0.064) is realisable
# and stays. A crossed grid cannot drop cells, so the 17 realisable (Hs, Tp) pairs are listed
# as one zip group (with their run lengths) and crossed with the 3 headings: 51 cases.
#
# Run length, dt 0.02 s. The averaging window (duration - settle) is at least 450 peak periods:
# the half-window difference of a JONSWAP realisation's mean eta^2 over N peak periods scatters
# as 0.062 / 0.043 / 0.022 at N = 400 / 600 / 1200 (200 seeds), and 300 s speed means at Hs
# 0.5 m Tp 7 s scatter by 4 % (1 sigma), which calibrates the drift's scatter to about 0.30 x
# that figure; 450 periods put 3 sigma of the drift below 5 % of the mean. At Tp 3 and 5 s the
# window is 630 peak periods, for the longer encounter period in following seas. Settle 300 s
# (the 5-period ramp and 3 surge time constants m / (dR/dU) at U >= 0.3 m/s), 900 s at Tp 10 s,
# where the speed is 0.03-0.3 m/s and the time constant up to 400 s. Durations: 2190 s at
# Tp 3 s, 3450 s at Tp 5 and 7 s, 5400 s at Tp 10 s: 197 640 s of sea time, 9.9 M steps.
# Wall time, measured on one worker with the machine otherwise loaded ~1.4: a 400 s case at
# Hs 1 m, Tp 5 s took 20.3 s in beam seas (985 steps/s) and 14.9 s in head seas (1340 steps/s),
# after a 2 s cluster start; at ~1150 steps/s a core the grid takes about 70-85 min on 2 cores
# (`--workers 2`); plan for up to 2 h on a loaded machine. dt 0.02 s instead of the config's
# 0.015 s: in Hs 1 m Tp 5 s following seas dt 0.015 / 0.02 / 0.025 s gave 1.070 / 1.105 /
# 1.084 m/s, within the scatter of the mean itself.
#
# Convergence: `speed_drift_m_s` is the mean speed of the settled window's second half minus
# its first (wavefoil_twin/sim/metrics.py, convergence); the summary's `converged` flag asks
# 2 %. The issue asks |drift| within 5 % of the mean: `relative_speed_drift` is that ratio,
# drawn in the second plot with the +-5 % guides. Every case shares seed 18 and the sea's
# frequencies scale with Tp, so cases of one Tp see the same realisation in t / Tp and their
# drifts are common-mode, not independent.
#
#   wavefoil-twin sweep sea_states_5m --workers 2 --out out/sweeps/sea_states_5m
#   wavefoil-twin plot out/sweeps/sea_states_5m        # PNGs in out/sweeps/sea_states_5m/plots
name: sea_states_5m
description: AutoNaut 5 m (published particulars), JONSWAP Hs x Tp x heading, free running
base: ../autonaut.yaml
set:
  # the heading held (an ideal helm, no leeway), as polar_5m: free, the hull would yaw in beam
  # seas
  hull.horizontal_plane: held
  waves.type: jonswap
  waves.gamma: 3.3
  waves.n_components: 150
  waves.seed: 18
  control.mode: propulsion
run: {dt_s: 0.02}
parameters:
  # the 17 realisable (Hs, Tp) pairs, zipped with their settle and duration; crossed with the
  # three relative headings (header: the left-out corner, the run lengths)
  waves.significant_height_m: [0.25, 0.5,
                               0.25, 0.5, 1.0, 1.75, 2.5,
                               0.25, 0.5, 1.0, 1.75, 2.5,
                               0.25, 0.5, 1.0, 1.75, 2.5]
  waves.peak_period_s: [3.0, 3.0,
                        5.0, 5.0, 5.0, 5.0, 5.0,
                        7.0, 7.0, 7.0, 7.0, 7.0,
                        10.0, 10.0, 10.0, 10.0, 10.0]
  simulation.settle_s: [300.0, 300.0,
                        300.0, 300.0, 300.0, 300.0, 300.0,
                        300.0, 300.0, 300.0, 300.0, 300.0,
                        900.0, 900.0, 900.0, 900.0, 900.0]
  simulation.duration_s: [2190.0, 2190.0,
                          3450.0, 3450.0, 3450.0, 3450.0, 3450.0,
                          3450.0, 3450.0, 3450.0, 3450.0, 3450.0,
                          5400.0, 5400.0, 5400.0, 5400.0, 5400.0]
  waves.relative_heading_deg: [180.0, 90.0, 0.0]
zip:
  - [waves.significant_height_m, waves.peak_period_s, simulation.settle_s,
     simulation.duration_s]
metrics:
  - mean_speed_m_s
  - speed_drift_m_s
  - relative_speed_drift
  - froude_number
  - heave_significant_amplitude_m
  - pitch_significant_amplitude_deg
  - mean_added_resistance_n
  - foils.*.pitch_significant_amplitude_deg
  - foils.*.mean_thrust_n
  - foils.*.near_surface_fraction
  - validity.foil_emergence.*.value
  # the hull's surging (sim/validity.py): |mean wave surge force| / mean resistance, and the
  # time fraction above Fn 0.4
  - validity.surging.value
  - validity.surging.mean_wave_surge_force_n
  - validity.speed_peaks.value
  - validity.speed_peaks.peak_speed_m_s
  - validity_outside
plots:
  # dashed: the maker's quoted 1-3 knots (0.514-1.543 m/s), a sea-state-free envelope; grey
  # bars: the speed over ground a 5 m AutoNaut logged at sea, per Hs bin (NTNU's public logs,
  # Mausund 2020 and Frohavet 2021, 109 h in 20-min windows, Hs from the hull's heave, Tp
  # about 4-8 s, headings mixed): p10-p90 widened by 0.1 m/s for current. The README ("At sea
  # scale") names both sources; tests/test_sweep_sea_states.py holds the numbers.
  - name: speed_vs_hs
    title: AutoNaut 5 m in JONSWAP seas, mean speed vs significant wave height
    x: waves.significant_height_m
    y: mean_speed_m_s
    series: waves.peak_period_s
    facet: waves.relative_heading_deg
    marks: {y: [0.514, 1.543], label: 'maker: 1-3 kn'}
    bands: {x: [0.5, 1.0, 1.75, 2.5], low: [0.10, 0.25, 0.40, 0.40],
            high: [0.90, 0.90, 0.85, 0.95], label: 'logged at sea (Tp 4-8 s)'}
  - name: drift_vs_hs
    title: AutoNaut 5 m in JONSWAP seas, convergence (speed drift / mean speed)
    x: waves.significant_height_m
    y: relative_speed_drift
    series: waves.peak_period_s
    facet: waves.relative_heading_deg
    marks: {y: [-0.05, 0.05], label: '+-5 % of the mean'}
