# The shipped table6-1-offline.yaml (Wang 2018 Table 6.1 dispersions) with the
# printed tracking law (Problem 6.1: the bank as the control, P = 50 I, Q = I, R = 1):
# issue 20, docs/ablation.md. Only the guidance key below is added.
#
#   corridor run configs/campaigns/ablation/offline-seed-law.yaml --trials 200 --out offline-seed-law.h5
#
name: table6-1-offline-seed-law
description: >
  Table 6.1 initial-state, density, CL and CD dispersions, offline tracking
  guidance, 20 cycles of 20 intervals.
mission: ../../missions/rlv-entry.yaml   # relative to this file
guidance:
  tracking_law: printed  # the printed tracking law (Problem 6.1, bank as the control, P 50 Q 1 R 1)
  mode: offline
  cycles: 20
  intervals_per_cycle: 20
trials: 1000
seed: 20261212
dispersions:
  sampling: latin_hypercube
  initial_altitude_m: {distribution: uniform, min: -200, max: 200}
  initial_longitude_deg: {distribution: uniform, min: -0.05, max: 0.05}
  initial_latitude_deg: {distribution: uniform, min: -0.05, max: 0.05}
  initial_speed_m_s: {distribution: uniform, min: -20, max: 20}
  initial_flight_path_deg: {distribution: uniform, min: -0.05, max: 0.05}
  initial_heading_deg: {distribution: uniform, min: -0.05, max: 0.05}
  density: {distribution: uniform, min: -5, max: 5, unit: percent}
  cl: {distribution: uniform, min: -5, max: 5, unit: percent}
  cd: {distribution: uniform, min: -5, max: 5, unit: percent}
retention: {worst: 50, metric: margin_heat_rate}      # the 50 lowest margins keep their trajectories
