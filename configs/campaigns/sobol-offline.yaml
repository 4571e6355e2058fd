# Variance-based (Sobol') sensitivity of the Table 6.1 dispersions under
# offline reference tracking: a Saltelli design of 32 rows over the nine
# inputs, so 32 (9 + 2) = 352 trials, drawn from the scrambled Sobol
# sequence. `corridor report` shows the first-order and total indices of
# each margin and of the miss distance (docs/reports.md).
#
#   corridor run configs/campaigns/sobol-offline.yaml --out sobol-offline.h5 --threads 2
#   corridor report sobol-offline.h5 --out sobol-offline-report
#
# Schema: docs/file-formats.md ("Campaign files", "sensitivity_design").
name: sobol-offline
description: >
  Sobol' indices of the Table 6.1 dispersions, offline tracking guidance,
  20 cycles of 20 intervals; Saltelli design of 32 rows.
mission: ../missions/rlv-entry.yaml      # relative to this file
guidance:
  mode: offline
  cycles: 20
  intervals_per_cycle: 20
sensitivity_design:
  method: saltelli                       # A, B and the nine A_B^(i) matrices
  base_samples: 32                       # N rows; trials = N (d + 2)
seed: 20261212
dispersions:
  sampling: sobol                        # the design's base points
  initial_altitude_m: {distribution: uniform, min: -200, max: 200}
  initial_longitude_deg: {distribution: uniform, min: -0.05, max: 0.05}
  initial_latitude_deg: {distribution: uniform, min: -0.05, max: 0.05}
  initial_speed_m_s: {distribution: uniform, min: -20, max: 20}
  initial_flight_path_deg: {distribution: uniform, min: -0.05, max: 0.05}
  initial_heading_deg: {distribution: uniform, min: -0.05, max: 0.05}
  density: {distribution: uniform, min: -5, max: 5, unit: percent}
  cl: {distribution: uniform, min: -5, max: 5, unit: percent}
  cd: {distribution: uniform, min: -5, max: 5, unit: percent}
retention: {every: 11}                   # the A trial of every row
