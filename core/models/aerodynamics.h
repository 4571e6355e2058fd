#pragma once
// Vehicle aerodynamics: a speed-scheduled angle of attack and polynomial lift
// and drag fits (Wang 2018, section 5.6, the benchmark RLV).
//
//   alpha(V) = alpha_max                                     for V > V_switch
//            = alpha_max - slope (V - V_switch)^2 / V_scale^2  otherwise
//   CL = l0 + l1 alpha + l2 alpha^2        (alpha in degrees)
//   CD = d0 + d1 CL + d2 CL^2
//
// The model is pure and thread-safe; derivatives with respect to speed are
// returned for the optimizer's linearization.

namespace corridor::models {

struct AeroCoefficients {
  double alpha_deg = 0.0;
  double lift = 0.0;                 // CL
  double drag = 0.0;                 // CD
  double lift_speed_gradient = 0.0;  // dCL/dV, per (m/s)
  double drag_speed_gradient = 0.0;  // dCD/dV, per (m/s)
};

struct AeroModelParameters {
  double alpha_max_deg = 40.0;
  double switch_speed_m_s = 4570.0;
  double alpha_slope_deg = 0.20705;
  double speed_scale_m_s = 340.0;
  double lift[3] = {-0.041065, 0.016292, 0.0002602};
  double drag[3] = {0.080505, -0.03026, 0.86495};
};

class AeroModel {
 public:
  AeroModel() = default;
  explicit AeroModel(const AeroModelParameters& parameters);
  // Coefficients at Earth-relative speed `speed_m_s`.
  AeroCoefficients Evaluate(double speed_m_s) const;
  const AeroModelParameters& parameters() const { return p_; }

 private:
  AeroModelParameters p_;
};

// Mass properties and reference area.
struct Vehicle {
  double mass_kg = 104305.0;
  double reference_area_m2 = 391.22;
  AeroModel aero;
};

}  // namespace corridor::models
