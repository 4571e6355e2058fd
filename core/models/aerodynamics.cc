#include "core/models/aerodynamics.h"

#include "core/common/error.h"

namespace corridor::models {

AeroModel::AeroModel(const AeroModelParameters& parameters) : p_(parameters) {
  if (!(p_.speed_scale_m_s > 0.0)) throw ApiError("AeroModel: speed_scale_m_s must be positive");
}

AeroCoefficients AeroModel::Evaluate(double speed_m_s) const {
  AeroCoefficients out;
  double dalpha_dv = 0.0;
  if (speed_m_s > p_.switch_speed_m_s) {
    out.alpha_deg = p_.alpha_max_deg;
  } else {
    const double dv = speed_m_s - p_.switch_speed_m_s;
    const double s2 = p_.speed_scale_m_s * p_.speed_scale_m_s;
    out.alpha_deg = p_.alpha_max_deg - p_.alpha_slope_deg * dv * dv / s2;
    dalpha_dv = -2.0 * p_.alpha_slope_deg * dv / s2;
  }
  const double a = out.alpha_deg;
  out.lift = p_.lift[0] + p_.lift[1] * a + p_.lift[2] * a * a;
  const double dcl_dalpha = p_.lift[1] + 2.0 * p_.lift[2] * a;
  out.drag = p_.drag[0] + p_.drag[1] * out.lift + p_.drag[2] * out.lift * out.lift;
  const double dcd_dcl = p_.drag[1] + 2.0 * p_.drag[2] * out.lift;
  out.lift_speed_gradient = dcl_dalpha * dalpha_dv;
  out.drag_speed_gradient = dcd_dcl * out.lift_speed_gradient;
  return out;
}

}  // namespace corridor::models
