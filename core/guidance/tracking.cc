#include "core/guidance/tracking.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/solver/cbf.h"

#include <filesystem>

namespace corridor::guidance {

using models::kDegToRad;
using models::Vector7;

void TrackingSettings::Validate() const {
  if (!(terminal_weight >= 0.0) || !(state_weight >= 0.0) || !(bank_state_weight >= 0.0) ||
      !(control_weight > 0.0)) {
    throw ApiError("TrackingSettings: weights must be >= 0 (control_weight > 0)");
  }
  for (double e : error_tolerance) {
    if (!(e > 0.0)) throw ApiError("TrackingSettings: error_tolerance entries must be positive");
  }
  if (!(bank_error_max_deg > 0.0))
    throw ApiError("TrackingSettings: bank_error_max_deg must be positive");
  for (double margin :
       {path_margin.heat_rate, path_margin.dynamic_pressure, path_margin.normal_load}) {
    if (!(margin >= 0.0 && margin < 1.0))
      throw ApiError("TrackingSettings: path_margin entries must be in [0, 1)");
  }
  if (!(path_slack_weight > 0.0))
    throw ApiError("TrackingSettings: path_slack_weight must be positive");
  solver.Validate();
}

scp::NodeTrajectory Resample(const scp::NodeTrajectory& reference, double t0_s, double tf_s,
                             int intervals) {
  if (reference.size() < 2 || intervals < 1)
    throw ApiError("Resample: needs 2+ nodes and 1+ intervals");
  scp::NodeTrajectory out;
  const double dt = (tf_s - t0_s) / intervals;
  std::size_t k = 0;
  for (int i = 0; i <= intervals; ++i) {
    const double t = i == intervals ? tf_s : t0_s + dt * i;
    while (k + 2 < reference.size() && reference.time_s[k + 1] < t) ++k;
    const double ta = reference.time_s[k], tb = reference.time_s[k + 1];
    const double w = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
    out.time_s.push_back(t);
    out.x.push_back(reference.x[k] + w * (reference.x[k + 1] - reference.x[k]));
    out.u.push_back(reference.u[k] + w * (reference.u[k + 1] - reference.u[k]));
  }
  return out;
}

TrackingResult SolveTracking(const models::EntryModel& model, const scp::NodeTrajectory& ref,
                             const Vector7& x_now, const mission::Limits& limits,
                             const TrackingSettings& settings,
                             const scp::NodeTrajectory* linearization) {
  const models::Scaling& s = model.scaling();
  const int nodes = static_cast<int>(ref.size());
  const int m = nodes - 1;
  if (m < 1) throw ApiError("SolveTracking: the reference needs at least two nodes");
  // The trajectory the error dynamics and path constraints are linearized
  // about: the reference itself, or the given one (on the same grid). The
  // cost and the error bounds always measure the distance to the reference,
  // through the offsets lin - ref.
  const scp::NodeTrajectory& lin = linearization ? *linearization : ref;
  if (lin.size() != ref.size()) {
    throw ApiError("SolveTracking: the linearization trajectory must be on the reference's grid");
  }
  std::vector<Vector7> off(static_cast<std::size_t>(nodes));
  std::vector<double> uoff(static_cast<std::size_t>(nodes));
  for (std::size_t k = 0; k < off.size(); ++k) {
    off[k] = lin.x[k] - ref.x[k];
    uoff[k] = lin.u[k] - ref.u[k];
  }
  const double dt = s.TimeToScaled(ref.time_s[1] - ref.time_s[0]);
  // Variables: dx_i (7), du_i (1), running-cost epigraphs c_i, terminal c_T.
  auto DX = [&](int i, int j) { return 7 * i + j; };
  auto DU = [&](int i) { return 7 * nodes + i; };
  auto C = [&](int i) { return 8 * nodes + i; };
  const int CT = 9 * nodes;
  auto SL = [&](int i) { return 9 * nodes + 1 + i; };  // path-constraint slack
  const int n = 10 * nodes + 1;
  std::vector<Eigen::Triplet<double, int>> a, g;
  std::vector<double> b, h;
  int arow = 0, grow = 0;
  // Initial error.
  const Vector7 e0 = x_now - lin.x[0];
  for (int j = 0; j < 7; ++j) {
    a.emplace_back(arow++, DX(0, j), 1.0);
    b.push_back(e0[j]);
  }
  // Error dynamics with the reference's trapezoidal defect d_i:
  // dx_{i+1} - dx_i - dt/2 (A_i dx_i + A_{i+1} dx_{i+1} + B du_i + B du_{i+1}) = -d_i,
  // d_i = x_r,i+1 - x_r,i - dt/2 (f_i + f_{i+1}).
  std::vector<models::Matrix7> jac(static_cast<std::size_t>(nodes));
  std::vector<Vector7> f(static_cast<std::size_t>(nodes));
  for (int i = 0; i < nodes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    jac[k] = model.Jacobian(lin.x[k], true);
    f[k] = model.Drift(lin.x[k]) + model.RotationTerms(lin.x[k]);
    f[k][models::kSigma] += lin.u[k];
  }
  for (int i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vector7 defect = lin.x[k + 1] - lin.x[k] - 0.5 * dt * (f[k] + f[k + 1]);
    for (int j = 0; j < 7; ++j) {
      for (int l = 0; l < 7; ++l) {
        a.emplace_back(arow, DX(i, l), -(j == l ? 1.0 : 0.0) - 0.5 * dt * jac[k](j, l));
        a.emplace_back(arow, DX(i + 1, l), (j == l ? 1.0 : 0.0) - 0.5 * dt * jac[k + 1](j, l));
      }
      if (j == models::kSigma) {
        a.emplace_back(arow, DU(i), -0.5 * dt);
        a.emplace_back(arow, DU(i + 1), -0.5 * dt);
      }
      b.push_back(-defect[j]);
      ++arow;
    }
  }
  // Orthant rows.
  auto le = [&](std::initializer_list<std::pair<int, double>> terms, double rhs) {
    for (const auto& [col, v] : terms) g.emplace_back(grow, col, v);
    h.push_back(rhs);
    ++grow;
  };
  const double lim[3] = {limits.heat_rate_W_m2 * (1.0 - settings.path_margin.heat_rate),
                         limits.dynamic_pressure_Pa * (1.0 - settings.path_margin.dynamic_pressure),
                         limits.normal_load_g * (1.0 - settings.path_margin.normal_load)};
  const double sigma_max = limits.bank_max_deg * kDegToRad;
  const double rate_max = limits.bank_rate_max_deg_s * kDegToRad * s.time_s();
  const double bank_error_max = settings.bank_error_max_deg * kDegToRad;
  for (int i = 0; i < nodes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const models::PathValues p = model.Path(lin.x[k]);
    const double values[3] = {p.heat_rate_W_m2, p.dynamic_pressure_Pa, p.normal_load_g};
    const Vector7* grads[3] = {&p.heat_rate_gradient, &p.dynamic_pressure_gradient,
                               &p.normal_load_gradient};
    for (int c = 0; c < 3; ++c) {
      le({{DX(i, models::kR), (*grads[c])[models::kR] / lim[c]},
          {DX(i, models::kV), (*grads[c])[models::kV] / lim[c]},
          {SL(i), -1.0}},
         1.0 - values[c] / lim[c]);
    }
    le({{SL(i), -1.0}}, 0.0);
    le({{DX(i, models::kSigma), 1.0}}, bank_error_max - off[k][models::kSigma]);
    le({{DX(i, models::kSigma), -1.0}}, bank_error_max + off[k][models::kSigma]);
    le({{DX(i, models::kSigma), 1.0}}, sigma_max - lin.x[k][models::kSigma]);
    le({{DX(i, models::kSigma), -1.0}}, sigma_max + lin.x[k][models::kSigma]);
    // The bank stays on the reference's side of zero (see TrackingSettings);
    // the first node is the measured state and is left free.
    if (settings.keep_reference_bank_sign && i > 0) {
      if (ref.x[k][models::kSigma] >= 0.0) {
        le({{DX(i, models::kSigma), -1.0}}, lin.x[k][models::kSigma]);
      } else {
        le({{DX(i, models::kSigma), 1.0}}, -lin.x[k][models::kSigma]);
      }
    }
    le({{DU(i), 1.0}}, rate_max - lin.u[k]);
    le({{DU(i), -1.0}}, rate_max + lin.u[k]);
  }
  const int orthant = grow;
  std::vector<int> socs;
  auto cone_row = [&](std::initializer_list<std::pair<int, double>> terms, double rhs) {
    for (const auto& [col, v] : terms) g.emplace_back(grow, col, -v);
    h.push_back(rhs);
    ++grow;
  };
  Vector7 eps;
  for (int j = 0; j < 7; ++j) {
    eps[j] = j == 0 ? settings.error_tolerance[0] / s.length_m()
                    : (j == 3 ? settings.error_tolerance[3] / s.speed_m_s()
                              : settings.error_tolerance[static_cast<std::size_t>(j)] * kDegToRad);
  }
  // State-error tolerance ||dx_i ./ eps|| <= 1 on the six flight states (not
  // at the fixed first node).
  for (int i = 1; i < nodes; ++i) {
    cone_row({}, 1.0);
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < 6; ++j) cone_row({{DX(i, j), 1.0 / eps[j]}}, off[k][j] / eps[j]);
    socs.push_back(7);
  }
  // Running costs: c_i >= w dt (Q |dx_i|^2 + R du_i^2), as
  // ||(c_i - 1, 2 sqrt(w dt Q) dx_i, 2 sqrt(w dt R) du_i)|| <= c_i + 1.
  for (int i = 0; i < nodes; ++i) {
    const double w = (i == 0 || i == m ? 0.5 : 1.0) * dt;
    const double sq = 2.0 * std::sqrt(w * settings.state_weight);
    const double sb = 2.0 * std::sqrt(w * settings.bank_state_weight);
    // The bank-rate error is weighted in rad/s (the scaled rate divided by
    // the time unit), the states in the optimizer's dimensionless units.
    const double sr = 2.0 * std::sqrt(w * settings.control_weight) / s.time_s();
    cone_row({{C(i), 1.0}}, 1.0);
    cone_row({{C(i), 1.0}}, -1.0);
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < 7; ++j) {
      const double weight = j == models::kSigma ? sb : sq;
      cone_row({{DX(i, j), weight}}, weight * off[k][j]);
    }
    cone_row({{DU(i), sr}}, sr * uoff[k]);
    socs.push_back(10);
  }
  // Terminal cost c_T >= P |dx_M|^2.
  {
    const double sp = 2.0 * std::sqrt(settings.terminal_weight);
    cone_row({{CT, 1.0}}, 1.0);
    cone_row({{CT, 1.0}}, -1.0);
    for (int j = 0; j < 7; ++j) cone_row({{DX(m, j), sp}}, sp * off.back()[j]);
    socs.push_back(9);
  }
  socp::Problem prob;
  prob.c = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < nodes; ++i) prob.c[C(i)] = 1.0;
  prob.c[CT] = 1.0;
  for (int i = 0; i < nodes; ++i) prob.c[SL(i)] = settings.path_slack_weight;
  prob.A.resize(arow, n);
  prob.A.setFromTriplets(a.begin(), a.end());
  prob.b = Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
  prob.G.resize(grow, n);
  prob.G.setFromTriplets(g.begin(), g.end());
  prob.h = Eigen::Map<const Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
  prob.cones.nonnegative = orthant;
  prob.cones.second_order = socs;

  TrackingResult out;
  const socp::Result r = socp::Solve(prob, settings.solver);
  if (!settings.export_directory.empty() && r.status != socp::Status::kOptimal) {
    std::filesystem::create_directories(settings.export_directory);
    socp::WriteCbfFile(
        socp::FromProblem(prob),
        fmt::format("{}/tracking_t{:07.1f}.cbf", settings.export_directory, ref.time_s[0]));
  }
  out.status = r.status;
  out.iterations = r.iterations;
  out.solve_time_s = r.setup_time_s + r.solve_time_s;
  out.usable = scp::UsableSolution(r) && r.x.size() == n;
  if (!out.usable) return out;
  out.plan = lin;
  for (int i = 0; i < nodes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int j = 0; j < 7; ++j) out.plan.x[k][j] += r.x[DX(i, j)];
    out.plan.u[k] += r.x[DU(i)];
  }
  return out;
}

}  // namespace corridor::guidance
