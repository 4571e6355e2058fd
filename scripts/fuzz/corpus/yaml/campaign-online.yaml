mission: m.yaml
guidance:
  mode: online
trials: 1000
seed: 12345
dispersions:
  sampling: pseudo_random
  cd: {distribution: uniform, min: -10, max: 10, unit: percent}
retention: {every: 4}
mission_change: case2
