# The 5 m AutoNaut of published particulars (config/autonaut.yaml, 250 kg) on one straight
# course through four sea states, head and following, with the spectral estimate (`predict`,
# thesis eq. 6.3-6.8) of every leg beside its time domain (issue 18). The heading is held (an
# ideal helm, hull.horizontal_plane: held, as config/sweeps/sea_states_5m.yaml), so the
# straight-course estimate applies; the report names every leg where the two differ by more
# than 20 % and why (sim/validity.py, missions/predictions.py).
#
#   wavefoil-twin mission config/missions/autonaut_seas.yaml
name: autonaut_seas
description: 5 m AutoNaut (published particulars), head and following JONSWAP seas, each
  leg beside its spectral estimate
vessel: ../autonaut.yaml           # "AutoNaut 5 m (published particulars)"
overrides: [hull.horizontal_plane=held]
start_time: '2026-06-01T08:00:00Z'
dt_s: 0.02                         # as the sea-state sweep (its header: within the mean's scatter)
record_interval_s: 0.2
sea_transition_s: 30.0
settle_s: 300.0                    # 3 surge time constants after the crossfade

sea_states:
  fresh_head:      {type: jonswap, significant_height_m: 1.0, peak_period_s: 5.0, gamma: 3.3,
                    n_components: 150, seed: 21, heading: head}
  fresh_following: {type: jonswap, significant_height_m: 1.0, peak_period_s: 5.0, gamma: 3.3,
                    n_components: 150, seed: 22, heading: following}
  swell_head:      {type: jonswap, significant_height_m: 0.5, peak_period_s: 7.0, gamma: 3.3,
                    n_components: 150, seed: 23, heading: head}
  easing_following: {type: jonswap, significant_height_m: 0.8, peak_period_s: 6.5, gamma: 3.3,
                     n_components: 150, seed: 24, heading: following}

legs:
  - {name: fresh head sea, duration_s: 1500, sea: fresh_head, command: {mode: propulsion}}
  - {name: fresh following sea, duration_s: 1500, sea: fresh_following}
  - {name: head swell, duration_s: 1500, sea: swell_head}
  - {name: easing following sea, duration_s: 1500, sea: easing_following}

report:
  plots: true
  csv: true
  predict: true
