dispersions:
  sampling: pseudo_random
  initial_altitude_m: {distribution: uniform, min: -200, max: 200}
  initial_longitude_deg: {distribution: normal, sd: 0.01}
  initial_flight_path_deg: {distribution: uniform, min: -0.05, max: 0.05}
  density: {distribution: uniform, min: -5, max: 5, unit: percent}
  cd: {distribution: normal, sd: 3, unit: percent}
