# The benchmark RLV entry mission (Wang 2018, Table 5.1 and section 5.6), as
# stated in docs/benchmark.md. SI units and degrees;
# every key carries its unit. Schema: docs/file-formats.md, "Mission files".
name: rlv-entry
description: >
  Reusable launch vehicle entry from 100 km to the terminal area energy
  management interface at 25 km, fixed flight time 1600 s.

planet:
  radius_m: 6378000.0           # R0, also the altitude datum
  gravity_m_s2: 9.81            # g0 at R0 (inverse-square gravity)
  rotation_rate_rad_s: 7.2921159e-5

vehicle:
  mass_kg: 104305.0
  reference_area_m2: 391.22
  angle_of_attack:              # alpha = alpha_max - slope (V - V_switch)^2 / V_scale^2 below V_switch
    alpha_max_deg: 40.0
    switch_speed_m_s: 4570.0
    slope_deg: 0.20705
    speed_scale_m_s: 340.0
  lift_coefficient: [-0.041065, 0.016292, 0.0002602]   # CL = c0 + c1 alpha + c2 alpha^2 (alpha in deg)
  drag_coefficient: [0.080505, -0.03026, 0.86495]      # CD = d0 + d1 CL + d2 CL^2

atmosphere:
  model: us76                   # us76 | exponential (then density0_kg_m3 and scale_height_m)

heat_rate_coefficient: 1.65e-4  # kQ: Qdot [W/m^2] = kQ sqrt(rho [kg/m^3]) V[m/s]^3.15

entry:
  altitude_m: 100000.0
  longitude_deg: 0.0
  latitude_deg: 0.0
  speed_m_s: 7450.0
  flight_path_deg: -0.5
  heading_deg: 0.0
  bank_deg: 0.0

target:                         # terminal conditions; the final speed is free
  altitude_m: 25000.0
  longitude_deg: 12.0
  latitude_deg: 70.0
  flight_path_deg: -10.0
  heading_deg: 90.0

flight_time_s: 1600.0

limits:
  # 1520 kW/m^2, not Table 5.1's 1500: with US76 and kQ = 1.65e-4 even full
  # lift up (bank 0) peaks at about 1513.7 kW/m^2 near t = 223 s, so 1500 is
  # infeasible; at 1520 the limit still binds on the first heat pulse as in
  # the seed (see docs/benchmark.md).
  heat_rate_W_m2: 1.52e6
  dynamic_pressure_Pa: 18000.0
  normal_load_g: 2.5
  bank_max_deg: 80.0
  bank_rate_max_deg_s: 10.0

plant:
  method: bdf                   # bdf | adams
  relative_tolerance: 1.0e-10
  absolute_tolerance: 1.0e-10   # on the dimensionless states
  output_step_s: 1.0
  altitude_floor_m: 0.0         # open-loop flights stop at the ground
  actuator_time_constant_s: 0.5 # bank actuator: rate-limited first-order lag with feed-forward

optimizer:                      # trajectory optimization (corridor optimize); see docs/scp-details.md
  objective: min-final-speed    # min-final-speed | max-final-speed | min-heat-load
  algorithm: basic              # basic | line-search | trust-region
  nodes: 200                    # N intervals (N + 1 nodes), 8 s steps
  max_iterations: 100
