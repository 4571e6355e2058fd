#include "core/scp/scp.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/common/enum_names.h"
#include "core/common/error.h"
#include "core/plant/plant.h"
#include "core/scp/settings_ranges.h"
#include "core/scp/units.h"
#include "core/solver/cbf.h"
#include "core/solver/problem_builder.h"

namespace corridor::scp {

using models::kDegToRad;
using models::kRadToDeg;
using models::Matrix7;
using models::Vector7;

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

using detail::kHeatObjectiveScale;
using detail::kTerminalStates;
using detail::ToScaledPerState;
using detail::ToSiPerState;

// A candidate solution of the transcription: states, controls and the
// algorithm's extra variables (slacks or virtual controls).
struct Iterate {
  std::vector<Vector7> x;
  std::vector<double> u;
  std::vector<double> slack;  // line search: s_i
  std::vector<Vector7> nu;    // trust region: virtual controls
  std::vector<double> eta;    // trust region: ||nu_i|| bounds

  Iterate Axpy(double alpha, const Iterate& to) const {  // this + alpha (to - this)
    Iterate r = *this;
    for (std::size_t i = 0; i < x.size(); ++i) {
      r.x[i] += alpha * (to.x[i] - x[i]);
      r.u[i] += alpha * (to.u[i] - u[i]);
      if (!slack.empty()) r.slack[i] += alpha * (to.slack[i] - slack[i]);
      if (!nu.empty()) {
        r.nu[i] += alpha * (to.nu[i] - nu[i]);
        r.eta[i] += alpha * (to.eta[i] - eta[i]);
      }
    }
    return r;
  }
};

// Builds the SOCP subproblem about a reference and evaluates merit functions.
class Transcription {
 public:
  Transcription(const models::EntryModel& model, const ScpProblem& problem,
                const ScpSettings& settings)
      : model_(model), problem_(problem), settings_(settings), s_(model.scaling()) {
    n_ = settings.intervals;
    nodes_ = n_ + 1;
    dt_ = s_.TimeToScaled(problem.final_time_s - problem.initial_time_s) / n_;
    discretization_.kind = settings.discretization;
    discretization_.linearize_rotation = false;
    proximal_ = settings.algorithm == Algorithm::kBasic && settings.proximal_weight > 0.0;
    elastic_ = problem.elastic_weight > 0.0;
    penalty_ =
        settings.algorithm == Algorithm::kTrustRegion && settings.terminal_penalty && !elastic_;
    terminal_weight_ = penalty_ ? settings.terminal_penalty_weight : settings.merit_terminal_weight;
    target_[0] = s_.RadiusFromAltitude(problem.target.altitude_m);
    target_[1] = problem.target.longitude_deg * kDegToRad;
    target_[2] = problem.target.latitude_deg * kDegToRad;
    target_[3] = problem.target.flight_path_deg * kDegToRad;
    target_[4] = problem.target.heading_deg * kDegToRad;
    limits_[0] = problem.limits.heat_rate_W_m2;
    limits_[1] = problem.limits.dynamic_pressure_Pa;
    limits_[2] = problem.limits.normal_load_g;
    reach_ = ToScaledPerState(settings.algorithm == Algorithm::kTrustRegion
                                  ? settings.initial_trust_region
                                  : settings.trust_region,
                              s_);
    tolerance_ = ToScaledPerState(settings.Tolerance(), s_);
  }

  int nodes() const { return nodes_; }
  double dt() const { return dt_; }
  // Whether the last Build() imposed the exact terminal conditions.
  bool terminal_exact() const { return terminal_exact_; }

  // Linearizes about `ref`: its interval models and the path values and
  // gradients at its nodes, kept for Build() and the merit functions. Returns
  // false when any of them is not finite; Build() must then not be called.
  bool Linearize(const Iterate& ref) {
    const models::EnvironmentDispersion nominal;
    dynamics_ = Discretize(model_, ref.x, ref.u, dt_, discretization_);
    path_.resize(static_cast<std::size_t>(nodes_));
    path_point_ = ref.x;
    for (int i = 0; i < nodes_; ++i)
      path_[static_cast<std::size_t>(i)] = model_.Path(ref.x[static_cast<std::size_t>(i)], nominal);
    return LinearizationFinite(dynamics_, path_);
  }

  // The subproblem about `ref`, which must be the argument of the last
  // Linearize() (and that call must have returned true), with trust region
  // `delta` (dimensionless, per state) for the basic and trust-region
  // algorithms.
  //
  // Variables, in this order: the node variables (NodeVariables), the
  // algorithm's extras (line search: s_i and t_s; trust region: nu_i, eta_i
  // and t_eta), t_u (the epigraph of ||u||_2) and, in elastic mode, e_t (5
  // terminal elastics) and the path elastics. The proximal term (basic
  // algorithm with a proximal weight) is the problem's quadratic diagonal.
  socp::Problem Build(const Iterate& ref, const Vector7& delta) {
    socp::ProblemBuilder b;
    vars_.emplace(b, nodes_);
    const NodeVariables& v = *vars_;
    const bool line_search = settings_.algorithm == Algorithm::kLineSearch;
    const bool trust_region = settings_.algorithm == Algorithm::kTrustRegion;
    if (line_search) {
      slack_ = b.AddVariables(nodes_);
      slack_norm_ = b.AddVariables(1);
    }
    if (trust_region) {
      virtual_.emplace(b, nodes_);
      eta_ = b.AddVariables(nodes_);
      eta_norm_ = b.AddVariables(1);
    }
    rate_norm_ = b.AddVariables(1);
    if (elastic_ || penalty_) terminal_elastic_ = b.AddVariables(5);
    if (elastic_) {
      path_elastic_ = b.AddVariables(nodes_);
    }
    auto var = [](int index, double coefficient) {
      return socp::AffineExpression::Variable(index, coefficient);
    };
    // Initial state (7) and terminal conditions (5).
    for (int j = 0; j < 7; ++j)
      b.AddEquality(var(v.state(0, j), 1.0) - socp::AffineExpression(problem_.initial_state[j]));
    // While the reference is farther from a terminal condition than its reach
    // (0.3 of the trust region, times the reach scale), the condition is moved
    // to the edge of that reach (terminal continuation), so the subproblem
    // stays feasible; once within reach the exact condition applies.
    terminal_exact_ = true;
    for (int t = 0; t < 5; ++t) {
      const int j = kTerminalStates[t];
      const double reach = 0.3 * terminal_reach_scale_ * (line_search ? reach_[j] : delta[j]);
      const double from = ref.x.back()[j];
      const double goal = settings_.terminal_continuation && !penalty_
                              ? std::clamp(target_[t], from - reach, from + reach)
                              : target_[t];
      if (goal != target_[t]) terminal_exact_ = false;
      terminal_goal_[t] = goal;
      // Elastic or penalized: |x_N,j - goal| <= tol_j e_t below, with the
      // orthant rows.
      if (elastic_ || penalty_) continue;
      b.AddEquality(var(v.state(n_, j), 1.0) - socp::AffineExpression(goal));
    }
    // The dynamics (5.49 or the exact discretization), relaxed by the
    // virtual controls (5.78) for the trust-region algorithm.
    AddDynamics(b, v, dynamics_, discretization_.kind, dt_, {},
                trust_region ? &*virtual_ : nullptr);
    // Orthant rows: sum(terms) <= rhs.
    auto le = [&](std::initializer_list<std::pair<int, double>> terms, double rhs) {
      socp::AffineExpression e(-rhs);
      for (const auto& [col, c] : terms) e.Add(col, c);
      b.AddInequality(e);
    };
    const detail::NodeBounds bounds = detail::NodeBoundsOf(problem_, settings_, s_);
    const bool box_trust = !line_search;
    for (int i = 0; i < nodes_; ++i) {
      const Vector7& xk = ref.x[static_cast<std::size_t>(i)];
      // Linearized path constraints (5.45), normalized by their limits.
      AddPathLimits(b, v, i, path_[static_cast<std::size_t>(i)], xk, limits_,
                    elastic_ ? path_elastic_ + i : -1);
      if (elastic_) le({{path_elastic_ + i, -1.0}}, 0.0);
      // Bank limits and the state bounds (5.43).
      detail::AddBankAndRadiusBounds(b, v, i, bounds);
      detail::AddSpeedAndFlightPathBounds(b, v, i, bounds);
      if (box_trust) {  // (5.46) componentwise
        for (int j = 0; j < 7; ++j) {
          le({{v.state(i, j), 1.0}}, xk[j] + delta[j]);
          le({{v.state(i, j), -1.0}}, -xk[j] + delta[j]);
        }
      }
    }
    if (problem_.limits.bank_acceleration_max_deg_s2) {
      const double accel =
          *problem_.limits.bank_acceleration_max_deg_s2 * kDegToRad * s_.time_s() * s_.time_s();
      for (int i = 0; i < n_; ++i) {
        le({{v.bank_rate(i + 1), 1.0}, {v.bank_rate(i), -1.0}}, accel * dt_);
        le({{v.bank_rate(i + 1), -1.0}, {v.bank_rate(i), 1.0}}, accel * dt_);
      }
    }
    if (elastic_ || penalty_) {
      // e_t in units of the convergence tolerance: |x_N,j - goal| <= tol_j e_t.
      for (int t = 0; t < 5; ++t) {
        const int j = kTerminalStates[t];
        le({{v.state(n_, j), 1.0}, {terminal_elastic_ + t, -tolerance_[j]}}, terminal_goal_[t]);
        le({{v.state(n_, j), -1.0}, {terminal_elastic_ + t, -tolerance_[j]}}, -terminal_goal_[t]);
      }
    }
    // Second-order cones, entry by entry: constant + sum(terms).
    auto entry = [](double constant, std::initializer_list<std::pair<int, double>> terms) {
      socp::AffineExpression e(constant);
      for (const auto& [col, c] : terms) e.Add(col, c);
      return e;
    };
    if (line_search) {
      // ||x_i - x_i^k||^2 <= s_i.
      detail::AddSquaredDistanceCones(b, v, ref.x, Vector7::Ones(), slack_, nodes_);
      std::vector<socp::AffineExpression> cone{entry(0.0, {{slack_norm_, 1.0}})};  // ||s|| <= t_s
      for (int i = 0; i < nodes_; ++i) cone.push_back(entry(0.0, {{slack_ + i, 1.0}}));
      b.AddSecondOrderCone(cone);
    }
    if (trust_region) {
      for (int i = 0; i < nodes_; ++i) {  // ||nu_i|| <= eta_i
        std::vector<socp::AffineExpression> cone{entry(0.0, {{eta_ + i, 1.0}})};
        for (int j = 0; j < 7; ++j) cone.push_back(entry(0.0, {{virtual_->control(i, j), 1.0}}));
        b.AddSecondOrderCone(cone);
      }
      std::vector<socp::AffineExpression> cone{entry(0.0, {{eta_norm_, 1.0}})};  // ||eta|| <= t_eta
      for (int i = 0; i < nodes_; ++i) cone.push_back(entry(0.0, {{eta_ + i, 1.0}}));
      b.AddSecondOrderCone(cone);
    }
    if (proximal_) {  // w_p ||(x_i - x_i^k) ./ delta||^2
      detail::AddSquaredDistanceTerms(b, v, ref.x, delta, proximal_weight_, nodes_);
    }
    {
      // ||u||_2 <= t_u (always present so the sparsity pattern is fixed).
      std::vector<socp::AffineExpression> cone{entry(0.0, {{rate_norm_, 1.0}})};
      for (int i = 0; i < nodes_; ++i) cone.push_back(entry(0.0, {{v.bank_rate(i), 1.0}}));
      b.AddSecondOrderCone(cone);
    }
    // The objective; every coefficient is listed every time (pattern and
    // vector sizes fixed).
    socp::AffineExpression objective;
    objective.Add(rate_norm_, settings_.control_regularization);
    switch (settings_.objective) {
      case Objective::kMinFinalSpeed:
        objective.Add(v.state(n_, models::kV), 1.0);
        break;
      case Objective::kMaxFinalSpeed:
        objective.Add(v.state(n_, models::kV), -1.0);
        break;
      case Objective::kMinHeatLoad: {
        // Trapezoid of the linearized heat rate (kW/m^2) over dimensionless time.
        for (int i = 0; i < nodes_; ++i) {
          const double w = (i == 0 || i == n_ ? 0.5 : 1.0) * dt_ * kHeatObjectiveScale / 1e3;
          const models::PathValues& p = path_[static_cast<std::size_t>(i)];
          const Vector7& xk = ref.x[static_cast<std::size_t>(i)];
          objective.Add(v.state(i, models::kR), w * p.heat_rate_gradient[models::kR]);
          objective.Add(v.state(i, models::kV), w * p.heat_rate_gradient[models::kV]);
          objective += w * (p.heat_rate_W_m2 - p.heat_rate_gradient[models::kR] * xk[models::kR] -
                            p.heat_rate_gradient[models::kV] * xk[models::kV]);
        }
        break;
      }
    }
    if (elastic_) {
      for (int t = 0; t < 5; ++t) objective.Add(terminal_elastic_ + t, problem_.elastic_weight);
      for (int i = 0; i < nodes_; ++i)
        objective.Add(path_elastic_ + i, 1e3 * problem_.elastic_weight);
    }
    if (penalty_) {  // mu_T sum_j |x_N,j - target_j| = mu_T sum_j tol_j e_j
      for (int t = 0; t < 5; ++t)
        objective.Add(terminal_elastic_ + t, terminal_weight_ * tolerance_[kTerminalStates[t]]);
    }
    if (line_search) objective.Add(slack_norm_, settings_.slack_weight);
    if (trust_region) objective.Add(eta_norm_, settings_.virtual_control_weight);
    b.AddObjective(objective);
    return b.Build();
  }
  Iterate Extract(const Eigen::VectorXd& y) const {
    Iterate it;
    it.x.resize(static_cast<std::size_t>(nodes_));
    it.u.resize(static_cast<std::size_t>(nodes_));
    for (int i = 0; i < nodes_; ++i) {
      for (int j = 0; j < 7; ++j) it.x[static_cast<std::size_t>(i)][j] = y[vars_->state(i, j)];
      it.u[static_cast<std::size_t>(i)] = y[vars_->bank_rate(i)];
    }
    if (settings_.algorithm == Algorithm::kLineSearch) {
      it.slack.resize(static_cast<std::size_t>(nodes_));
      for (int i = 0; i < nodes_; ++i) it.slack[static_cast<std::size_t>(i)] = y[slack_ + i];
    }
    if (settings_.algorithm == Algorithm::kTrustRegion) {
      it.nu.resize(static_cast<std::size_t>(nodes_));
      it.eta.resize(static_cast<std::size_t>(nodes_));
      for (int i = 0; i < nodes_; ++i) {
        for (int j = 0; j < 7; ++j)
          it.nu[static_cast<std::size_t>(i)][j] = y[virtual_->control(i, j)];
        it.eta[static_cast<std::size_t>(i)] = y[eta_ + i];
      }
    }
    return it;
  }

  // Completes an iterate with the extras the algorithm needs (zeros).
  void Complete(Iterate& it) const {
    const auto n = static_cast<std::size_t>(nodes_);
    if (settings_.algorithm == Algorithm::kLineSearch && it.slack.empty()) it.slack.assign(n, 0.0);
    if (settings_.algorithm == Algorithm::kTrustRegion && it.nu.empty()) {
      it.nu.assign(n, Vector7::Zero());
      it.eta.assign(n, 0.0);
    }
  }

  // The nonlinear objective in the SOCP's dimensionless units (5.71, 5.84),
  // without the virtual-control penalty (MeritTerms).
  double Objective(const Iterate& z) const {
    const double j = settings_.objective == Objective::kMinHeatLoad
                         ? HeatLoadSeedUnits(z) * kHeatObjectiveScale
                         : FinalSpeedObjective(z);
    return j + ObjectiveExtras(z);
  }

  // The final-speed objectives (+-V_N), linear in the state and so their own
  // linearization.
  double FinalSpeedObjective(const Iterate& z) const {
    return settings_.objective == Objective::kMaxFinalSpeed ? -z.x.back()[models::kV]
                                                            : z.x.back()[models::kV];
  }

  // The subproblem's linearized objective (5.80) about the reference of the
  // last Build(), without the virtual-control penalty and the proximal term.
  double LinearizedObjective(const Iterate& z) const {
    if (settings_.objective != Objective::kMinHeatLoad)
      return FinalSpeedObjective(z) + ObjectiveExtras(z);
    double j = 0.0;
    for (int i = 0; i < nodes_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double w = (i == 0 || i == n_ ? 0.5 : 1.0) * dt_ * kHeatObjectiveScale / 1e3;
      const models::PathValues& p = path_[k];
      j += w *
           (p.heat_rate_W_m2 +
            p.heat_rate_gradient[models::kR] * (z.x[k][models::kR] - path_point_[k][models::kR]) +
            p.heat_rate_gradient[models::kV] * (z.x[k][models::kV] - path_point_[k][models::kV]));
    }
    return j + ObjectiveExtras(z);
  }

  // The terms of the actual merit (5.70, 5.82).
  MeritTerms Terms(const Iterate& z) const {
    MeritTerms t;
    t.objective = Objective(z);
    t.virtual_control_norm = Norm2(z.eta);
    t.dynamics_l1 = Defects(z).first;
    t.path_l1 = PathViolation(z);
    t.terminal_l1 = TerminalError(z);
    return t;
  }

  // The terms of the predicted merit (5.83) about the reference of the last
  // Build(): the linearized objective, the violation of the linearized
  // dynamics (5.78) with z's own virtual controls, and of the linearized path
  // constraints (5.67).
  MeritTerms ModelTerms(const Iterate& z) const {
    MeritTerms t;
    t.objective = LinearizedObjective(z);
    t.virtual_control_norm = Norm2(z.eta);
    const bool trust_region = !z.nu.empty();
    for (int i = 0; i < n_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const IntervalDynamics& d = dynamics_[k];
      Vector7 h = d.to * z.x[k + 1] - d.from * z.x[k] - d.rate_from * z.u[k] -
                  d.rate_to * z.u[k + 1] - d.affine;
      if (trust_region) h -= VirtualControlInjection(discretization_.kind, z.nu, i, dt_);
      t.dynamics_l1 += h.lpNorm<1>();
    }
    for (int i = 0; i < nodes_; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const models::PathValues& p = path_[k];
      const Vector7 dx = z.x[k] - path_point_[k];
      t.path_l1 +=
          std::max(0.0, (p.heat_rate_W_m2 + p.heat_rate_gradient.dot(dx)) / limits_[0] - 1.0) +
          std::max(0.0, (p.dynamic_pressure_Pa + p.dynamic_pressure_gradient.dot(dx)) / limits_[1] -
                            1.0) +
          std::max(0.0, (p.normal_load_g + p.normal_load_gradient.dot(dx)) / limits_[2] - 1.0);
    }
    t.terminal_l1 = TerminalError(z);
    return t;
  }

  // The predicted merit (5.83) about the reference of the last Build().
  double ModelMerit(const Iterate& z) const {
    return MeritValue(ModelTerms(z), settings_, terminal_weight_);
  }

  // Whether the subproblems penalize the terminal conditions
  // (ScpSettings::terminal_penalty), and with which weight.
  bool terminal_penalty() const { return penalty_; }
  double terminal_weight() const { return terminal_weight_; }
  void set_terminal_weight(double w) { terminal_weight_ = w; }

  // Whether z's final node meets every terminal condition within the
  // convergence tolerance.
  bool TerminalMet(const Iterate& z) const {
    for (int t = 0; t < 5; ++t) {
      const int j = kTerminalStates[t];
      if (!(std::abs(z.x.back()[j] - target_[t]) <= tolerance_[j])) return false;
    }
    return true;
  }

  double HeatLoadSeedUnits(const Iterate& z) const {
    double q = 0.0;
    for (int i = 0; i < nodes_; ++i) {
      const double w = (i == 0 || i == n_) ? 0.5 : 1.0;
      q += w * model_.Path(z.x[static_cast<std::size_t>(i)]).heat_rate_W_m2 / 1e3 * dt_;
    }
    return q;
  }

  // Sum over intervals of ||h_i||_1 (5.72) and the largest |h_i| component.
  std::pair<double, double> Defects(const Iterate& z) const {
    double sum = 0.0, worst = 0.0;
    for (const Vector7& hvec : scp::Defects(model_, z.x, z.u, dt_, discretization_)) {
      sum += hvec.lpNorm<1>();
      worst = std::max(worst, hvec.lpNorm<Eigen::Infinity>());
    }
    return {sum, worst};
  }

  // Sum over nodes of ||g_i^+||_1 (5.73), normalized by the limits.
  double PathViolation(const Iterate& z) const {
    double sum = 0.0;
    for (const Vector7& x : z.x) {
      const models::PathValues p = model_.Path(x);
      sum += std::max(0.0, p.heat_rate_W_m2 / limits_[0] - 1.0) +
             std::max(0.0, p.dynamic_pressure_Pa / limits_[1] - 1.0) +
             std::max(0.0, p.normal_load_g / limits_[2] - 1.0);
    }
    return sum;
  }

  // l1 distance of the final node from the terminal conditions (dimensionless).
  double TerminalError(const Iterate& z) const {
    double e = 0.0;
    for (int t = 0; t < 5; ++t) e += std::abs(z.x.back()[kTerminalStates[t]] - target_[t]);
    return e;
  }

  // The l1 merit function (5.70, 5.82). The terminal-condition error is
  // penalized with weight mu_T (merit_terminal_weight): it is zero once the exact
  // conditions are imposed, and while the terminal continuation is active it
  // makes progress toward the target count as a decrease.
  double Merit(const Iterate& z) const { return MeritValue(Terms(z), settings_, terminal_weight_); }

  // The slack penalty of the line search and the control regularization.
  double ObjectiveExtras(const Iterate& z) const {
    double j = 0.0;
    if (!z.slack.empty()) j += settings_.slack_weight * Norm2(z.slack);
    return j + settings_.control_regularization * Norm2(z.u);
  }

  static double Norm2(const std::vector<double>& v) {
    double s = 0.0;
    for (double e : v) s += e * e;
    return std::sqrt(s);
  }

 private:
  const models::EntryModel& model_;
  const ScpProblem& problem_;
  const ScpSettings& settings_;
  const models::Scaling& s_;
  int n_ = 0, nodes_ = 0;
  double dt_ = 0.0;
  DiscretizationOptions discretization_;
  double target_[5] = {};
  double limits_[3] = {};
  std::vector<models::PathValues> path_;  // about path_point_, the reference of the last Build()
  std::vector<Vector7> path_point_;
  std::vector<IntervalDynamics> dynamics_;  // the interval models of the last Build()
  // The variable layout of the last Build().
  std::optional<NodeVariables> vars_;
  std::optional<VirtualControls> virtual_;
  int slack_ = -1, slack_norm_ = -1, eta_ = -1, eta_norm_ = -1, rate_norm_ = -1;
  int terminal_elastic_ = -1, path_elastic_ = -1;
  Vector7 reach_;
  Vector7 tolerance_;  // the convergence tolerance, dimensionless
  bool elastic_ = false;
  bool penalty_ = false;          // the trust region's terminal penalty
  double terminal_weight_ = 0.0;  // mu_T of the merits (and of the penalty)
  double terminal_goal_[5] = {};
  bool terminal_exact_ = true;
  bool proximal_ = false;
  double proximal_weight_ = 0.0;
  double terminal_reach_scale_ = 1.0;

 public:
  // The proximal weight of the next Build() (it decays over the iterations).
  void set_proximal_weight(double w) { proximal_weight_ = w; }
  // The terminal continuation's reach of the next Build(), as a multiple of
  // its nominal 0.3 of the trust region.
  void set_terminal_reach_scale(double scale) { terminal_reach_scale_ = scale; }
};

}  // namespace

bool UsableSolution(const socp::Result& r) {
  if (r.status == socp::Status::kOptimal || r.status == socp::Status::kOptimalInaccurate)
    return true;
  const bool stopped_early =
      r.status == socp::Status::kMaxIterations || r.status == socp::Status::kNumericalError;
  return stopped_early && r.x.size() > 0 && r.x.allFinite() && r.primal_residual <= 1e-6 &&
         r.dual_residual <= 1e-6 && r.relative_gap <= 1e-3;
}

namespace {

constexpr EnumName<Objective> kObjectiveNames[] = {{Objective::kMinFinalSpeed, "min-final-speed"},
                                                   {Objective::kMaxFinalSpeed, "max-final-speed"},
                                                   {Objective::kMinHeatLoad, "min-heat-load"}};
constexpr EnumName<Algorithm> kAlgorithmNames[] = {{Algorithm::kBasic, "basic"},
                                                   {Algorithm::kLineSearch, "line-search"},
                                                   {Algorithm::kTrustRegion, "trust-region"}};
constexpr EnumName<ScpStatus> kStatusNames[] = {
    {ScpStatus::kConverged, "converged"},
    {ScpStatus::kMaxIterations, "max_iterations"},
    {ScpStatus::kSolverFailure, "solver_failure"},
    {ScpStatus::kLineSearchFailure, "line_search_failure"},
    {ScpStatus::kTerminalUnreachable, "terminal_unreachable"}};
constexpr EnumName<Method> kMethodNames[] = {{Method::kCorridor, "corridor"},
                                             {Method::kSeed, "seed"}};
constexpr EnumName<InitialGuessKind> kInitialGuessNames[] = {
    {InitialGuessKind::kRampGrid, "ramp-grid"},
    {InitialGuessKind::kConstantControl, "constant-control"}};

}  // namespace

const char* ToString(Objective objective) { return NameIn(kObjectiveNames, objective); }
const char* ToString(Algorithm algorithm) { return NameIn(kAlgorithmNames, algorithm); }
const char* ToString(ScpStatus status) { return NameIn(kStatusNames, status); }
const char* ToString(Method method) { return NameIn(kMethodNames, method); }
const char* ToString(InitialGuessKind kind) { return NameIn(kInitialGuessNames, kind); }

Objective ParseObjective(const std::string& name, const std::string& source,
                         const std::string& field) {
  return ValueNamedIn(kObjectiveNames, name, source, field);
}

Algorithm ParseAlgorithm(const std::string& name, const std::string& source,
                         const std::string& field) {
  return ValueNamedIn(kAlgorithmNames, name, source, field);
}

Method ParseMethod(const std::string& name, const std::string& source, const std::string& field) {
  return ValueNamedIn(kMethodNames, name, source, field);
}

InitialGuessKind ParseInitialGuessKind(const std::string& name, const std::string& source,
                                       const std::string& field) {
  return ValueNamedIn(kInitialGuessNames, name, source, field);
}

void ApplySeedMethod(ScpSettings& s) {
  s.method = Method::kSeed;
  s.discretization = Discretization::kTrapezoid;
  s.control_regularization = 0.0;
  s.proximal_weight = 0.0;
  s.step_acceleration = false;
  s.terminal_continuation = false;
  s.terminal_penalty = false;
  s.infeasibility_retries = false;
  s.merit_terminal_weight = 0.0;
  s.initial_guess_bank_deg.reset();
  s.initial_guess = InitialGuessKind::kConstantControl;
  s.initial_guess_bank_rate_deg_s = 0.0;
  s.slack_weight = 0.01;
  s.merit_dynamics_weight = 100.0;
  s.merit_path_weight = 100.0;
  s.goldstein_parameter = 0.4;
  s.contraction = 0.5;
  s.virtual_control_weight = 100.0;
  s.acceptance_ratio = 0.3;
  s.trust_region_growth = 1.1;
  s.trust_region_shrink = 0.5;
}

GoldsteinOutcome GoldsteinTest(double merit_base, double slope, double alpha, double merit_trial,
                               double lambda) {
  if (merit_trial > merit_base + lambda * alpha * slope) return GoldsteinOutcome::kTooLong;
  if (merit_trial < merit_base + (1.0 - lambda) * alpha * slope) return GoldsteinOutcome::kTooShort;
  return GoldsteinOutcome::kAccepted;
}

LineSearchResult GoldsteinLineSearch(const std::function<double(double)>& merit_at,
                                     double merit_base, double slope, double lambda,
                                     double contraction, int max_trials) {
  LineSearchResult best;  // the lowest-merit tested step with a sufficient decrease
  best.merit = merit_base;
  double alpha = 1.0;
  double shortest_too_long = 0.0;  // 0: none yet
  double longest_too_short = 0.0;
  for (int trial = 1; trial <= max_trials; ++trial) {
    const double merit = merit_at(alpha);
    const GoldsteinOutcome outcome = GoldsteinTest(merit_base, slope, alpha, merit, lambda);
    best.trials = trial;
    if (outcome == GoldsteinOutcome::kAccepted ||
        (outcome == GoldsteinOutcome::kTooShort && alpha == 1.0)) {
      best.step_length = alpha;
      best.merit = merit;
      best.last = outcome;
      return best;
    }
    if (outcome == GoldsteinOutcome::kTooShort) {
      if (best.step_length == 0.0 || merit < best.merit) {
        best.step_length = alpha;
        best.merit = merit;
        best.last = outcome;
      }
      longest_too_short = alpha;
    } else {
      shortest_too_long = alpha;
    }
    alpha = longest_too_short > 0.0 ? 0.5 * (longest_too_short + shortest_too_long)
                                    : contraction * alpha;
  }
  return best;
}

double MeritValue(const MeritTerms& t, const ScpSettings& s, double terminal_weight) {
  return t.objective + s.virtual_control_weight * t.virtual_control_norm +
         s.merit_dynamics_weight * t.dynamics_l1 + terminal_weight * t.terminal_l1 +
         s.merit_path_weight * t.path_l1;
}

double MeritValue(const MeritTerms& t, const ScpSettings& s) {
  return MeritValue(t, s, s.merit_terminal_weight);
}

TrustRegionStep EvaluateTrustRegionStep(double merit_reference, double merit_candidate,
                                        double model_merit_reference, double model_merit_candidate,
                                        double acceptance_ratio) {
  TrustRegionStep step;
  step.actual_decrease = merit_reference - merit_candidate;
  step.predicted_decrease = model_merit_reference - model_merit_candidate;
  if (step.predicted_decrease != 0.0) {
    step.ratio = step.actual_decrease / step.predicted_decrease;
  } else if (step.actual_decrease != 0.0) {
    step.ratio = std::copysign(std::numeric_limits<double>::infinity(), step.actual_decrease);
  }
  step.accepted = step.actual_decrease >= acceptance_ratio * step.predicted_decrease;
  return step;
}

StateVectorSi ScpSettings::Tolerance() const {
  if (tolerance) return *tolerance;
  if (algorithm == Algorithm::kBasic) return {100.0, 0.05, 0.05, 1.0, 0.05, 0.05, 1.0};
  return {200.0, 0.1, 0.1, 1.0, 0.1, 0.1, 1.0};
}

namespace {

constexpr ScpRealSetting kRealSettings[] = {
    {"slack_weight", &ScpSettings::slack_weight, 1e-12, 1e12},
    {"merit_dynamics_weight", &ScpSettings::merit_dynamics_weight, 1e-12, 1e12},
    {"merit_path_weight", &ScpSettings::merit_path_weight, 1e-12, 1e12},
    {"merit_terminal_weight", &ScpSettings::merit_terminal_weight, 0.0, 1e12},
    {"terminal_penalty_weight", &ScpSettings::terminal_penalty_weight, 1e-6, 1e12},
    {"control_regularization", &ScpSettings::control_regularization, 0.0, 1e6},
    {"proximal_weight", &ScpSettings::proximal_weight, 0.0, 1e6},
    {"proximal_decay", &ScpSettings::proximal_decay, kProximalDecayMin, 1.0},
    {"goldstein_parameter", &ScpSettings::goldstein_parameter, 1e-6, 0.499999},
    {"contraction", &ScpSettings::contraction, 1e-3, 0.999},
    {"virtual_control_weight", &ScpSettings::virtual_control_weight, 1e-12, 1e12},
    {"acceptance_ratio", &ScpSettings::acceptance_ratio, 1e-6, 0.999999},
    {"trust_region_growth", &ScpSettings::trust_region_growth, 1.000001, 100.0},
    {"trust_region_shrink", &ScpSettings::trust_region_shrink, 1e-6, 0.999999},
    {"initial_guess_bank_rate_deg_s", &ScpSettings::initial_guess_bank_rate_deg_s, -90.0, 90.0},
};

constexpr ScpIntegerSetting kIntegerSettings[] = {
    {"nodes", &ScpSettings::intervals, 4, 5000},
    {"max_iterations", &ScpSettings::max_iterations, 1, 1000},
    {"max_line_search_steps", &ScpSettings::max_line_search_steps, 1, 100},
};

// The per-state settings and the names of their entries.
constexpr const char* kPerStateNames[7] = {"altitude_m", "longitude_deg",   "latitude_deg",
                                           "speed_m_s",  "flight_path_deg", "heading_deg",
                                           "bank_deg"};

bool InPerStateRange(const StateVectorSi& v) {
  return std::all_of(v.begin(), v.end(),
                     [](double x) { return x >= kPerStateSettingMin && x <= kPerStateSettingMax; });
}

}  // namespace

std::span<const ScpRealSetting> ScpRealSettings() { return kRealSettings; }
std::span<const ScpIntegerSetting> ScpIntegerSettings() { return kIntegerSettings; }

void ScpSettings::Validate() const {
  auto fail = [](const std::string& what) { throw ApiError("ScpSettings: " + what); };
  for (const ScpIntegerSetting& d : kIntegerSettings) {
    const int v = this->*d.member;
    if (v < d.min || v > d.max) fail(fmt::format("{} must be in [{}, {}]", d.key, d.min, d.max));
  }
  for (const ScpRealSetting& d : kRealSettings) {
    const double v = this->*d.member;
    if (!(v >= d.min && v <= d.max))
      fail(fmt::format("{} must be in [{:g}, {:g}]", d.key, d.min, d.max));
  }
  const std::string per_state =
      fmt::format(" entries must be in [{:g}, {:g}]", kPerStateSettingMin, kPerStateSettingMax);
  if (!InPerStateRange(trust_region)) fail("trust_region" + per_state);
  if (!InPerStateRange(initial_trust_region)) fail("initial_trust_region" + per_state);
  if (!InPerStateRange(Tolerance())) fail("tolerance" + per_state);
  if (!(altitude_max_m > altitude_min_m)) fail("altitude_max_m must exceed altitude_min_m");
  if (!(speed_max_m_s > speed_min_m_s && speed_min_m_s > 0.0))
    fail("speed bounds must satisfy 0 < min < max");
  if (!(flight_path_max_deg > flight_path_min_deg))
    fail("flight-path bounds must satisfy min < max");
  solver.Validate();
}

ScpSettings ParseScpSettings(const ConfigNode& node) {
  std::vector<std::string> keys = {"method",
                                   "objective",
                                   "algorithm",
                                   "discretization",
                                   "trust_region",
                                   "initial_trust_region",
                                   "tolerance",
                                   "step_acceleration",
                                   "initial_guess_bank_deg",
                                   "initial_guess",
                                   "terminal_continuation",
                                   "terminal_penalty",
                                   "infeasibility_retries"};
  for (const ScpIntegerSetting& d : kIntegerSettings) keys.emplace_back(d.key);
  for (const ScpRealSetting& d : kRealSettings) keys.emplace_back(d.key);
  node.ExpectOnly(keys);
  ScpSettings s;
  if (node.Has("method") &&
      ParseMethod(node.GetString("method"), node.source(), "optimizer.method") == Method::kSeed) {
    ApplySeedMethod(s);
  }
  if (node.Has("objective")) {
    s.objective = ParseObjective(node.GetString("objective"), node.source(), "optimizer.objective");
  }
  if (node.Has("algorithm")) {
    s.algorithm = ParseAlgorithm(node.GetString("algorithm"), node.source(), "optimizer.algorithm");
  }
  if (node.Has("discretization")) {
    s.discretization = ParseDiscretization(node.GetString("discretization"), node.source(),
                                           "optimizer.discretization");
  }
  for (const ScpIntegerSetting& d : kIntegerSettings) {
    s.*d.member = static_cast<int>(node.GetIntIn(d.key, d.min, d.max, s.*d.member));
  }
  for (const ScpRealSetting& d : kRealSettings) {
    s.*d.member = node.GetDoubleIn(d.key, d.min, d.max, s.*d.member);
  }
  auto read7 = [&](const char* key, StateVectorSi& out) {
    if (!node.Has(key)) return;
    const ConfigNode child = node.Child(key);
    child.ExpectOnly(
        std::vector<std::string>(std::begin(kPerStateNames), std::end(kPerStateNames)));
    for (std::size_t j = 0; j < 7; ++j) {
      out[j] =
          child.GetDoubleIn(kPerStateNames[j], kPerStateSettingMin, kPerStateSettingMax, out[j]);
    }
  };
  read7("trust_region", s.trust_region);
  read7("initial_trust_region", s.initial_trust_region);
  if (node.Has("tolerance")) {
    StateVectorSi t = s.Tolerance();
    read7("tolerance", t);
    s.tolerance = t;
  }
  if (node.Has("step_acceleration")) s.step_acceleration = node.GetBool("step_acceleration");
  if (node.Has("initial_guess_bank_deg") && !(node.Child("initial_guess_bank_deg").IsScalar() &&
                                              node.GetString("initial_guess_bank_deg") == "auto")) {
    const ConfigNode banks = node.Child("initial_guess_bank_deg");
    const std::vector<double> v = banks.AsDoubleList();
    if (v.size() != 2 || std::abs(v[0]) > 90.0 || std::abs(v[1]) > 90.0) {
      banks.Fail("expected 'auto' or [start_bank_deg, end_bank_deg] within +-90");
    }
    s.initial_guess_bank_deg = std::array<double, 2>{v[0], v[1]};
  }
  if (node.Has("initial_guess")) {
    s.initial_guess = ParseInitialGuessKind(node.GetString("initial_guess"), node.source(),
                                            "optimizer.initial_guess");
  }
  s.terminal_continuation = node.GetBool("terminal_continuation", s.terminal_continuation);
  s.terminal_penalty = node.GetBool("terminal_penalty", s.terminal_penalty);
  s.infeasibility_retries = node.GetBool("infeasibility_retries", s.infeasibility_retries);
  return s;
}

ScpProblem ProblemFromMission(const mission::Mission& m, const models::Scaling& scaling) {
  ScpProblem p;
  p.initial_state = m.entry.ToScaled(scaling);
  p.initial_time_s = m.entry.time_s;
  p.final_time_s = m.flight_time_s;
  p.target = m.target;
  p.limits = m.limits;
  return p;
}

NodeTrajectory FlyOnGrid(const models::EntryModel& model, const ScpProblem& problem, int intervals,
                         const plant::BankCommand& command, plant::FlightSummary* summary,
                         double tolerance) {
  const models::Scaling& s = model.scaling();
  plant::PlantOptions options;
  options.altitude_floor_m = -1e9;  // the guess may dip arbitrarily: never stop early
  options.output_step_s = (problem.final_time_s - problem.initial_time_s) / intervals;
  options.relative_tolerance = tolerance;
  options.absolute_tolerance = tolerance;
  options.bank_rate_limit_deg_s = problem.limits.bank_rate_max_deg_s;
  const plant::FlightState start =
      plant::FlightState::FromScaled(problem.initial_state, problem.initial_time_s, s);
  plant::Trajectory traj;
  const plant::FlightSummary flown =
      plant::Fly(model, {}, options, start, command, problem.final_time_s, &traj);
  if (summary) *summary = flown;
  NodeTrajectory guess;
  const int nodes = intervals + 1;
  const double dt = (problem.final_time_s - problem.initial_time_s) / intervals;
  for (int i = 0; i < nodes; ++i) {
    const double t = problem.initial_time_s + dt * i;
    // The samples sit on the grid; if the flight failed early the last state is held.
    std::size_t k = 0;
    while (k + 1 < traj.size() && traj.time_s[k + 1] <= t + 1e-6) ++k;
    guess.time_s.push_back(t);
    guess.x.push_back(traj.StateAt(k).ToScaled(s));
    guess.u.push_back(traj.bank_rate_deg_s[k] * kDegToRad * s.time_s());
  }
  guess.x.front() = problem.initial_state;
  return guess;
}

namespace {

// CVODE's tolerance for the flights of the ramp grid (InitialGuess), which
// only rank the ramps: the best is flown again at kGuessFlightTolerance. On
// the nine objective x algorithm runs of the benchmark mission and 26 runs
// of the mission sweep the choice, and so every result, is the same as with
// kGuessFlightTolerance throughout (docs/performance.md, part 5).
constexpr double kRampScreeningTolerance = 1e-6;

// The nominal flight under the bank command that runs linearly from
// `start_bank_deg` at t0 to `end_bank_deg` at tf (reached through the
// rate-limited actuator from the entry bank), on the grid.
NodeTrajectory PropagateGuess(const models::EntryModel& model, const ScpProblem& problem,
                              int intervals, double start_bank_deg, double end_bank_deg,
                              plant::FlightSummary* summary,
                              double tolerance = kGuessFlightTolerance) {
  const plant::BankCommand command({problem.initial_time_s, problem.final_time_s},
                                   {start_bank_deg, end_bank_deg});
  return FlyOnGrid(model, problem, intervals, command, summary, tolerance);
}

// The cosine between the full step z - ref and the previous one, both in
// units of the tolerance (0 when there is no previous step); `previous`
// becomes this step.
double StepCosine(const Iterate& z, const Iterate& ref, const Vector7& tolerance,
                  std::vector<Vector7>* previous) {
  double dot = 0.0, norm_now = 0.0, norm_before = 0.0;
  const bool have_previous = previous->size() == z.x.size();
  previous->resize(z.x.size());
  for (std::size_t i = 0; i < z.x.size(); ++i) {
    const Vector7 step = (z.x[i] - ref.x[i]).cwiseQuotient(tolerance);
    if (have_previous) {
      dot += step.dot((*previous)[i]);
      norm_now += step.squaredNorm();
      norm_before += (*previous)[i].squaredNorm();
    }
    (*previous)[i] = step;
  }
  return norm_now > 0.0 && norm_before > 0.0 ? dot / std::sqrt(norm_now * norm_before) : 0.0;
}

}  // namespace

NodeTrajectory InitialGuess(const models::EntryModel& model, const ScpProblem& problem,
                            const ScpSettings& settings) {
  if (settings.initial_guess_bank_deg) {
    const auto& banks = *settings.initial_guess_bank_deg;
    return PropagateGuess(model, problem, settings.intervals, banks[0], banks[1], nullptr);
  }
  if (settings.initial_guess == InitialGuessKind::kConstantControl) {
    // The bank runs from the entry bank at the constant rate (within the rate
    // limit) until it reaches the bank limit, where it stays.
    const double rate =
        std::clamp(settings.initial_guess_bank_rate_deg_s, -problem.limits.bank_rate_max_deg_s,
                   problem.limits.bank_rate_max_deg_s);
    const double limit = problem.limits.bank_max_deg;
    const double t0 = problem.initial_time_s, tf = problem.final_time_s;
    const double bank0 =
        std::clamp(problem.initial_state[models::kSigma] * kRadToDeg, -limit, limit);
    std::vector<double> times{t0}, banks{bank0};
    if (rate != 0.0) {
      const double edge = rate > 0.0 ? limit : -limit;
      const double t_edge = t0 + (edge - bank0) / rate;
      if (t_edge < tf) {
        times.push_back(std::max(t_edge, t0 + 1e-9));
        banks.push_back(edge);
        times.push_back(tf);
        banks.push_back(edge);
      } else {
        times.push_back(tf);
        banks.push_back(bank0 + rate * (tf - t0));
      }
    } else {
      times.push_back(tf);
      banks.push_back(bank0);
    }
    return FlyOnGrid(model, problem, settings.intervals, plant::BankCommand(times, banks));
  }
  const models::Scaling& s = model.scaling();
  const Vector7 radius =
      ToScaledPerState(settings.algorithm == Algorithm::kTrustRegion ? settings.initial_trust_region
                                                                     : settings.trust_region,
                       s);
  const double target[5] = {
      s.RadiusFromAltitude(problem.target.altitude_m), problem.target.longitude_deg * kDegToRad,
      problem.target.latitude_deg * kDegToRad, problem.target.flight_path_deg * kDegToRad,
      problem.target.heading_deg * kDegToRad};
  const double limit = std::min(60.0, problem.limits.bank_max_deg);
  std::vector<double> ramp;  // start and end banks, 10 deg apart
  for (double bank = -limit; bank <= limit + 1e-9; bank += 10.0) ramp.push_back(bank);
  // Every (start, end) pair is flown at the screening tolerance, in parallel
  // (independent flights, each into its own slot); the best is then chosen in
  // the pairs' order, so the result does not depend on the schedule, and
  // flown again at the guess's tolerance.
  const std::size_t pairs = ramp.size() * ramp.size();
  std::vector<double> scores(pairs);
  tbb::parallel_for(std::size_t{0}, pairs, [&](std::size_t k) {
    plant::FlightSummary flown;
    const NodeTrajectory guess =
        PropagateGuess(model, problem, settings.intervals, ramp[k / ramp.size()],
                       ramp[k % ramp.size()], &flown, kRampScreeningTolerance);
    const Vector7& xf = guess.x.back();
    double score = 0.0;
    for (int t = 0; t < 5; ++t) {
      score = std::max(score,
                       std::abs(xf[kTerminalStates[t]] - target[t]) / radius[kTerminalStates[t]]);
    }
    const double excess =
        std::max({0.0, flown.heat_rate_W_m2.value / problem.limits.heat_rate_W_m2 - 1.0,
                  flown.dynamic_pressure_Pa.value / problem.limits.dynamic_pressure_Pa - 1.0,
                  flown.normal_load_g.value / problem.limits.normal_load_g - 1.0});
    scores[k] = score + 100.0 * excess;
  });
  std::size_t best = pairs;  // none yet (no finite score: an empty guess, as before)
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < pairs; ++k) {
    if (scores[k] < best_score - 1e-12) {
      best_score = scores[k];
      best = k;
    }
  }
  if (best == pairs) return NodeTrajectory{};
  return PropagateGuess(model, problem, settings.intervals, ramp[best / ramp.size()],
                        ramp[best % ramp.size()], nullptr);
}

// The state of one SCP run (ScpOptimizer), and the named steps of an
// iteration: SolveSubproblem (with its infeasibility retries), one acceptance
// rule per algorithm (AcceptBasic, AcceptLineSearch, AcceptTrustRegion) and
// Finish.
namespace {

// The great-circle range (m) that full lift up (bank 0 from the start, the
// nominal model, through the rate-limited actuator) flies from the
// problem's start by its final time, minus the target's range from the
// start; NaN when that flight fails. Full lift up flies about the farthest
// downrange any bank history does, so a negative margin marks a target out
// of reach (an indicator, not a proof: the planet rotates and the heading
// is free).
double LiftUpRangeMargin_m(const models::EntryModel& model, const ScpProblem& problem) {
  const models::Scaling& s = model.scaling();
  plant::PlantOptions options;
  options.bank_rate_limit_deg_s = problem.limits.bank_rate_max_deg_s;
  const plant::FlightState start =
      plant::FlightState::FromScaled(problem.initial_state, problem.initial_time_s, s);
  const plant::FlightSummary flight = plant::Fly(
      model, {}, options, start, plant::BankCommand::Constant(0.0), problem.final_time_s, nullptr);
  if (!flight.ok()) return std::numeric_limits<double>::quiet_NaN();
  const double radius_m = model.config().planet.radius_m;
  return mission::GreatCircleDistance_m(radius_m, start.longitude_deg, start.latitude_deg,
                                        flight.final_state.longitude_deg,
                                        flight.final_state.latitude_deg) -
         mission::GreatCircleDistance_m(radius_m, start.longitude_deg, start.latitude_deg,
                                        problem.target.longitude_deg, problem.target.latitude_deg);
}

}  // namespace

struct ScpOptimizer::State {
  State(const models::EntryModel& m, const ScpProblem& p, const ScpSettings& st)
      : model(m),
        problem(p),
        settings(st),
        s(m.scaling()),
        tr(m, problem, settings),
        tolerance(ToScaledPerState(settings.Tolerance(), s)),
        box(ToScaledPerState(settings.algorithm == Algorithm::kTrustRegion
                                 ? settings.initial_trust_region
                                 : settings.trust_region,
                             s)) {}

  const models::EntryModel& model;
  const ScpProblem problem;
  const ScpSettings settings;
  const models::Scaling& s;
  Transcription tr;
  const Vector7 tolerance;
  const Vector7 box;
  bool started = false;
  bool finished = false;
  int k = 0;  // the last iteration run
  Iterate ref;
  double merit_ref = 0.0;
  double radius_scale = 1.0;
  int terminal_raises = 0;  // of the terminal penalty (ScpSettings::terminal_penalty)
  // Adaptive proximal weight (basic algorithm): halved after an iteration
  // whose largest normalized change shrank by at least the decay factor,
  // doubled when it did not (a stall or a cycle), within [w/64, 64 w].
  double proximal_weight = 0.0;
  double previous_change = std::numeric_limits<double>::infinity();
  std::vector<Vector7> previous_step;
  std::unique_ptr<socp::Solver> solver;
  ScpResult result;
  double elapsed_s = 0.0;

  // Solves the subproblem about `ref`. If it is infeasible and the retries
  // are on, this iteration is retried: first with the trust region widened by
  // 2x, up to 16x (when the exact terminal conditions lie just outside it,
  // typically from a poor initial guess), then, back at 1x, with the terminal
  // continuation's reach halved, down to 1/16 (when the linearization about a
  // poor reference cannot reach the target that far in one step, so the
  // continuation must move it less). The last solve is returned.
  socp::Result SolveSubproblem(IterationRecord& rec) {
    tr.set_proximal_weight(proximal_weight);
    socp::Result sol;
    if (!tr.Linearize(ref)) {
      // Not a subproblem the solver can be given: the iteration fails with
      // this status, as an infeasible one does.
      sol.status = socp::Status::kNumericalError;
      rec.solver_status = kNonFiniteLinearization;
      rec.trust_radius_scale = radius_scale;
      return sol;
    }
    double widening = 1.0;
    double reach_scale = 1.0;
    for (;;) {
      tr.set_terminal_reach_scale(reach_scale);
      const socp::Problem prob = tr.Build(ref, box * (radius_scale * widening));
      if (!settings.export_directory.empty()) {
        detail::ExportSubproblem(prob, settings.export_directory, k, widening, reach_scale);
      }
      if (!solver) {
        solver = std::make_unique<socp::Solver>(prob, settings.solver);
      } else {
        solver->UpdateData(prob.c, prob.A, prob.b, prob.G, prob.h, prob.quadratic);
        solver->UpdateObjectiveConstant(prob.objective_constant);
      }
      sol = solver->Solve();
      const bool infeasible = detail::RecordSolve(sol, result, rec);
      if (!infeasible || !settings.infeasibility_retries) break;
      if (!detail::NextInfeasibilityRetry(widening, reach_scale)) break;
    }
    rec.solver_status = socp::ToString(sol.status);
    rec.trust_radius_scale = radius_scale * widening;
    return sol;
  }

  // Algorithm 5.1: the subproblem's solution, except that step acceleration
  // (when on) moves the next linearization point to the midpoint of a
  // reversal or twice a steady drift; the proximal weight adapts.
  Iterate AcceptBasic(const Iterate& z, bool small, double normalized_change,
                      IterationRecord& rec) {
    const bool acceleration_on = settings.StepAcceleration();
    const double step_cosine =
        acceleration_on ? StepCosine(z, ref, tolerance, &previous_step) : 0.0;
    const bool accelerate = acceleration_on && tr.terminal_exact() && !small;
    if (tr.terminal_exact()) {
      const double w0 = settings.proximal_weight;
      const bool shrank = normalized_change <= settings.proximal_decay * previous_change;
      // A steady drift (aligned steps) is not a cycle: the weight is then
      // not raised, which would only slow the drift down further.
      const bool steady = accelerate && step_cosine > 0.9;
      if (shrank) {
        proximal_weight = std::max(w0 / 64.0, 0.5 * proximal_weight);
      } else if (!steady) {
        proximal_weight = std::min(64.0 * w0, 2.0 * proximal_weight);
      }
      previous_change = normalized_change;
    }
    if (accelerate && step_cosine < -0.3) {
      rec.step_length = 0.5;
      return ref.Axpy(0.5, z);  // a reversal: the midpoint damps the oscillation
    }
    if (accelerate && step_cosine > 0.95) {
      rec.step_length = 2.0;
      return ref.Axpy(2.0, z);  // a steady drift: extrapolate along it
    }
    return z;
  }

  // Algorithm 5.2, step 4: along p = z - ref, both Goldstein conditions
  // (5.75); the directional derivative (5.76) by a forward difference. Empty
  // when no tested step decreased the merit enough.
  std::optional<Iterate> AcceptLineSearch(const Iterate& z, IterationRecord& rec) {
    const double eps = 1e-6;
    const double slope = (tr.Merit(ref.Axpy(eps, z)) - merit_ref) / eps;
    const LineSearchResult ls = GoldsteinLineSearch(
        [&](double alpha) { return tr.Merit(ref.Axpy(alpha, z)); }, merit_ref, slope,
        settings.goldstein_parameter, settings.contraction, settings.max_line_search_steps);
    rec.step_length = ls.step_length;
    if (!ls.found()) {
      result.message = fmt::format(
          "iteration {}: no tested step length (of {}) decreased the merit function "
          "sufficiently (directional derivative {:g})",
          k, ls.trials, slope);
      return std::nullopt;
    }
    return ref.Axpy(ls.step_length, z);
  }

  // Algorithm 5.3, step 4, with the model merit about this iteration's
  // reference (the last Build()): accept and grow, or keep the reference and
  // shrink.
  Iterate AcceptTrustRegion(const Iterate& z, IterationRecord& rec) {
    const TrustRegionStep step = EvaluateTrustRegionStep(
        merit_ref, tr.Merit(z), tr.ModelMerit(ref), tr.ModelMerit(z), settings.acceptance_ratio);
    rec.step_length = step.ratio;
    if (step.accepted) {
      radius_scale *= settings.trust_region_growth;
      return z;
    }
    radius_scale *= settings.trust_region_shrink;
    rec.accepted = false;
    return ref;
  }

  // The trust region converged on z with the terminal conditions missed:
  // the terminal penalty grows, the radius restarts, or, after the last
  // raise, the run ends kTerminalUnreachable (ScpSettings::terminal_penalty).
  void RaiseTerminalPenalty(const Iterate& z) {
    if (terminal_raises == kTerminalPenaltyRaises) {
      const Vector7 last = z.x.back();
      result.message = fmt::format(
          "the trust-region steps converged {:.0f} m, {:.3f} deg of longitude and {:.3f} deg of "
          "latitude from the target at the largest terminal penalty ({:g}): the target is out "
          "of the penalized problem's reach from this start (an infeasible mission, or "
          "optimizer.terminal_penalty_weight too small)",
          s.AltitudeFromRadius(last[models::kR]) - problem.target.altitude_m,
          last[models::kTheta] * kRadToDeg - problem.target.longitude_deg,
          last[models::kPhi] * kRadToDeg - problem.target.latitude_deg, tr.terminal_weight());
      Finish(ScpStatus::kTerminalUnreachable);
      return;
    }
    ++terminal_raises;
    tr.set_terminal_weight(tr.terminal_weight() * kTerminalPenaltyGrowth);
    radius_scale = 1.0;
  }

  // Ends the run with `status` (the message, if any, already set).
  //
  // A run that reaches the iteration limit with its target beyond the range
  // of full lift up ends kTerminalUnreachable instead of kMaxIterations
  // (LiftUpRangeMargin_m): the limit is then not the reason it failed.
  void Finish(ScpStatus status) {
    result.status = status;
    if (status == ScpStatus::kMaxIterations) {
      result.message = fmt::format("not converged within {} iterations", settings.max_iterations);
      const double margin_m = LiftUpRangeMargin_m(model, problem);
      if (margin_m < 0.0) {
        result.status = ScpStatus::kTerminalUnreachable;
        result.message += fmt::format(
            ", and the target lies {:.0f} km beyond the range of full lift up from this start: "
            "it is out of reach",
            -margin_m / 1e3);
      }
    }
    finished = true;
  }

  NodeTrajectory Trajectory() const {
    NodeTrajectory t;
    t.time_s.resize(static_cast<std::size_t>(tr.nodes()));
    for (int i = 0; i < tr.nodes(); ++i) {
      t.time_s[static_cast<std::size_t>(i)] = problem.initial_time_s + s.TimeToSi(tr.dt()) * i;
    }
    t.x = ref.x;
    t.u = ref.u;
    return t;
  }
};

ScpOptimizer::ScpOptimizer(const models::EntryModel& model, const ScpProblem& problem,
                           const ScpSettings& settings) {
  settings.Validate();
  state_ = std::make_unique<State>(model, problem, settings);
}

ScpOptimizer::~ScpOptimizer() = default;

void ScpOptimizer::Start(const NodeTrajectory* initial_guess) {
  const auto start = Clock::now();
  State& st = *state_;
  const NodeTrajectory guess =
      initial_guess ? *initial_guess : InitialGuess(st.model, st.problem, st.settings);
  if (static_cast<int>(guess.size()) != st.tr.nodes()) {
    throw ApiError(fmt::format("ScpOptimizer: initial guess has {} nodes, the grid has {}",
                               guess.size(), st.tr.nodes()));
  }
  if (!st.settings.export_directory.empty())
    std::filesystem::create_directories(st.settings.export_directory);
  st.ref = Iterate{};
  st.ref.x = guess.x;
  st.ref.u = guess.u;
  st.ref.x.front() = st.problem.initial_state;
  st.tr.Complete(st.ref);
  st.merit_ref = st.tr.Merit(st.ref);
  st.radius_scale = 1.0;
  st.proximal_weight = st.settings.proximal_weight;
  st.previous_change = std::numeric_limits<double>::infinity();
  st.previous_step.clear();
  st.result = ScpResult{};
  st.k = 0;
  st.started = true;
  st.finished = false;
  st.elapsed_s = Seconds(start);
}

bool ScpOptimizer::Step() {
  State& st = *state_;
  if (!st.started) throw ApiError("ScpOptimizer::Step: Start() was not called");
  if (st.finished) throw ApiError("ScpOptimizer::Step: the run has ended");
  const auto start = Clock::now();
  const ScpSettings& settings = st.settings;
  const int k = ++st.k;
  IterationRecord rec;
  rec.iteration = k;
  const socp::Result sol = st.SolveSubproblem(rec);
  // Under the terminal penalty a subproblem the solver cannot solve is a
  // rejected trust-region step: the radius shrinks and the next iteration
  // tries again (ScpSettings::terminal_penalty).
  if (!UsableSolution(sol) && st.tr.terminal_penalty() && k < settings.max_iterations &&
      st.radius_scale * settings.trust_region_shrink >= kTrustRegionMinScale) {
    rec.accepted = false;
    rec.merit = st.merit_ref;
    st.result.history.push_back(rec);
    st.result.iterations = k;
    st.radius_scale *= settings.trust_region_shrink;
    st.elapsed_s += Seconds(start);
    return true;
  }
  if (!UsableSolution(sol)) {
    rec.accepted = false;
    st.result.history.push_back(rec);
    st.result.message =
        fmt::format("SOCP subproblem {} ended with status {}", k, rec.solver_status);
    st.Finish(ScpStatus::kSolverFailure);
    st.elapsed_s += Seconds(start);
    return false;
  }
  const Iterate z = st.tr.Extract(sol.x);
  Vector7 change = Vector7::Zero();
  for (std::size_t i = 0; i < z.x.size(); ++i)
    change = change.cwiseMax((z.x[i] - st.ref.x[i]).cwiseAbs());
  rec.max_change = ToSiPerState(change, st.s);
  // Convergence (5.74, 5.81) is judged on the full step z - ref, once the
  // exact terminal conditions apply.
  bool small = k > 1 && st.tr.terminal_exact() && (change.array() <= st.tolerance.array()).all();
  // Under the terminal penalty, small steps with the target missed are a
  // stationary point of too light a penalty: raise it and restart the
  // trust region (ScpSettings::terminal_penalty).
  const bool raise = small && st.tr.terminal_penalty() && !st.tr.TerminalMet(z);
  if (raise) small = false;
  const double normalized_change = (change.array() / st.tolerance.array()).maxCoeff();
  Iterate accepted = z;
  switch (settings.algorithm) {
    case Algorithm::kBasic:
      accepted = st.AcceptBasic(z, small, normalized_change, rec);
      break;
    case Algorithm::kLineSearch:
      if (!small) {
        std::optional<Iterate> next = st.AcceptLineSearch(z, rec);
        if (!next) {
          rec.accepted = false;
          rec.merit = st.merit_ref;
          st.result.history.push_back(rec);
          st.Finish(ScpStatus::kLineSearchFailure);
          st.elapsed_s += Seconds(start);
          return false;
        }
        accepted = std::move(*next);
      }
      break;
    case Algorithm::kTrustRegion:
      if (raise) {
        st.RaiseTerminalPenalty(z);
      } else if (!small) {
        accepted = st.AcceptTrustRegion(z, rec);
      }
      break;
  }
  rec.defect_norm = st.tr.Defects(accepted).second;
  rec.merit = st.tr.Merit(accepted);
  rec.objective = settings.objective == Objective::kMinHeatLoad
                      ? st.tr.HeatLoadSeedUnits(accepted) * 1e3 * st.s.time_s()
                      : st.s.SpeedToSi(accepted.x.back()[models::kV]);
  st.result.history.push_back(rec);
  st.result.iterations = k;
  // When small, every acceptance rule above returned z: a converged
  // trajectory is a subproblem's solution.
  st.ref = std::move(accepted);
  st.merit_ref = rec.merit;
  if (small) {
    st.Finish(ScpStatus::kConverged);
  } else if (!st.finished && k >= settings.max_iterations) {
    st.Finish(ScpStatus::kMaxIterations);
  }
  st.elapsed_s += Seconds(start);
  return !st.finished;
}

bool ScpOptimizer::finished() const { return state_->finished; }

ScpStatus ScpOptimizer::status() const {
  return state_->finished ? state_->result.status : ScpStatus::kMaxIterations;
}

int ScpOptimizer::iterations() const { return state_->k; }

NodeTrajectory ScpOptimizer::Current() const { return state_->Trajectory(); }

const std::vector<IterationRecord>& ScpOptimizer::history() const { return state_->result.history; }

ScpResult ScpOptimizer::Result() const {
  const State& st = *state_;
  ScpResult r = st.result;
  if (!st.finished) {
    r.status = ScpStatus::kMaxIterations;
    r.message =
        fmt::format("stopped after {} of at most {} iterations", st.k, st.settings.max_iterations);
  }
  r.trajectory = st.Trajectory();
  r.heat_load_seed_units = st.tr.HeatLoadSeedUnits(st.ref);
  r.objective_value = st.settings.objective == Objective::kMinHeatLoad
                          ? r.heat_load_seed_units * 1e3 * st.s.time_s()
                          : st.s.SpeedToSi(st.ref.x.back()[models::kV]);
  r.total_time_s = st.elapsed_s;
  return r;
}

ScpResult Optimize(const models::EntryModel& model, const ScpProblem& problem,
                   const ScpSettings& settings, const NodeTrajectory* initial_guess) {
  ScpOptimizer optimizer(model, problem, settings);
  optimizer.Start(initial_guess);
  while (optimizer.Step()) {
  }
  return optimizer.Result();
}

}  // namespace corridor::scp
