# The shipped table6-1-online.yaml (Wang 2018 Table 6.1 dispersions) with the
# guidance seed mode (Algorithms 6.1-6.3 as printed, Corridor's optimizer):
# issue 20, docs/ablation.md. Only the guidance key below is added.
#
#   corridor run configs/campaigns/ablation/online-seed.yaml --trials 200 --out online-seed.h5
#
name: table6-1-online-seed
description: >
  Table 6.1 initial-state, density, CL and CD dispersions, online tracking
  guidance, 20 cycles of 20 intervals.
mission: ../../missions/rlv-entry.yaml   # relative to this file
guidance:
  method: seed  # the guidance as printed (Algorithms 6.1-6.3)
  mode: online
  cycles: 20
  intervals_per_cycle: 20
trials: 200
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
retention: {worst: 50, metric: miss_distance_m}
