# A hypersonic glide of the CAV-H class (Common Aero Vehicle, high L/D) over
# a rotating Earth, the second shipped vehicle (docs/vehicles.md). Unlike the
# RLV (Mach-free polynomial aerodynamics, 104 t, 391 m^2), this is a small
# slender glider (907 kg, 0.484 m^2, ballistic coefficient about 17 t/m^2
# at alpha 10 deg against the RLV's 0.3 t/m^2) flying Mach-dependent table
# aerodynamics, with Sutton-Graves stagnation heating on a sharp nose.
#
# Sources and choices, each stated in docs/vehicles.md:
# - mass 907.2 kg (2000 lb) and reference area 0.48387 m^2 (750 in^2), CL and
#   CD tables: T. H. Phillips, "A Common Aero Vehicle (CAV) Model,
#   Description, and Employment Guide", Schafer Corporation for AFRL and
#   AFSPC, 2003 (CAV-H), as reproduced in the open literature;
# - Sutton-Graves constant for Earth 1.7415e-4 kg^0.5/m (K. Sutton and R. A.
#   Graves, NASA TR R-376, 1971, as commonly quoted in SI units);
# - NOT from a source: the nose radius, the angle-of-attack schedule, the
#   entry state, the target, the flight time and the limits, which are
#   Corridor's choices for a feasible glide of this vehicle.
name: cav-h-glide
description: >
  CAV-H class hypersonic glide vehicle from 80 km and 6.5 km/s to a terminal
  point at 25 km altitude about 11000 km downrange, fixed flight time 2700 s.

planet:
  radius_m: 6378000.0
  gravity_m_s2: 9.81
  rotation_rate_rad_s: 7.2921159e-5

vehicle:
  mass_kg: 907.2
  reference_area_m2: 0.48387
  nose_radius_m: 0.1             # assumed (no public value found)
  angle_of_attack:
    table: ../vehicles/cav-h/alpha.csv   # alpha_deg over mach
  lift_coefficient:
    table: ../vehicles/cav-h/cl.csv      # CL over (mach, alpha_deg)
    scale: 1.0
  drag_coefficient:
    table: ../vehicles/cav-h/cd.csv      # CD over (mach, alpha_deg)
    scale: 1.0

atmosphere:
  model: us76

heat_rate:
  model: sutton-graves           # Qdot = k sqrt(rho / rn) V^3
  planet_constant: 1.7415e-4

entry:
  altitude_m: 80000.0
  longitude_deg: 0.0
  latitude_deg: 0.0
  speed_m_s: 6500.0
  flight_path_deg: -1.0
  heading_deg: 45.0
  bank_deg: 0.0

target:
  altitude_m: 25000.0
  longitude_deg: 100.0
  latitude_deg: 25.0
  flight_path_deg: -2.0
  heading_deg: 140.0

flight_time_s: 2700.0

limits:
  # Corridor's choices: above the lift-up (bank 0) peaks of this entry
  # (5.6 MW/m^2, 48 kPa, 1.1 g), so that the problem is feasible.
  heat_rate_W_m2: 6.5e6
  dynamic_pressure_Pa: 70000.0
  normal_load_g: 3.0
  bank_max_deg: 80.0
  bank_rate_max_deg_s: 10.0

plant:
  method: bdf
  relative_tolerance: 1.0e-10
  absolute_tolerance: 1.0e-10
  output_step_s: 1.0
  altitude_floor_m: 0.0
  actuator_time_constant_s: 0.5

optimizer:
  objective: min-final-speed
  algorithm: basic
  nodes: 200
  max_iterations: 100
