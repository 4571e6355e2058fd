# Wang (2018) Table 6.1 dispersions (the same inputs, seed and sampling as
# table6-1-offline.yaml) flown by the example plug-in guidance: the
# FNPEG-family predictor-corrector of examples/plugins/fnpeg, a classical law
# to put convex guidance against with `corridor compare`.
#
#   bash scripts/build.sh        # builds build/plugins/libcorridor_fnpeg.so
#   corridor run configs/campaigns/table6-1-fnpeg.yaml --out table6-1-fnpeg.h5
#   corridor compare table6-1-offline.h5 table6-1-fnpeg.h5
#
# Schema: docs/file-formats.md ("Plug-in guidance"); the law: docs/plugins.md.
name: table6-1-fnpeg
description: >
  Table 6.1 initial-state, density, CL and CD dispersions, FNPEG-family
  predictor-corrector guidance (plug-in), 80 cycles of 20 s.
mission: ../missions/rlv-entry.yaml      # relative to this file
guidance:
  mode: plugin
  library: ../../build/plugins/libcorridor_fnpeg.so   # relative to this file
  cycles: 80
  settings:                              # passed to the plug-in as JSON
    final_bank_deg: 40.0
    final_speed_m_s: 900.0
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
retention: {worst: 50, metric: margin_heat_rate}
