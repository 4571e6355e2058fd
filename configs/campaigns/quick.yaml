# The quick campaign (the README's tour): 100 open-loop
# trials of the seed's Table 6.1 dispersions (every parameter uniform over its
# stated range) flown at a constant bank angle. Finishes in seconds.
#
#   corridor run configs/campaigns/quick.yaml --out quick.h5
#
# Schema: docs/file-formats.md ("Campaign files").
name: quick
description: >
  Table 6.1 dispersions, open loop at a constant 40 deg bank: a fast check of
  the runner, the store and the reports, not a guidance result.
mission: ../missions/rlv-entry.yaml      # relative to this file
guidance:
  mode: open-loop
  bank_deg: 40.0
trials: 100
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
retention: {every: 10}                   # all | none | failures | {every: K} | {worst: N, metric: NAME}
