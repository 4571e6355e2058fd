# Wang (2018) Table 6.1 dispersions under online reference tracking
# (Algorithm 6.3), without the proximal term in each cycle's reference SOCP
# (issue 20, docs/ablation.md). Every cycle solves one reference SOCP from the
# current state to the target, then the tracking QCQP.
#
#   corridor run configs/campaigns/ablation/online-no-proximal.yaml --out online-no-proximal.h5
#
# Schema: docs/file-formats.md ("Campaign files").
name: table6-1-online-no-proximal
description: >
  Table 6.1 initial-state, density, CL and CD dispersions, online tracking
  guidance, 20 cycles of 20 intervals.
mission: ../../missions/rlv-entry.yaml   # relative to this file
guidance:
  mode: online
  cycles: 20
  intervals_per_cycle: 20
  reference_proximal_weight: 0  # no proximal term in the per-cycle reference SOCP (printed)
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
