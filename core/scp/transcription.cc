#include "core/scp/transcription.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "core/common/enum_names.h"
#include "core/common/error.h"

namespace corridor::scp {

using models::Matrix7;
using models::Vector7;

namespace {

constexpr EnumName<Discretization> kDiscretizationNames[] = {
    {Discretization::kTrapezoid, "trapezoid"}, {Discretization::kExact, "exact"}};

}  // namespace

const char* ToString(Discretization discretization) {
  return NameIn(kDiscretizationNames, discretization);
}

Discretization ParseDiscretization(const std::string& name, const std::string& source,
                                   const std::string& field) {
  return ValueNamedIn(kDiscretizationNames, name, source, field);
}

int ExactSubsteps(double interval_s) {
  if (!(interval_s > 0.0) || !std::isfinite(interval_s))
    throw ApiError(fmt::format("ExactSubsteps: interval must be positive, got {} s", interval_s));
  return std::max(1, static_cast<int>(std::ceil(interval_s / kExactSubstepMaxS - 1e-9)));
}

namespace {

// x' = f(x) + e7 u with the rotation terms.
Vector7 Rate(const models::EntryModel& model, const Vector7& x, double u) {
  Vector7 f = model.Drift(x) + model.RotationTerms(x);
  f[models::kSigma] += u;
  return f;
}

}  // namespace

IntervalPropagation PropagateInterval(const models::EntryModel& model, const Vector7& x0, double u,
                                      double dt, int substeps, bool with_sensitivities) {
  if (substeps < 1) throw ApiError("PropagateInterval: substeps must be >= 1");
  const double h = dt / substeps;
  IntervalPropagation p;
  Vector7 x = x0;
  Matrix7 phi = Matrix7::Identity();
  Vector7 gam = Vector7::Zero();
  Vector7 sig = Vector7::Zero();  // d x / d dt; h = dt / substeps, dh / d dt = 1 / substeps
  const double dh = 1.0 / substeps;
  Vector7 e7 = Vector7::Zero();
  e7[models::kSigma] = 1.0;
  for (int k = 0; k < substeps; ++k) {
    const Vector7 k1 = Rate(model, x, u);
    const Vector7 x2 = x + 0.5 * h * k1;
    const Vector7 k2 = Rate(model, x2, u);
    const Vector7 x3 = x + 0.5 * h * k2;
    const Vector7 k3 = Rate(model, x3, u);
    const Vector7 x4 = x + h * k3;
    const Vector7 k4 = Rate(model, x4, u);
    if (with_sensitivities) {
      // The same stages on (Phi, Gamma): the derivative of the RK4 map.
      const Matrix7 j1 = model.Jacobian(x, true);
      const Matrix7 p1 = j1 * phi;
      const Vector7 g1 = j1 * gam + e7;
      const Matrix7 j2 = model.Jacobian(x2, true);
      const Matrix7 p2 = j2 * (phi + 0.5 * h * p1);
      const Vector7 g2 = j2 * (gam + 0.5 * h * g1) + e7;
      const Matrix7 j3 = model.Jacobian(x3, true);
      const Matrix7 p3 = j3 * (phi + 0.5 * h * p2);
      const Vector7 g3 = j3 * (gam + 0.5 * h * g2) + e7;
      const Matrix7 j4 = model.Jacobian(x4, true);
      const Matrix7 p4 = j4 * (phi + h * p3);
      const Vector7 g4 = j4 * (gam + h * g3) + e7;
      // The step's own dependence on dt enters through h in every stage.
      const Vector7 s1 = j1 * sig;
      const Vector7 s2 = j2 * (sig + 0.5 * dh * k1 + 0.5 * h * s1);
      const Vector7 s3 = j3 * (sig + 0.5 * dh * k2 + 0.5 * h * s2);
      const Vector7 s4 = j4 * (sig + dh * k3 + h * s3);
      phi += h / 6.0 * (p1 + 2.0 * p2 + 2.0 * p3 + p4);
      gam += h / 6.0 * (g1 + 2.0 * g2 + 2.0 * g3 + g4);
      sig += dh / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4) + h / 6.0 * (s1 + 2.0 * s2 + 2.0 * s3 + s4);
    }
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  p.end = x;
  if (with_sensitivities) {
    p.state_sensitivity = phi;
    p.rate_sensitivity = gam;
    p.duration_sensitivity = sig;
  }
  return p;
}

std::vector<IntervalDynamics> Discretize(const models::EntryModel& model,
                                         const std::vector<Vector7>& x,
                                         const std::vector<double>& u, double dt,
                                         const DiscretizationOptions& options) {
  if (x.size() < 2 || u.size() != x.size())
    throw ApiError("Discretize: needs 2+ nodes with one bank rate each");
  const std::size_t intervals = x.size() - 1;
  std::vector<IntervalDynamics> d(intervals);
  if (options.kind == Discretization::kExact) {
    // The intervals are independent (each from its own node), so they are
    // propagated in parallel, kExactIntervalsPerTask to a task; each writes
    // only its own d[i], so the result does not depend on the schedule.
    const int substeps = ExactSubsteps(model.scaling().TimeToSi(dt));
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, intervals, kExactIntervalsPerTask),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            const IntervalPropagation p = PropagateInterval(model, x[i], u[i], dt, substeps, true);
            d[i].from = p.state_sensitivity;
            d[i].rate_from = p.rate_sensitivity;
            d[i].duration = p.duration_sensitivity;
            d[i].affine = p.end - p.state_sensitivity * x[i] - p.rate_sensitivity * u[i];
          }
        });
    return d;
  }
  // Trapezoid: J_i and the affine part f(x^k) - J x^k (+ the rotation terms
  // when they are not linearized) at every node.
  std::vector<Matrix7> jac(x.size());
  std::vector<Vector7> rhs(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    jac[i] = model.Jacobian(x[i], options.linearize_rotation);
    rhs[i] = model.Drift(x[i]) + model.RotationTerms(x[i]) - jac[i] * x[i];
  }
  for (std::size_t i = 0; i < intervals; ++i) {
    d[i].to = Matrix7::Identity() - 0.5 * dt * jac[i + 1];
    d[i].from = Matrix7::Identity() + 0.5 * dt * jac[i];
    d[i].rate_from[models::kSigma] = 0.5 * dt;
    d[i].rate_to[models::kSigma] = 0.5 * dt;
    d[i].affine = 0.5 * dt * (rhs[i] + rhs[i + 1]);
  }
  return d;
}

bool LinearizationFinite(const std::vector<IntervalDynamics>& dynamics,
                         const std::vector<models::PathValues>& path) {
  for (const IntervalDynamics& d : dynamics) {
    if (!d.to.allFinite() || !d.from.allFinite() || !d.rate_from.allFinite() ||
        !d.rate_to.allFinite() || !d.affine.allFinite() || !d.duration.allFinite())
      return false;
  }
  for (const models::PathValues& p : path) {
    if (!std::isfinite(p.heat_rate_W_m2) || !std::isfinite(p.dynamic_pressure_Pa) ||
        !std::isfinite(p.normal_load_g) || !p.heat_rate_gradient.allFinite() ||
        !p.dynamic_pressure_gradient.allFinite() || !p.normal_load_gradient.allFinite())
      return false;
  }
  return true;
}

std::vector<Vector7> Defects(const models::EntryModel& model, const std::vector<Vector7>& x,
                             const std::vector<double>& u, double dt,
                             const DiscretizationOptions& options) {
  if (x.size() < 2 || u.size() != x.size())
    throw ApiError("Defects: needs 2+ nodes with one bank rate each");
  const std::size_t intervals = x.size() - 1;
  std::vector<Vector7> d(intervals);
  if (options.kind == Discretization::kExact) {
    const int substeps = ExactSubsteps(model.scaling().TimeToSi(dt));
    for (std::size_t i = 0; i < intervals; ++i)
      d[i] = PropagateInterval(model, x[i], u[i], dt, substeps, false).end - x[i + 1];
    return d;
  }
  Vector7 f_next = Rate(model, x[0], u[0]);
  for (std::size_t i = 0; i < intervals; ++i) {
    const Vector7 f = f_next;
    f_next = Rate(model, x[i + 1], u[i + 1]);
    d[i] = x[i] + 0.5 * dt * (f + f_next) - x[i + 1];
  }
  return d;
}

NodeVariables::NodeVariables(socp::ProblemBuilder& builder, int nodes)
    : first_(builder.AddVariables(8 * nodes)), nodes_(nodes) {}

VirtualControls::VirtualControls(socp::ProblemBuilder& builder, int nodes)
    : first_(builder.AddVariables(7 * nodes)) {}

Vector7 VirtualControlInjection(Discretization kind, const std::vector<Vector7>& nu, int i,
                                double dt) {
  const auto k = static_cast<std::size_t>(i);
  if (kind == Discretization::kExact) return dt * nu[k];
  return 0.5 * dt * (nu[k] + nu[k + 1]);
}

void AddDynamics(socp::ProblemBuilder& builder, const NodeVariables& nodes,
                 const std::vector<IntervalDynamics>& dynamics, Discretization kind, double dt,
                 const Offset& offset, const VirtualControls* virtual_controls,
                 const FreeDuration* duration) {
  const bool exact = kind == Discretization::kExact;
  if (duration && !exact) throw ApiError("AddDynamics: a free duration needs the exact kind");
  const double n = static_cast<double>(dynamics.size());
  for (std::size_t k = 0; k < dynamics.size(); ++k) {
    const int i = static_cast<int>(k);
    const IntervalDynamics& d = dynamics[k];
    // to (o_{i+1} + z_{i+1}) - from (o_i + z_i) - rate_from (w_i + v_i)
    //   - rate_to (w_{i+1} + v_{i+1}) - affine = 0, o and w the offsets.
    Vector7 constant = -d.affine;
    if (duration) constant += d.duration * duration->reference_dt;  // - Sigma (T / N - dt^k)
    if (offset.x) {
      constant += d.to * (*offset.x)[k + 1] - d.from * (*offset.x)[k];
    }
    if (offset.u) {
      constant -= d.rate_from * (*offset.u)[k];
      if (!exact) constant -= d.rate_to * (*offset.u)[k + 1];
    }
    for (int j = 0; j < 7; ++j) {
      socp::AffineExpression e(constant[j]);
      for (int l = 0; l < 7; ++l) {
        if (!exact || j == l) e.Add(nodes.state(i + 1, l), d.to(j, l));
        e.Add(nodes.state(i, l), -d.from(j, l));
      }
      if (exact || j == models::kSigma) e.Add(nodes.bank_rate(i), -d.rate_from[j]);
      if (!exact && j == models::kSigma) e.Add(nodes.bank_rate(i + 1), -d.rate_to[j]);
      if (duration) e.Add(duration->variable, -d.duration[j] / n);
      if (virtual_controls) {
        if (exact) {
          e.Add(virtual_controls->control(i, j), -dt);
        } else {
          e.Add(virtual_controls->control(i, j), -0.5 * dt);
          e.Add(virtual_controls->control(i + 1, j), -0.5 * dt);
        }
      }
      builder.AddEquality(e);
    }
  }
}

void AddPathLimits(socp::ProblemBuilder& builder, const NodeVariables& nodes, int i,
                   const models::PathValues& path, const Vector7& linearization_point,
                   const double limits[3], int slack, const Offset& offset) {
  const double values[3] = {path.heat_rate_W_m2, path.dynamic_pressure_Pa, path.normal_load_g};
  const Vector7* grads[3] = {&path.heat_rate_gradient, &path.dynamic_pressure_gradient,
                             &path.normal_load_gradient};
  // The variables measure x_i - o_i; the constraint is on o_i + z_i - x^k.
  Vector7 from = -linearization_point;
  if (offset.x) from += (*offset.x)[static_cast<std::size_t>(i)];
  for (int c = 0; c < 3; ++c) {
    const double gr = (*grads[c])[models::kR] / limits[c];
    const double gv = (*grads[c])[models::kV] / limits[c];
    socp::AffineExpression e(values[c] / limits[c] - 1.0 + gr * from[models::kR] +
                             gv * from[models::kV]);
    e.Add(nodes.state(i, models::kR), gr);
    e.Add(nodes.state(i, models::kV), gv);
    if (slack >= 0) e.Add(slack, -1.0);
    builder.AddInequality(e);
  }
}

}  // namespace corridor::scp
