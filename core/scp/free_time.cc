#include "core/scp/free_time.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/common/error.h"
#include "core/scp/units.h"
#include "core/solver/problem_builder.h"

namespace corridor::scp {

using models::kDegToRad;
using models::Vector7;

void FreeTimeSettings::Validate() const {
  auto fail = [](const std::string& what) { throw ApiError("FreeTimeSettings: " + what); };
  if (!(min_flight_time_s > 0.0 && std::isfinite(min_flight_time_s)))
    fail("min_flight_time_s must be positive");
  if (!(max_flight_time_s >= min_flight_time_s && std::isfinite(max_flight_time_s)))
    fail("max_flight_time_s must be >= min_flight_time_s");
  if (!(trust_region_s > 0.0 && std::isfinite(trust_region_s)))
    fail("trust_region_s must be positive");
  if (!(tolerance_s > 0.0 && std::isfinite(tolerance_s))) fail("tolerance_s must be positive");
  if (!(time_weight >= -1.0 && time_weight <= 1.0)) fail("time_weight must be in [-1, 1]");
  if (!(interface_clearance_m >= 0.0 && interface_clearance_m <= 1e4))
    fail("interface_clearance_m must be in [0, 1e4]");
  if (!(interface_clearance_lead_s >= 0.0 && interface_clearance_lead_s <= 1e3))
    fail("interface_clearance_lead_s must be in [0, 1e3]");
}

FreeTimeSettings FreeTimeSettingsFromMission(const mission::Mission& mission) {
  if (!mission.free_final_time())
    throw ApiError("FreeTimeSettingsFromMission: the mission has a fixed flight time");
  FreeTimeSettings f;
  f.min_flight_time_s = mission.flight_time_bounds->min_s - mission.entry.time_s;
  f.max_flight_time_s = mission.flight_time_bounds->max_s - mission.entry.time_s;
  return f;
}

namespace {

using Clock = std::chrono::steady_clock;

using detail::kTerminalStates;
using detail::ToScaledPerState;

// An iterate: the nodes and the dimensionless flight time T.
struct FreeIterate {
  std::vector<Vector7> x;
  std::vector<double> u;
  double duration = 0.0;
};

double HeatLoadSeedUnits(const models::EntryModel& model, const FreeIterate& z) {
  const std::size_t n = z.x.size() - 1;
  const double dt = z.duration / static_cast<double>(n);
  double q = 0.0;
  for (std::size_t i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 0.5 : 1.0;
    q += w * model.Path(z.x[i]).heat_rate_W_m2 / 1e3 * dt;
  }
  return q;
}

// The subproblem about `ref`: variables are the node variables, then T and
// the epigraph t_u of ||u||_2; the proximal term is the problem's quadratic
// diagonal (seven squared terms per node and one for T).
struct Subproblem {
  socp::Problem problem;
  std::optional<NodeVariables> nodes;
  int duration = -1;
  bool terminal_exact = true;
  // False when the linearization about `ref` is not finite; nothing else is
  // then built (see LinearizationFinite).
  bool finite = true;
};

struct Context {
  const models::EntryModel& model;
  const ScpProblem& problem;
  const ScpSettings& settings;
  const FreeTimeSettings& free_time;
  const models::Scaling& s;
  int n;
  double target[5];
  double limits[3];
  double t_min, t_max, t_trust;  // dimensionless
};

Subproblem Build(const Context& c, const FreeIterate& ref, const Vector7& delta, double t_trust,
                 double reach_scale, double proximal_weight) {
  const models::EnvironmentDispersion nominal;
  const int nodes = c.n + 1;
  const double dt_k = ref.duration / c.n;
  DiscretizationOptions disc;
  disc.kind = Discretization::kExact;
  const std::vector<IntervalDynamics> dynamics = Discretize(c.model, ref.x, ref.u, dt_k, disc);
  std::vector<models::PathValues> path(static_cast<std::size_t>(nodes));
  for (std::size_t k = 0; k < path.size(); ++k) path[k] = c.model.Path(ref.x[k], nominal);
  Subproblem sp;
  if (!LinearizationFinite(dynamics, path)) {
    sp.finite = false;
    return sp;
  }
  socp::ProblemBuilder b;
  sp.nodes.emplace(b, nodes);
  const NodeVariables& v = *sp.nodes;
  sp.duration = b.AddVariables(1);
  const int rate_norm = b.AddVariables(1);
  auto var = [](int index, double coefficient) {
    return socp::AffineExpression::Variable(index, coefficient);
  };
  auto le = [&](std::initializer_list<std::pair<int, double>> terms, double rhs) {
    socp::AffineExpression e(-rhs);
    for (const auto& [col, coef] : terms) e.Add(col, coef);
    b.AddInequality(e);
  };
  auto entry = [](double constant, std::initializer_list<std::pair<int, double>> terms) {
    socp::AffineExpression e(constant);
    for (const auto& [col, coef] : terms) e.Add(col, coef);
    return e;
  };
  for (int j = 0; j < 7; ++j)
    b.AddEquality(var(v.state(0, j), 1.0) - socp::AffineExpression(c.problem.initial_state[j]));
  // Terminal continuation as in the basic algorithm: a condition farther than
  // 0.3 of the trust region (times reach_scale) is moved to that reach.
  for (int t = 0; t < 5; ++t) {
    const int j = kTerminalStates[t];
    const double reach = 0.3 * reach_scale * delta[j];
    const double from = ref.x.back()[j];
    const double goal = c.settings.terminal_continuation
                            ? std::clamp(c.target[t], from - reach, from + reach)
                            : c.target[t];
    if (goal != c.target[t]) sp.terminal_exact = false;
    b.AddEquality(var(v.state(c.n, j), 1.0) - socp::AffineExpression(goal));
  }
  const FreeDuration free_duration{sp.duration, dt_k};
  AddDynamics(b, v, dynamics, disc.kind, dt_k, {}, nullptr, &free_duration);
  // T: bounds and trust region.
  le({{sp.duration, 1.0}}, std::min(c.t_max, ref.duration + t_trust));
  le({{sp.duration, -1.0}}, -std::max(c.t_min, ref.duration - t_trust));
  const detail::NodeBounds bounds = detail::NodeBoundsOf(c.problem, c.settings, c.s);
  for (int i = 0; i < nodes; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vector7& xk = ref.x[k];
    AddPathLimits(b, v, i, path[k], xk, c.limits, -1);
    detail::AddBankAndRadiusBounds(b, v, i, bounds);
    if (c.free_time.stay_above_interface && i < c.n) {
      const bool early = (c.n - i) * dt_k * c.s.time_s() > c.free_time.interface_clearance_lead_s;
      const double floor_r =
          c.target[0] + (early ? c.free_time.interface_clearance_m / c.s.length_m() : 0.0);
      le({{v.state(i, models::kR), -1.0}}, -floor_r);
    }
    detail::AddSpeedAndFlightPathBounds(b, v, i, bounds);
    for (int j = 0; j < 7; ++j) {
      le({{v.state(i, j), 1.0}}, xk[j] + delta[j]);
      le({{v.state(i, j), -1.0}}, -xk[j] + delta[j]);
    }
  }
  if (c.problem.limits.bank_acceleration_max_deg_s2) {
    // Linearized in T: |u_{i+1} - u_i| <= a dt, with dt = T / N.
    const double accel =
        *c.problem.limits.bank_acceleration_max_deg_s2 * kDegToRad * c.s.time_s() * c.s.time_s();
    for (int i = 0; i < c.n; ++i) {
      le({{v.bank_rate(i + 1), 1.0}, {v.bank_rate(i), -1.0}, {sp.duration, -accel / c.n}}, 0.0);
      le({{v.bank_rate(i + 1), -1.0}, {v.bank_rate(i), 1.0}, {sp.duration, -accel / c.n}}, 0.0);
    }
  }
  // Proximal term: w_p (sum_i ||(x_i - x_i^k) ./ delta||^2 + ((T - T^k) / trust)^2).
  detail::AddSquaredDistanceTerms(b, v, ref.x, delta, proximal_weight, nodes);
  b.AddSquaredTerm(
      var(sp.duration, 1.0 / c.t_trust) - socp::AffineExpression(ref.duration / c.t_trust),
      proximal_weight);
  {
    std::vector<socp::AffineExpression> cone{entry(0.0, {{rate_norm, 1.0}})};
    for (int i = 0; i < nodes; ++i) cone.push_back(entry(0.0, {{v.bank_rate(i), 1.0}}));
    b.AddSecondOrderCone(cone);
  }
  socp::AffineExpression objective;
  objective.Add(rate_norm, c.settings.control_regularization);
  objective.Add(sp.duration, c.free_time.time_weight * c.s.time_s());
  switch (c.settings.objective) {
    case Objective::kMinFinalSpeed:
      objective.Add(v.state(c.n, models::kV), 1.0);
      break;
    case Objective::kMaxFinalSpeed:
      objective.Add(v.state(c.n, models::kV), -1.0);
      break;
    case Objective::kMinHeatLoad: {
      // dt q(x) ~ dt^k q^k + dt^k grad q . (x - x^k) + q^k (T / N - dt^k).
      for (int i = 0; i < nodes; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const double w = (i == 0 || i == c.n ? 0.5 : 1.0) * detail::kHeatObjectiveScale / 1e3;
        const models::PathValues& p = path[k];
        const Vector7& xk = ref.x[k];
        objective.Add(v.state(i, models::kR), w * dt_k * p.heat_rate_gradient[models::kR]);
        objective.Add(v.state(i, models::kV), w * dt_k * p.heat_rate_gradient[models::kV]);
        objective.Add(sp.duration, w * p.heat_rate_W_m2 / c.n);
        objective += -w * dt_k *
                     (p.heat_rate_gradient[models::kR] * xk[models::kR] +
                      p.heat_rate_gradient[models::kV] * xk[models::kV]);
      }
      break;
    }
  }
  b.AddObjective(objective);
  sp.problem = b.Build();
  return sp;
}

}  // namespace

ScpResult OptimizeFreeFinalTime(const models::EntryModel& model, const ScpProblem& problem,
                                const ScpSettings& settings, const FreeTimeSettings& free_time,
                                const NodeTrajectory* initial_guess) {
  settings.Validate();
  free_time.Validate();
  if (settings.discretization != Discretization::kExact)
    throw ApiError("OptimizeFreeFinalTime: a free final time needs the exact discretization");
  if (settings.algorithm != Algorithm::kBasic)
    throw ApiError("OptimizeFreeFinalTime: a free final time supports the basic algorithm only");
  if (problem.elastic_weight > 0.0)
    throw ApiError("OptimizeFreeFinalTime: elastic subproblems are not supported");
  // Step acceleration is not implemented here; its default ("on for min heat
  // load") means off under a free final time, and asking for it is an error.
  if (settings.step_acceleration.value_or(false))
    throw ApiError("OptimizeFreeFinalTime: step acceleration is not supported");
  const auto start = Clock::now();
  const models::Scaling& s = model.scaling();
  Context c{model,
            problem,
            settings,
            free_time,
            s,
            settings.intervals,
            {s.RadiusFromAltitude(problem.target.altitude_m),
             problem.target.longitude_deg * kDegToRad, problem.target.latitude_deg * kDegToRad,
             problem.target.flight_path_deg * kDegToRad, problem.target.heading_deg * kDegToRad},
            {problem.limits.heat_rate_W_m2, problem.limits.dynamic_pressure_Pa,
             problem.limits.normal_load_g},
            s.TimeToScaled(free_time.min_flight_time_s),
            s.TimeToScaled(free_time.max_flight_time_s),
            s.TimeToScaled(free_time.trust_region_s)};
  const double guess_duration_s = problem.final_time_s - problem.initial_time_s;
  if (!(guess_duration_s >= free_time.min_flight_time_s - 1e-9 &&
        guess_duration_s <= free_time.max_flight_time_s + 1e-9)) {
    throw ApiError(
        fmt::format("OptimizeFreeFinalTime: the guessed flight time {} s lies outside [{}, {}] s",
                    guess_duration_s, free_time.min_flight_time_s, free_time.max_flight_time_s));
  }
  const NodeTrajectory guess =
      initial_guess ? *initial_guess : InitialGuess(model, problem, settings);
  if (static_cast<int>(guess.size()) != c.n + 1) {
    throw ApiError(fmt::format("OptimizeFreeFinalTime: initial guess has {} nodes, the grid has {}",
                               guess.size(), c.n + 1));
  }
  FreeIterate ref{guess.x, guess.u, s.TimeToScaled(guess_duration_s)};
  ref.x.front() = problem.initial_state;
  const Vector7 tolerance = ToScaledPerState(settings.Tolerance(), s);
  const double t_tolerance = s.TimeToScaled(free_time.tolerance_s);
  const Vector7 box = ToScaledPerState(settings.trust_region, s);
  double proximal_weight = settings.proximal_weight;
  double previous_change = std::numeric_limits<double>::infinity();

  ScpResult result;
  for (int k = 1; k <= settings.max_iterations; ++k) {
    IterationRecord rec;
    rec.iteration = k;
    socp::Result sol;
    Subproblem sp;
    double widening = 1.0, reach_scale = 1.0;
    for (;;) {
      sp = Build(c, ref, box * widening, c.t_trust * widening, reach_scale, proximal_weight);
      if (!sp.finite) {
        sol.status = socp::Status::kNumericalError;
        break;
      }
      if (!settings.export_directory.empty()) {
        std::filesystem::create_directories(settings.export_directory);
        detail::ExportSubproblem(sp.problem, settings.export_directory, k, widening, reach_scale);
      }
      socp::Solver solver(sp.problem, settings.solver);
      sol = solver.Solve();
      const bool infeasible = detail::RecordSolve(sol, result, rec);
      if (!infeasible || !settings.infeasibility_retries) break;
      if (!detail::NextInfeasibilityRetry(widening, reach_scale)) break;
    }
    rec.solver_status = sp.finite ? socp::ToString(sol.status) : kNonFiniteLinearization;
    rec.trust_radius_scale = widening;
    if (!UsableSolution(sol)) {
      rec.accepted = false;
      result.history.push_back(rec);
      result.status = ScpStatus::kSolverFailure;
      result.message = fmt::format("SOCP subproblem {} ended with status {}", k, rec.solver_status);
      break;
    }
    FreeIterate z;
    z.x.resize(ref.x.size());
    z.u.resize(ref.u.size());
    for (int i = 0; i <= c.n; ++i) {
      const auto ki = static_cast<std::size_t>(i);
      for (int j = 0; j < 7; ++j) z.x[ki][j] = sol.x[sp.nodes->state(i, j)];
      z.u[ki] = sol.x[sp.nodes->bank_rate(i)];
    }
    z.duration = sol.x[sp.duration];
    Vector7 change = Vector7::Zero();
    for (std::size_t i = 0; i < z.x.size(); ++i)
      change = change.cwiseMax((z.x[i] - ref.x[i]).cwiseAbs());
    const double t_change = std::abs(z.duration - ref.duration);
    rec.max_change = detail::ToSiPerState(change, s);
    const bool small = k > 1 && sp.terminal_exact && (change.array() <= tolerance.array()).all() &&
                       t_change <= t_tolerance;
    // The adaptive proximal weight of the basic algorithm (core/scp/scp.h).
    if (sp.terminal_exact) {
      const double normalized =
          std::max((change.array() / tolerance.array()).maxCoeff(), t_change / t_tolerance);
      if (normalized <= settings.proximal_decay * previous_change) {
        proximal_weight = std::max(settings.proximal_weight / 64.0, 0.5 * proximal_weight);
      } else {
        proximal_weight = std::min(64.0 * settings.proximal_weight, 2.0 * proximal_weight);
      }
      previous_change = normalized;
    }
    const double dt = z.duration / c.n;
    DiscretizationOptions disc;
    double worst = 0.0;
    for (const Vector7& h : Defects(model, z.x, z.u, dt, disc))
      worst = std::max(worst, h.lpNorm<Eigen::Infinity>());
    rec.defect_norm = worst;
    rec.objective = settings.objective == Objective::kMinHeatLoad
                        ? HeatLoadSeedUnits(model, z) * 1e3 * s.time_s()
                        : s.SpeedToSi(z.x.back()[models::kV]);
    result.history.push_back(rec);
    result.iterations = k;
    ref = std::move(z);
    if (small) {
      result.status = ScpStatus::kConverged;
      break;
    }
  }
  if (result.status != ScpStatus::kConverged && result.status != ScpStatus::kSolverFailure) {
    result.status = ScpStatus::kMaxIterations;
    result.message = fmt::format("not converged within {} iterations", settings.max_iterations);
  }
  const double dt_s = s.TimeToSi(ref.duration) / c.n;
  result.trajectory.time_s.resize(ref.x.size());
  for (int i = 0; i <= c.n; ++i)
    result.trajectory.time_s[static_cast<std::size_t>(i)] = problem.initial_time_s + dt_s * i;
  result.trajectory.x = ref.x;
  result.trajectory.u = ref.u;
  result.heat_load_seed_units = HeatLoadSeedUnits(model, ref);
  result.objective_value = settings.objective == Objective::kMinHeatLoad
                               ? result.heat_load_seed_units * 1e3 * s.time_s()
                               : s.SpeedToSi(ref.x.back()[models::kV]);
  result.total_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

ScpResult OptimizeMission(const mission::Mission& mission, const models::EntryModel& model,
                          const ScpSettings& settings) {
  const ScpProblem problem = ProblemFromMission(mission, model.scaling());
  if (!mission.free_final_time()) return Optimize(model, problem, settings);
  return OptimizeFreeFinalTime(model, problem, settings, FreeTimeSettingsFromMission(mission));
}

}  // namespace corridor::scp
