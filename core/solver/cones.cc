#include "core/solver/cones.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.h"

namespace corridor::socp {
namespace {

// ||v(o+1 : o+q-1)||_2.
double TailNorm(const double* v, int q) {
  double sum = 0.0;
  for (int i = 1; i < q; ++i) sum += v[i] * v[i];
  return std::sqrt(sum);
}

double TailDot(const double* u, const double* v, int q) {
  double sum = 0.0;
  for (int i = 1; i < q; ++i) sum += u[i] * v[i];
  return sum;
}

// v0^2 - ||v1||^2 computed as (v0 - ||v1||)(v0 + ||v1||) to limit cancellation.
double JNormSquared(const double* v, int q) {
  const double tail = TailNorm(v, q);
  return (v[0] - tail) * (v[0] + tail);
}

// Calls f(k, q, a_k, b_k, out_k) for every second-order cone k of `cones`
// (dimension q), with a_k, b_k and out_k pointing at that cone's block of
// the vectors a, b and out.
template <typename F>
void ForEachSocBlock(const ConeSet& cones, const Eigen::Ref<const Eigen::VectorXd>& a,
                     const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> out,
                     F&& f) {
  for (int k = 0; k < cones.num_soc(); ++k) {
    const int o = cones.soc_offset(k);
    f(k, cones.soc_dim(k), a.data() + o, b.data() + o, out.data() + o);
  }
}

}  // namespace

ConeSet::ConeSet(const Cones& cones) : nonnegative_(cones.nonnegative) {
  if (cones.nonnegative < 0) throw ApiError("Cones::nonnegative must be >= 0");
  int offset = cones.nonnegative;
  for (const int q : cones.second_order) {
    if (q < 1) throw ApiError("Cones::second_order dimensions must be >= 1");
    soc_offset_.push_back(offset);
    soc_dim_.push_back(q);
    offset += q;
  }
  dimension_ = offset;
}

void ConeSet::Allocate(NtScaling& scaling) const {
  scaling.w.setZero(dimension_);
  scaling.eta.setOnes(num_soc());
  scaling.lambda.setZero(dimension_);
}

void ConeSet::SetIdentity(Eigen::Ref<Eigen::VectorXd> v) const {
  for (int i = 0; i < nonnegative_; ++i) v(i) = 1.0;
  for (int k = 0; k < num_soc(); ++k) {
    const int o = soc_offset(k);
    v(o) = 1.0;
    for (int i = 1; i < soc_dim(k); ++i) v(o + i) = 0.0;
  }
}

void ConeSet::SetIdentityScaling(NtScaling& scaling) const {
  SetIdentity(scaling.w);
  scaling.eta.setOnes();
  SetIdentity(scaling.lambda);
}

double ConeSet::MinIdentityShift(const Eigen::Ref<const Eigen::VectorXd>& v) const {
  double shift = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < nonnegative_; ++i) shift = std::max(shift, -v(i));
  for (int k = 0; k < num_soc(); ++k) {
    const double* p = v.data() + soc_offset(k);
    shift = std::max(shift, TailNorm(p, soc_dim(k)) - p[0]);
  }
  return shift;
}

double ConeSet::MaxStep(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& d, double alpha_cap) const {
  double alpha = alpha_cap;
  for (int i = 0; i < nonnegative_; ++i) {
    if (d(i) < 0.0) alpha = std::min(alpha, -x(i) / d(i));
  }
  for (int k = 0; k < num_soc(); ++k) {
    const int q = soc_dim(k);
    const double* xp = x.data() + soc_offset(k);
    const double* dp = d.data() + soc_offset(k);
    if (q == 1) {
      if (dp[0] < 0.0) alpha = std::min(alpha, -xp[0] / dp[0]);
      continue;
    }
    // Map x to the identity with the Lorentz transformation L (L x = r e,
    // r = sqrt(x'Jx)); then x + a d in K iff e + a rho in K with rho = L d / r,
    // i.e. iff 1 + a rho0 >= a ||rho1||.
    const double r2 = JNormSquared(xp, q);
    if (!(r2 > 0.0)) return 0.0;
    const double r = std::sqrt(r2);
    const double xb0 = xp[0] / r;
    const double rho0 = (xp[0] * dp[0] - TailDot(xp, dp, q)) / r2;
    // rho1 = (d1 - xbar1 (d0 + r rho0) / (1 + xbar0)) / r with xbar1 = x1 / r.
    const double factor = (dp[0] + r * rho0) / (1.0 + xb0) / r;
    double rho1_sq = 0.0;
    for (int i = 1; i < q; ++i) {
      const double t = (dp[i] - xp[i] * factor) / r;
      rho1_sq += t * t;
    }
    const double denom = std::sqrt(rho1_sq) - rho0;
    if (denom > 0.0) alpha = std::min(alpha, 1.0 / denom);
  }
  return std::max(alpha, 0.0);
}

bool ConeSet::ComputeScaling(const Eigen::Ref<const Eigen::VectorXd>& s,
                             const Eigen::Ref<const Eigen::VectorXd>& z, NtScaling& scaling) const {
  for (int i = 0; i < nonnegative_; ++i) {
    if (!(s(i) > 0.0) || !(z(i) > 0.0)) return false;
    scaling.w(i) = std::sqrt(s(i) / z(i));
    scaling.lambda(i) = std::sqrt(s(i) * z(i));
  }
  for (int k = 0; k < num_soc(); ++k) {
    const int o = soc_offset(k);
    const int q = soc_dim(k);
    const double* sp = s.data() + o;
    const double* zp = z.data() + o;
    double* w = scaling.w.data() + o;
    const double s_res = JNormSquared(sp, q);
    const double z_res = JNormSquared(zp, q);
    if (!(s_res > 0.0) || !(z_res > 0.0) || !(sp[0] > 0.0) || !(zp[0] > 0.0)) return false;
    const double s_norm = std::sqrt(s_res);
    const double z_norm = std::sqrt(z_res);
    // Normalized points sbar = s / ||s||_J, zbar = z / ||z||_J; then
    // wbar = (sbar + J zbar) / (2 gamma) with gamma = sqrt((1 + sbar'zbar) / 2).
    double dot = sp[0] * zp[0];
    for (int i = 1; i < q; ++i) dot += sp[i] * zp[i];
    dot /= (s_norm * z_norm);
    const double gamma = std::sqrt(0.5 * (1.0 + dot));
    double tail_sq = 0.0;
    for (int i = 1; i < q; ++i) {
      w[i] = (sp[i] / s_norm - zp[i] / z_norm) / (2.0 * gamma);
      tail_sq += w[i] * w[i];
    }
    // Restore w0^2 - ||w1||^2 = 1 exactly.
    w[0] = std::sqrt(1.0 + tail_sq);
    scaling.eta(k) = std::sqrt(s_norm / z_norm);
  }
  ApplyW(scaling, z, scaling.lambda);
  // The orthant part of lambda was computed directly above; ApplyW gives the
  // same value up to rounding, which is harmless.
  return true;
}

void ConeSet::ApplyW(const NtScaling& scaling, const Eigen::Ref<const Eigen::VectorXd>& v,
                     Eigen::Ref<Eigen::VectorXd> out) const {
  for (int i = 0; i < nonnegative_; ++i) out(i) = scaling.w(i) * v(i);
  ForEachSocBlock(*this, scaling.w, v, out,
                  [&](int k, int q, const double* w, const double* vp, double* op) {
                    const double eta = scaling.eta(k);
                    const double w1v1 = TailDot(w, vp, q);
                    const double factor = vp[0] + w1v1 / (1.0 + w[0]);
                    op[0] = eta * (w[0] * vp[0] + w1v1);
                    for (int i = 1; i < q; ++i) op[i] = eta * (vp[i] + factor * w[i]);
                  });
}

void ConeSet::ApplyWInverse(const NtScaling& scaling, const Eigen::Ref<const Eigen::VectorXd>& v,
                            Eigen::Ref<Eigen::VectorXd> out) const {
  for (int i = 0; i < nonnegative_; ++i) out(i) = v(i) / scaling.w(i);
  ForEachSocBlock(*this, scaling.w, v, out,
                  [&](int k, int q, const double* w, const double* vp, double* op) {
                    const double inv_eta = 1.0 / scaling.eta(k);
                    const double w1v1 = TailDot(w, vp, q);
                    const double factor = -vp[0] + w1v1 / (1.0 + w[0]);
                    op[0] = inv_eta * (w[0] * vp[0] - w1v1);
                    for (int i = 1; i < q; ++i) op[i] = inv_eta * (vp[i] + factor * w[i]);
                  });
}

void ConeSet::ApplyWSquared(const NtScaling& scaling, const Eigen::Ref<const Eigen::VectorXd>& v,
                            Eigen::Ref<Eigen::VectorXd> out) const {
  // W^2 = eta^2 (2 w w' - J) on a cone, diag(w^2) on the orthant.
  for (int i = 0; i < nonnegative_; ++i) out(i) = scaling.w(i) * scaling.w(i) * v(i);
  ForEachSocBlock(*this, scaling.w, v, out,
                  [&](int k, int q, const double* w, const double* vp, double* op) {
                    const double eta2 = scaling.eta(k) * scaling.eta(k);
                    const double wv = w[0] * vp[0] + TailDot(w, vp, q);
                    op[0] = eta2 * (2.0 * w[0] * wv - vp[0]);
                    for (int i = 1; i < q; ++i) op[i] = eta2 * (2.0 * w[i] * wv + vp[i]);
                  });
}

void ConeSet::JordanProduct(const Eigen::Ref<const Eigen::VectorXd>& u,
                            const Eigen::Ref<const Eigen::VectorXd>& v,
                            Eigen::Ref<Eigen::VectorXd> out) const {
  for (int i = 0; i < nonnegative_; ++i) out(i) = u(i) * v(i);
  ForEachSocBlock(*this, u, v, out, [](int, int q, const double* up, const double* vp, double* op) {
    const double u0 = up[0];
    const double v0 = vp[0];
    op[0] = u0 * v0 + TailDot(up, vp, q);
    for (int i = 1; i < q; ++i) op[i] = u0 * vp[i] + v0 * up[i];
  });
}

void ConeSet::JordanDivide(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                           const Eigen::Ref<const Eigen::VectorXd>& v,
                           Eigen::Ref<Eigen::VectorXd> out) const {
  for (int i = 0; i < nonnegative_; ++i) out(i) = v(i) / lambda(i);
  ForEachSocBlock(*this, lambda, v, out,
                  [](int, int q, const double* lp, const double* vp, double* op) {
                    // lambda o x = v: x0 = (l0 v0 - l1'v1) / (l0^2 - ||l1||^2),
                    // x1 = (v1 - x0 l1) / l0.
                    const double x0 = (lp[0] * vp[0] - TailDot(lp, vp, q)) / JNormSquared(lp, q);
                    op[0] = x0;
                    for (int i = 1; i < q; ++i) op[i] = (vp[i] - x0 * lp[i]) / lp[0];
                  });
}

}  // namespace corridor::socp
