# The default campaign of the README's first command (scripts/demo.sh): 24
# trials of the seed's Table 6.1 dispersions under offline reference-tracking
# guidance. The reference is optimized once (min final speed, basic SCP), then
# every trial tracks it with the QCQP law for 20 guidance cycles. About a
# minute on two cores.
#
#   corridor run configs/campaigns/demo.yaml --out out/demo.h5
#   corridor report out/demo.h5 --out out/demo-report
#
# Schema: docs/file-formats.md ("Campaign files").
name: demo
description: >
  Table 6.1 dispersions (uniform over the stated ranges), offline tracking
  guidance: a small but real robustness campaign.
mission: ../missions/rlv-entry.yaml      # relative to this file
guidance:
  mode: offline
trials: 24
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
retention: all
