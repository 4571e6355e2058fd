name: fuzz seed
description: every campaign key, open loop
mission: m.yaml
guidance: {mode: open-loop, bank_deg: 40}
trials: 8
seed: 7
dispersions:
  sampling: sobol
  initial_altitude_m: {distribution: uniform, min: -200, max: 200}
  initial_speed_m_s: {distribution: normal, sd: 10}
  density: {distribution: uniform, min: -5, max: 5, unit: percent}
  cl: {distribution: uniform, min: -5, max: 5, unit: percent}
  navigation_altitude_m: {distribution: normal, sd: 50}
retention: {worst: 3, metric: miss_distance_m}
mission_change: case1
