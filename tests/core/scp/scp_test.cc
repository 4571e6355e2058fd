// Tests of core/scp/scp.cc against the published results of Wang (2018),
// chapter 5, as restated in shared/reference/rlv-entry-benchmark.md: each
// objective with the seed's algorithm, terminal and path constraints at every
// node, mesh consistency, and the plant propagation of the optimal controls.
#include "core/scp/scp.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "bench/core/scp/mission_sweep.h"
#include "core/common/error.h"
#include "core/scp/settings_ranges.h"
#include "core/scp/verification.h"
#include "core/solver/cbf.h"

namespace corridor::scp {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

struct Fixture {
  mission::Mission mission = mission::LoadMission(kMission);
  models::EntryModel model{mission.model};
  ScpProblem problem = ProblemFromMission(mission, model.scaling());

  // The same mission with another target (the benchmark lists only one).
  void Retarget(double longitude_deg, double latitude_deg) {
    mission.target.longitude_deg = longitude_deg;
    mission.target.latitude_deg = latitude_deg;
    problem = ProblemFromMission(mission, model.scaling());
  }
};

ScpResult RunScp(const Fixture& f, Objective objective, Algorithm algorithm, int intervals = 200) {
  ScpSettings s;
  s.objective = objective;
  s.algorithm = algorithm;
  s.intervals = intervals;
  s.discretization = Discretization::kExact;
  return Optimize(f.model, f.problem, s);
}

// Terminal conditions exact and path constraints held at every node.
void ExpectFeasible(const Fixture& f, const ScpResult& r) {
  const plant::FlightState last = plant::FlightState::FromScaled(
      r.trajectory.x.back(), r.trajectory.time_s.back(), f.model.scaling());
  const mission::Target& t = f.mission.target;
  EXPECT_NEAR(last.altitude_m, t.altitude_m, 10.0);
  EXPECT_NEAR(last.longitude_deg, t.longitude_deg, 0.01);
  EXPECT_NEAR(last.latitude_deg, t.latitude_deg, 0.01);
  EXPECT_NEAR(last.flight_path_deg, t.flight_path_deg, 0.01);
  EXPECT_NEAR(last.heading_deg, t.heading_deg, 0.01);
  const mission::Limits& lim = f.mission.limits;
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    const models::PathValues p = f.model.Path(r.trajectory.x[i]);
    EXPECT_LE(p.heat_rate_W_m2, lim.heat_rate_W_m2 * (1 + 1e-3)) << "node " << i;
    EXPECT_LE(p.dynamic_pressure_Pa, lim.dynamic_pressure_Pa * (1 + 1e-3)) << "node " << i;
    EXPECT_LE(p.normal_load_g, lim.normal_load_g * (1 + 1e-3)) << "node " << i;
    EXPECT_LE(std::abs(r.trajectory.x[i][models::kSigma]) * models::kRadToDeg,
              lim.bank_max_deg + 1e-6);
    EXPECT_LE(std::abs(r.trajectory.u[i]) * models::kRadToDeg / f.model.scaling().time_s(),
              lim.bank_rate_max_deg_s + 1e-6);
  }
  // The dynamics hold to the transcription: the nonlinear trapezoidal
  // defects of the converged iterate are negligible.
  ASSERT_FALSE(r.history.empty());
  EXPECT_LT(r.history.back().defect_norm, 1e-4);
}

// The optimal bank history flown through the CVODE plant (actuator included;
// the piecewise-linear command is rate-feasible, so the actuator follows it
// exactly) ends where the optimizer said: the exact discretization's defects
// are RK4's (millimetres over the flight, transcription_test.cc), and the
// remaining gap is the SCP's convergence tolerance on the last step (Table
// 5.2: 100-200 m, 0.05-0.1 deg, 1 m/s). The bounds are issue 13's: 100 m,
// 0.01 deg of longitude and latitude, 2 m/s, 0.05 deg of flight path and
// heading, and every flown path peak within 0.5 % of the optimizer's.
void ExpectFlownMatchesOptimized(const Fixture& f, const ScpResult& r) {
  const Verification v = Verify(f.mission, f.model, r);
  const plant::FlightState& flown = v.propagated.flight.final_state;
  const plant::FlightState& opt = v.optimized.flight.final_state;
  EXPECT_EQ(v.propagated.flight.termination, plant::Termination::kFinalTime);
  EXPECT_NEAR(flown.altitude_m, opt.altitude_m, 100.0);
  EXPECT_NEAR(flown.longitude_deg, opt.longitude_deg, 0.01);
  EXPECT_NEAR(flown.latitude_deg, opt.latitude_deg, 0.01);
  EXPECT_NEAR(flown.speed_m_s, opt.speed_m_s, 2.0);
  EXPECT_NEAR(flown.flight_path_deg, opt.flight_path_deg, 0.05);
  EXPECT_NEAR(flown.heading_deg, opt.heading_deg, 0.05);
  // The optimizer's trajectory between its nodes is its own interval
  // propagation (the exact discretization); its path peaks, sampled at the
  // RK4 substeps, against the plant's located peaks.
  const double dt = r.trajectory.time_s[1] - r.trajectory.time_s[0];
  const int substeps = ExactSubsteps(dt);
  const double dt_scaled = f.model.scaling().TimeToScaled(dt);
  double peaks[3] = {0.0, 0.0, 0.0};
  for (std::size_t i = 0; i + 1 < r.trajectory.size(); ++i) {
    for (int k = 0; k <= substeps; ++k) {
      const models::Vector7 x = PropagateInterval(f.model, r.trajectory.x[i], r.trajectory.u[i],
                                                  dt_scaled * k / substeps, std::max(k, 1), false)
                                    .end;
      const models::PathValues p = f.model.Path(x);
      peaks[0] = std::max(peaks[0], p.heat_rate_W_m2);
      peaks[1] = std::max(peaks[1], p.dynamic_pressure_Pa);
      peaks[2] = std::max(peaks[2], p.normal_load_g);
    }
  }
  const plant::FlightSummary& a = v.propagated.flight;
  EXPECT_NEAR(a.heat_rate_W_m2.value / peaks[0], 1.0, 0.005);
  EXPECT_NEAR(a.dynamic_pressure_Pa.value / peaks[1], 1.0, 0.005);
  EXPECT_NEAR(a.normal_load_g.value / peaks[2], 1.0, 0.005);
  // At the nodes, where the limits are imposed, they hold; between them the
  // flown excess (reported by `corridor optimize`) stays within the same 0.5 %.
  EXPECT_LT(v.flown_excess.heat_rate, 0.005);
  EXPECT_LT(v.flown_excess.dynamic_pressure, 0.005);
  EXPECT_LT(v.flown_excess.normal_load, 0.005);
}

TEST(Scp, MinimumFinalSpeedBasicReproducesExample1) {
  const Fixture f;
  const ScpResult r = RunScp(f, Objective::kMinFinalSpeed, Algorithm::kBasic);
  EXPECT_TRUE(r.converged()) << r.message;
  EXPECT_LE(r.iterations, 30);
  // Published 617.22 m/s (GPOPS 628.54); issue 13's acceptance range for the
  // flight-verified optimum is [608, 626] m/s.
  EXPECT_GE(r.objective_value, 608.0);
  EXPECT_LE(r.objective_value, 626.0);
  ExpectFeasible(f, r);
  ExpectFlownMatchesOptimized(f, r);
}

TEST(Scp, MaximumFinalSpeedLineSearchReproducesSection56) {
  const Fixture f;
  const ScpResult r = RunScp(f, Objective::kMaxFinalSpeed, Algorithm::kLineSearch);
  EXPECT_TRUE(r.converged()) << r.message;
  EXPECT_LE(r.iterations, 30);
  // Published 947.57 m/s; the optimum is the dynamic-pressure limit at the
  // final node, sqrt(2 qmax / rho(25 km)).
  EXPECT_NEAR(r.objective_value, 947.57, 0.005 * 947.57);
  const double rho25 = models::Us76Atmosphere().Density(25000.0);
  EXPECT_NEAR(r.objective_value, std::sqrt(2.0 * 18000.0 / rho25), 0.5);
  ExpectFeasible(f, r);
  ExpectFlownMatchesOptimized(f, r);
}

TEST(Scp, MaximumFinalSpeedTrustRegionReproducesSection56) {
  const Fixture f;
  const ScpResult r = RunScp(f, Objective::kMaxFinalSpeed, Algorithm::kTrustRegion);
  EXPECT_TRUE(r.converged()) << r.message;
  EXPECT_LE(r.iterations, 30);
  EXPECT_NEAR(r.objective_value, 947.86, 0.005 * 947.86);
  ExpectFeasible(f, r);
  ExpectFlownMatchesOptimized(f, r);
}

TEST(Scp, MinimumHeatLoadBasicReachesExample2) {
  const Fixture f;
  const ScpResult r = RunScp(f, Objective::kMinHeatLoad, Algorithm::kBasic);
  EXPECT_TRUE(r.converged()) << r.message;
  EXPECT_LE(r.iterations, 30);
  // Published 1306.25 in the seed's unit (kW/m^2 over dimensionless time);
  // an independent implementation of the benchmark model finds 1310-1312.
  EXPECT_NEAR(r.heat_load_seed_units / 1311.0, 1.0, 0.005) << r.heat_load_seed_units;
  EXPECT_NEAR(r.objective_value, r.heat_load_seed_units * 1e3 * f.model.scaling().time_s(), 1.0);
  ExpectFeasible(f, r);
  ExpectFlownMatchesOptimized(f, r);
}

TEST(Scp, MinimumHeatLoadWithoutStepAccelerationCrawls) {
  // The reason step acceleration is on for this objective: without it the
  // basic iteration is still moving (slowly, along one direction) after 30
  // iterations.
  const Fixture f;
  ScpSettings s;
  s.objective = Objective::kMinHeatLoad;
  s.discretization = Discretization::kExact;
  s.step_acceleration = false;
  s.max_iterations = 30;  // the limit before lead8 (the default is now 100)
  const ScpResult plain = Optimize(f.model, f.problem, s);
  const ScpResult accelerated = RunScp(f, Objective::kMinHeatLoad, Algorithm::kBasic);
  EXPECT_FALSE(plain.converged());
  ASSERT_TRUE(accelerated.converged());
  // Both are on the same shallow valley: what the plain iteration lacks is
  // the step tolerance, not the objective, which after 30 iterations is
  // within 0.1 % of the accelerated optimum.
  EXPECT_NEAR(plain.heat_load_seed_units / accelerated.heat_load_seed_units, 1.0, 1e-3);
}

TEST(Scp, ConvergesForOtherTargets) {
  // 10 deg / 68 deg: both basic objectives converge.
  Fixture f;
  f.Retarget(10.0, 68.0);
  for (Objective o : {Objective::kMinFinalSpeed, Objective::kMinHeatLoad}) {
    const ScpResult r = RunScp(f, o, Algorithm::kBasic);
    EXPECT_TRUE(r.converged()) << ToString(o) << ": " << r.message;
    ExpectFeasible(f, r);
  }
  // 13 deg / 70.5 deg: the first subproblem about the initial guess is
  // infeasible whatever the trust region; the retry with a shorter terminal
  // reach recovers it (this ended "solver_failure" before). With the exact
  // discretization min heat load then stops at the iteration limit here (one
  // of the targets of issue 13's convergence sweep, not yet done; see
  // docs/scp.md), so only the recovery is asserted.
  f.Retarget(13.0, 70.5);
  const ScpResult r = RunScp(f, Objective::kMinHeatLoad, Algorithm::kBasic);
  EXPECT_NE(r.status, ScpStatus::kSolverFailure) << r.message;
  ASSERT_GE(r.history.size(), 2u);
  EXPECT_TRUE(r.history.front().accepted);
}

// The trapezoid's mesh consistency (the exact discretization at N = 400 stops
// at the iteration limit; docs/scp.md).
TEST(Scp, MeshRefinementChangesTheObjectiveLittle) {
  Fixture f;
  auto run = [&](int intervals) {
    ScpSettings s;
    s.discretization = Discretization::kTrapezoid;
    s.intervals = intervals;
    return Optimize(f.model, f.problem, s);
  };
  const ScpResult coarse = run(200);
  const ScpResult fine = run(400);
  ASSERT_TRUE(coarse.converged());
  ASSERT_TRUE(fine.converged());
  EXPECT_NEAR(fine.objective_value / coarse.objective_value, 1.0, 0.005);
  // The trapezoid's transcription error is second order in the step: the
  // finer mesh flies closer to its prediction (about fourfold).
  const Verification vc = Verify(f.mission, f.model, coarse);
  const Verification vf = Verify(f.mission, f.model, fine);
  EXPECT_LT(std::abs(vf.propagated.flight.final_state.altitude_m - 25000.0),
            0.5 * std::abs(vc.propagated.flight.final_state.altitude_m - 25000.0));
}

TEST(Scp, InitialGuessStartsAtEntryOnTheGrid) {
  const Fixture f;
  ScpSettings s;
  const NodeTrajectory g = InitialGuess(f.model, f.problem, s);
  ASSERT_EQ(g.size(), 201u);
  EXPECT_EQ(g.x.front(), f.problem.initial_state);
  EXPECT_DOUBLE_EQ(g.time_s.back(), 1600.0);
  EXPECT_DOUBLE_EQ(g.time_s[1], 8.0);
}

TEST(Scp, ExportedSubproblemReplaysToTheSameObjective) {
  // One basic iteration without the control term: the subproblem's objective
  // is -V_N + w_p sum_i ||(x_i - x_i^0) ./ delta||^2 of its solution, which
  // (no acceleration on this objective) is the result trajectory, about the
  // initial guess x^0.
  const Fixture f;
  ScpSettings s;
  s.algorithm = Algorithm::kBasic;
  s.objective = Objective::kMaxFinalSpeed;
  s.control_regularization = 0.0;
  s.max_iterations = 1;
  s.export_directory = (std::filesystem::temp_directory_path() /
                        ("corridor_scp_export_" + std::to_string(::getpid())))
                           .string();
  const ScpResult r = Optimize(f.model, f.problem, s);
  ASSERT_EQ(r.history.size(), 1u);
  ASSERT_EQ(r.history.front().solver_status, "optimal");
  // Every attempt is exported; the accepted one is the first
  // (iteration_001.cbf) or, when that was infeasible, the widened retry whose
  // scale the record holds. The first attempt replays to what the SCP saw.
  const double scale = r.history.front().trust_radius_scale;
  const std::string first = s.export_directory + "/iteration_001.cbf";
  const std::string file = scale == 1.0 ? first
                                        : fmt::format("{}/iteration_001_widened_{:g}_reach_1.cbf",
                                                      s.export_directory, scale);
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  const socp::Result replay_first =
      socp::Solve(socp::ToStandardForm(socp::ReadCbfFile(first)).problem);
  const socp::StandardFormProgram program = socp::ToStandardForm(socp::ReadCbfFile(file));
  const socp::Result replay = socp::Solve(program.problem);
  std::filesystem::remove_all(s.export_directory);
  // The proximal term is the subproblem's quadratic diagonal, which CBF
  // writes as 1400 epigraph cones (socp::FromProblem); that form is harder for
  // the solver than the one the SCP solved, and it stops at a gap of about
  // 5e-7 (`optimal_inaccurate`), the objective still within 1e-7 (below).
  EXPECT_TRUE(replay.status == socp::Status::kOptimal ||
              replay.status == socp::Status::kOptimalInaccurate)
      << socp::ToString(replay.status);
  if (scale != 1.0) {
    EXPECT_EQ(replay_first.status, socp::Status::kPrimalInfeasible);
  }
  const NodeTrajectory guess = InitialGuess(f.model, f.problem, s);
  const models::Scaling& sc = f.model.scaling();
  models::Vector7 delta;
  for (int j = 0; j < 7; ++j) {
    const double v = s.trust_region[static_cast<std::size_t>(j)];
    delta[j] = scale *
               (j == 0 ? v / sc.length_m() : (j == 3 ? v / sc.speed_m_s() : v * models::kDegToRad));
  }
  double proximal = 0.0;
  for (std::size_t i = 0; i < guess.size(); ++i)
    proximal += (r.trajectory.x[i] - guess.x[i]).cwiseQuotient(delta).squaredNorm();
  // The objectives agree far below 1e-6 on a dimensionless speed of about
  // 0.1.
  EXPECT_NEAR(replay.objective, -r.trajectory.x.back()[models::kV] + s.proximal_weight * proximal,
              1e-6);
}

TEST(Scp, ElasticSubproblemsKeepTheExactSolutionWhenItIsFeasible) {
  // An exact penalty: with the weight far above the terminal and path
  // multipliers, the elastic subproblem's solution is the exact one whenever
  // the exact subproblem is feasible in the same trust region. Linearized
  // about a converged trajectory (which meets the terminal conditions), one
  // step of each must agree.
  Fixture f;
  ScpSettings s;
  s.intervals = 100;
  const ScpResult converged = Optimize(f.model, f.problem, s);
  ASSERT_TRUE(converged.converged()) << converged.message;
  s.max_iterations = 1;
  const ScpResult exact = Optimize(f.model, f.problem, s, &converged.trajectory);
  f.problem.elastic_weight = 1.0;
  const ScpResult elastic = Optimize(f.model, f.problem, s, &converged.trajectory);
  ASSERT_EQ(exact.history.size(), 1u);
  ASSERT_EQ(elastic.history.size(), 1u);
  EXPECT_DOUBLE_EQ(exact.history.front().trust_radius_scale, 1.0);
  ASSERT_EQ(exact.trajectory.size(), elastic.trajectory.size());
  models::Vector7 largest = models::Vector7::Zero();
  for (std::size_t i = 0; i < exact.trajectory.size(); ++i) {
    largest = largest.cwiseMax((exact.trajectory.x[i] - elastic.trajectory.x[i]).cwiseAbs());
  }
  // In metres and degrees: well inside the convergence tolerance.
  const models::Scaling& sc = f.model.scaling();
  EXPECT_LT(largest[models::kR] * sc.length_m(), 10.0);
  EXPECT_LT(largest[models::kV] * sc.speed_m_s(), 0.1);
  for (int j : {models::kTheta, models::kPhi, models::kGamma, models::kPsi}) {
    EXPECT_LT(largest[j] * models::kRadToDeg, 5e-3) << "state " << j;
  }
  EXPECT_NEAR(elastic.objective_value, exact.objective_value, 0.05);
}

TEST(Scp, ElasticSubproblemIsSolvedWhereTheExactOneIsInfeasible) {
  // Eighty seconds from the entry interface cannot reach the target.
  Fixture f;
  f.problem.final_time_s = 80.0;
  ScpSettings s;
  s.intervals = 20;
  s.max_iterations = 1;
  s.initial_guess_bank_deg = std::array<double, 2>{0.0, 0.0};
  const ScpResult exact = Optimize(f.model, f.problem, s);
  EXPECT_EQ(exact.status, ScpStatus::kSolverFailure);
  ASSERT_FALSE(exact.history.empty());
  EXPECT_EQ(exact.history.front().solver_status, "primal_infeasible");
  f.problem.elastic_weight = 1.0;
  const ScpResult elastic = Optimize(f.model, f.problem, s);
  EXPECT_NE(elastic.status, ScpStatus::kSolverFailure) << elastic.message;
  ASSERT_EQ(elastic.trajectory.size(), 21u);
  EXPECT_LT((elastic.trajectory.x.front() - f.problem.initial_state).cwiseAbs().maxCoeff(), 1e-9);
  // The bank limits stay hard.
  for (std::size_t i = 0; i < elastic.trajectory.size(); ++i) {
    EXPECT_LE(std::abs(elastic.trajectory.x[i][models::kSigma]) * models::kRadToDeg,
              f.mission.limits.bank_max_deg + 1e-6);
    EXPECT_LE(std::abs(elastic.trajectory.u[i]) * models::kRadToDeg / f.model.scaling().time_s(),
              f.mission.limits.bank_rate_max_deg_s + 1e-6);
  }
}

TEST(ScpSettings, ValidationAndParsing) {
  ScpSettings s;
  s.intervals = 2;
  EXPECT_THROW(s.Validate(), ApiError);
  const std::string text = "optimizer:\n  nodes: 100\n  algorithm: trust-region\n  bogus: 1\n";
  const ConfigNode root = ConfigNode::LoadString(text, "m.yaml");
  try {
    ParseScpSettings(root.Child("optimizer"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("optimizer.bogus"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("m.yaml:4"), std::string::npos) << e.what();
  }
  const ConfigNode ok =
      ConfigNode::LoadString("optimizer:\n  nodes: 100\n  algorithm: trust-region\n", "m.yaml");
  const ScpSettings parsed = ParseScpSettings(ok.Child("optimizer"));
  EXPECT_EQ(parsed.intervals, 100);
  EXPECT_EQ(parsed.algorithm, Algorithm::kTrustRegion);
  EXPECT_EQ(parsed.Tolerance()[0], 200.0);
  // Step acceleration: unset means on for min-heat-load only; an explicit
  // value wins.
  EXPECT_FALSE(parsed.StepAcceleration());
  const ConfigNode heat =
      ConfigNode::LoadString("optimizer:\n  objective: min-heat-load\n", "m.yaml");
  EXPECT_TRUE(ParseScpSettings(heat.Child("optimizer")).StepAcceleration());
  const ConfigNode off = ConfigNode::LoadString(
      "optimizer:\n  objective: min-heat-load\n  step_acceleration: false\n", "m.yaml");
  EXPECT_FALSE(ParseScpSettings(off.Child("optimizer")).StepAcceleration());
  const ConfigNode bad =
      ConfigNode::LoadString("optimizer:\n  step_acceleration: sometimes\n", "m.yaml");
  EXPECT_THROW(ParseScpSettings(bad.Child("optimizer")), InputError);
  // The discretization: exact unless the mission says otherwise; an unknown
  // name is an input error naming the field.
  EXPECT_EQ(parsed.discretization, Discretization::kExact);
  const ConfigNode trap =
      ConfigNode::LoadString("optimizer:\n  discretization: trapezoid\n", "m.yaml");
  EXPECT_EQ(ParseScpSettings(trap.Child("optimizer")).discretization, Discretization::kTrapezoid);
  const ConfigNode rk = ConfigNode::LoadString("optimizer:\n  discretization: euler\n", "m.yaml");
  try {
    ParseScpSettings(rk.Child("optimizer"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("optimizer.discretization"), std::string::npos)
        << e.what();
  }
  // proximal_decay: one range, [kProximalDecayMin, 1], for the parser and Validate().
  ScpSettings decay;
  decay.proximal_decay = 0.5 * kProximalDecayMin;
  EXPECT_THROW(decay.Validate(), ApiError);
  const ConfigNode low = ConfigNode::LoadString(
      fmt::format("optimizer:\n  proximal_decay: {}\n", 0.5 * kProximalDecayMin), "m.yaml");
  EXPECT_THROW(ParseScpSettings(low.Child("optimizer")), InputError);
}

// Every numeric setting has one range, which both the mission parser and
// Validate() apply: each bound is accepted by both, and a value just outside
// it is rejected by both (InputError naming the field, ApiError).
TEST(ScpSettings, ParserAndValidateShareEveryRange) {
  ScpSettings defaults;
  EXPECT_NO_THROW(defaults.Validate());
  auto parse = [](const std::string& key, const std::string& value) {
    const ConfigNode root =
        ConfigNode::LoadString(fmt::format("optimizer:\n  {}: {}\n", key, value), "m.yaml");
    return ParseScpSettings(root.Child("optimizer"));
  };
  auto expect_rejected = [&](const std::string& key, const std::string& value, ScpSettings s) {
    EXPECT_THROW(s.Validate(), ApiError) << key << " = " << value;
    try {
      parse(key, value);
      ADD_FAILURE() << key << " = " << value << " parsed";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "optimizer." + key) << e.what();
    }
  };
  ASSERT_FALSE(ScpRealSettings().empty());
  for (const ScpRealSetting& d : ScpRealSettings()) {
    SCOPED_TRACE(d.key);
    EXPECT_GE(defaults.*d.member, d.min);
    EXPECT_LE(defaults.*d.member, d.max);
    for (const double bound : {d.min, d.max}) {
      ScpSettings s;
      s.*d.member = bound;
      EXPECT_NO_THROW(s.Validate());
      EXPECT_EQ(parse(d.key, fmt::format("{}", bound)).*d.member, bound);
    }
    const double below = d.min - std::max(0.5 * std::abs(d.min), 1e-15);
    const double above = d.max + std::max(0.5 * std::abs(d.max), 1e-15);
    for (const double outside : {below, above}) {
      ScpSettings s;
      s.*d.member = outside;
      expect_rejected(d.key, fmt::format("{}", outside), s);
    }
  }
  ASSERT_FALSE(ScpIntegerSettings().empty());
  for (const ScpIntegerSetting& d : ScpIntegerSettings()) {
    SCOPED_TRACE(d.key);
    for (const int bound : {d.min, d.max}) {
      ScpSettings s;
      s.*d.member = bound;
      EXPECT_NO_THROW(s.Validate());
      EXPECT_EQ(parse(d.key, std::to_string(bound)).*d.member, bound);
    }
    for (const int outside : {d.min - 1, d.max + 1}) {
      ScpSettings s;
      s.*d.member = outside;
      expect_rejected(d.key, std::to_string(outside), s);
    }
  }
  // The per-state vectors: one range for every entry.
  ScpSettings low;
  low.trust_region[3] = kPerStateSettingMin;
  EXPECT_NO_THROW(low.Validate());
  low.trust_region[3] = 0.5 * kPerStateSettingMin;
  EXPECT_THROW(low.Validate(), ApiError);
  const ConfigNode root = ConfigNode::LoadString(
      fmt::format("optimizer:\n  tolerance: {{speed_m_s: {}}}\n", 2.0 * kPerStateSettingMax),
      "m.yaml");
  try {
    ParseScpSettings(root.Child("optimizer"));
    ADD_FAILURE() << "parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "optimizer.tolerance.speed_m_s") << e.what();
  }
  ScpSettings high;
  high.tolerance = high.Tolerance();
  (*high.tolerance)[3] = 2.0 * kPerStateSettingMax;
  EXPECT_THROW(high.Validate(), ApiError);
}

// The Goldstein conditions (5.75) with merit 1 at the base point, slope -1
// and lambda = 0.4: at alpha = 1 the accepted window is
// [1 - 0.6, 1 - 0.4] = [0.4, 0.6].
TEST(Goldstein, RejectsTooShortAndTooLongSteps) {
  EXPECT_EQ(GoldsteinTest(1.0, -1.0, 1.0, 0.5, 0.4), GoldsteinOutcome::kAccepted);
  // 0.3 < 0.4: more decrease than (1 - lambda) of the linear model, too short.
  EXPECT_EQ(GoldsteinTest(1.0, -1.0, 1.0, 0.3, 0.4), GoldsteinOutcome::kTooShort);
  // 0.7 > 0.6: not a sufficient decrease, too long.
  EXPECT_EQ(GoldsteinTest(1.0, -1.0, 1.0, 0.7, 0.4), GoldsteinOutcome::kTooLong);
  // At alpha = 0.5 the window halves its offsets: [0.7, 0.8].
  EXPECT_EQ(GoldsteinTest(1.0, -1.0, 0.5, 0.75, 0.4), GoldsteinOutcome::kAccepted);
  EXPECT_EQ(GoldsteinTest(1.0, -1.0, 0.5, 0.65, 0.4), GoldsteinOutcome::kTooShort);
}

// phi(alpha) = 1 - 2 alpha + 1.5 alpha^2, slope -2, lambda 0.4, c 0.5:
//   alpha = 1:    phi = 0.5,     window [-0.2, 0.2]: too long;
//   alpha = 0.5:  phi = 0.375,   window [0.4, 0.6]:  too short (an
//                 Armijo-only search would stop here);
//   alpha = 0.75: phi = 0.34375, window [0.1, 0.4]:  accepted (bisection).
TEST(Goldstein, LineSearchBracketsBetweenTooShortAndTooLong) {
  std::vector<double> tested;
  auto phi = [&](double a) {
    tested.push_back(a);
    return 1.0 - 2.0 * a + 1.5 * a * a;
  };
  const LineSearchResult r = GoldsteinLineSearch(phi, 1.0, -2.0, 0.4, 0.5, 10);
  EXPECT_DOUBLE_EQ(r.step_length, 0.75);
  EXPECT_DOUBLE_EQ(r.merit, 0.34375);
  EXPECT_EQ(r.trials, 3);
  EXPECT_EQ(r.last, GoldsteinOutcome::kAccepted);
  EXPECT_EQ(tested, (std::vector<double>{1.0, 0.5, 0.75}));
  // Out of trials after 1 (too long) and 0.5 (too short): the tested 0.5,
  // which has a sufficient decrease, is taken.
  tested.clear();
  const LineSearchResult two = GoldsteinLineSearch(phi, 1.0, -2.0, 0.4, 0.5, 2);
  EXPECT_DOUBLE_EQ(two.step_length, 0.5);
  EXPECT_EQ(two.last, GoldsteinOutcome::kTooShort);
  EXPECT_TRUE(two.found());
}

TEST(Goldstein, NoUntestedStepWhenBacktrackingRunsOut) {
  // A merit that only grows: no step has a sufficient decrease; none is taken.
  int calls = 0;
  const LineSearchResult r = GoldsteinLineSearch(
      [&](double a) {
        ++calls;
        return 1.0 + a;
      },
      1.0, -1.0, 0.4, 0.5, 6);
  EXPECT_FALSE(r.found());
  EXPECT_EQ(r.step_length, 0.0);
  EXPECT_EQ(r.merit, 1.0);
  EXPECT_EQ(r.trials, 6);
  EXPECT_EQ(calls, 6);
  // A full step that decreases more than the model (phi = 1 - 3 alpha against
  // the window [-0.2, 0.2] at alpha = 1) is too short, and taken: it is the
  // longest step allowed.
  const LineSearchResult full =
      GoldsteinLineSearch([](double a) { return 1.0 - 3.0 * a; }, 1.0, -2.0, 0.4, 0.5, 6);
  EXPECT_DOUBLE_EQ(full.step_length, 1.0);
  EXPECT_EQ(full.last, GoldsteinOutcome::kTooShort);
  EXPECT_EQ(full.trials, 1);
}

// Algorithm 5.3, step 4, by hand. A reference without virtual control
// (eta = 0) with objective 0.5 and dynamics defects sum ||h_i||_1 = 0.01; at
// the reference the linearization is exact, so its model merit has the same
// terms. The candidate buys its dynamics with virtual control: ||eta|| =
// 0.008, nonlinear defects 0.006, nonlinear objective 0.45, linearized
// objective 0.44, and the linearized dynamics (with its nu) hold exactly.
// With w_eta = mu_1 = mu_2 = 100 and xi = 0.3:
//   phi(ref)  = 0.5 + 100 * 0.01                    = 1.5
//   phi(z)    = 0.45 + 100 * 0.008 + 100 * 0.006    = 1.85
//   phi^(ref) = 1.5,  phi^(z) = 0.44 + 100 * 0.008  = 1.24
//   actual = -0.35, predicted = 0.26, rho = -1.34615...: rejected.
// Without the w_eta ||eta|| term (the merit before issue 20) the same step
// would have had actual 0.45, predicted 1.06, rho 0.4245 >= 0.3: accepted.
TEST(TrustRegion, RatioCarriesTheVirtualControlPenalty) {
  ScpSettings s;
  s.algorithm = Algorithm::kTrustRegion;
  MeritTerms ref;
  ref.objective = 0.5;
  ref.dynamics_l1 = 0.01;
  MeritTerms z;
  z.objective = 0.45;
  z.virtual_control_norm = 0.008;
  z.dynamics_l1 = 0.006;
  MeritTerms z_model = z;
  z_model.objective = 0.44;
  z_model.dynamics_l1 = 0.0;
  EXPECT_DOUBLE_EQ(MeritValue(ref, s), 1.5);
  EXPECT_DOUBLE_EQ(MeritValue(z, s), 1.85);
  EXPECT_DOUBLE_EQ(MeritValue(z_model, s), 1.24);
  const TrustRegionStep step =
      EvaluateTrustRegionStep(MeritValue(ref, s), MeritValue(z, s), MeritValue(ref, s),
                              MeritValue(z_model, s), s.acceptance_ratio);
  EXPECT_NEAR(step.actual_decrease, -0.35, 1e-12);
  EXPECT_NEAR(step.predicted_decrease, 0.26, 1e-12);
  EXPECT_NEAR(step.ratio, -0.35 / 0.26, 1e-12);
  EXPECT_FALSE(step.accepted);
  const TrustRegionStep without = EvaluateTrustRegionStep(1.5, 1.05, 1.5, 0.44, 0.3);
  EXPECT_NEAR(without.ratio, 0.45 / 1.06, 1e-12);
  EXPECT_TRUE(without.accepted);
  // The terminal error enters with mu_T = merit_terminal_weight (100; 0 in
  // seed mode): 100 * 0.002 = 0.2.
  MeritTerms terminal;
  terminal.terminal_l1 = 0.002;
  EXPECT_DOUBLE_EQ(MeritValue(terminal, s), 0.2);
  ApplySeedMethod(s);
  EXPECT_DOUBLE_EQ(MeritValue(terminal, s), 0.0);
  // Acceptance as printed: actual >= xi predicted, even for a predicted
  // increase that the actual merit beats.
  EXPECT_TRUE(EvaluateTrustRegionStep(1.0, 1.01, 1.0, 1.1, 0.3).accepted);
  EXPECT_FALSE(EvaluateTrustRegionStep(1.0, 1.05, 1.0, 1.1, 0.3).accepted);
}

TEST(ScpSettings, SeedMethodPresetThenExplicitKeys) {
  ScpSettings s;
  s.objective = Objective::kMinHeatLoad;
  s.algorithm = Algorithm::kLineSearch;
  s.intervals = 100;
  s.discretization = Discretization::kExact;
  ApplySeedMethod(s);
  EXPECT_EQ(s.method, Method::kSeed);
  EXPECT_EQ(s.objective, Objective::kMinHeatLoad);  // problem fields untouched
  EXPECT_EQ(s.algorithm, Algorithm::kLineSearch);
  EXPECT_EQ(s.intervals, 100);
  EXPECT_EQ(s.discretization, Discretization::kTrapezoid);
  EXPECT_EQ(s.proximal_weight, 0.0);
  EXPECT_FALSE(s.StepAcceleration());
  EXPECT_FALSE(s.terminal_continuation);
  EXPECT_FALSE(s.terminal_penalty);
  EXPECT_FALSE(s.infeasibility_retries);
  EXPECT_EQ(s.merit_terminal_weight, 0.0);
  EXPECT_EQ(s.initial_guess, InitialGuessKind::kConstantControl);
  s.Validate();
  const ConfigNode seed = ConfigNode::LoadString(
      "optimizer:\n  method: seed\n  terminal_continuation: true\n  discretization: exact\n",
      "m.yaml");
  const ScpSettings parsed = ParseScpSettings(seed.Child("optimizer"));
  EXPECT_EQ(parsed.method, Method::kSeed);
  EXPECT_TRUE(parsed.terminal_continuation);  // the explicit key wins over the preset
  EXPECT_EQ(parsed.discretization, Discretization::kExact);
  EXPECT_FALSE(parsed.infeasibility_retries);
  EXPECT_EQ(parsed.proximal_weight, 0.0);
  const ConfigNode corridor = ConfigNode::LoadString(
      "optimizer:\n  method: corridor\n  infeasibility_retries: false\n", "m.yaml");
  const ScpSettings c = ParseScpSettings(corridor.Child("optimizer"));
  EXPECT_EQ(c.method, Method::kCorridor);
  EXPECT_FALSE(c.infeasibility_retries);
  EXPECT_TRUE(c.terminal_continuation);
  EXPECT_TRUE(c.terminal_penalty);
  EXPECT_EQ(c.proximal_weight, ScpSettings{}.proximal_weight);
  for (const char* bad : {"optimizer:\n  method: printed\n", "optimizer:\n  initial_guess: zero\n",
                          "optimizer:\n  initial_guess_bank_rate_deg_s: 120\n"}) {
    const ConfigNode b = ConfigNode::LoadString(bad, "m.yaml");
    try {
      ParseScpSettings(b.Child("optimizer"));
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("m.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("optimizer."), std::string::npos) << e.what();
    }
  }
}

// The printed initial guess: the constant control (bank rate) from the entry
// bank; at rate 0 the bank holds the entry bank on every node.
TEST(Scp, ConstantControlInitialGuessHoldsTheEntryBank) {
  Fixture f;
  ScpSettings s;
  ApplySeedMethod(s);
  s.intervals = 40;
  const NodeTrajectory g = InitialGuess(f.model, f.problem, s);
  ASSERT_EQ(g.size(), 41u);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(g.x[i][models::kSigma], f.problem.initial_state[models::kSigma], 1e-9);
    EXPECT_NEAR(g.u[i], 0.0, 1e-9);
  }
  // At 1 deg/s the bank reaches 40 deg after 40 s and 80 deg (the limit) at 80 s.
  s.initial_guess_bank_rate_deg_s = 1.0;
  const NodeTrajectory ramp = InitialGuess(f.model, f.problem, s);
  const double dt = ramp.time_s[1] - ramp.time_s[0];  // 40 s
  EXPECT_NEAR(ramp.x[1][models::kSigma] * models::kRadToDeg,
              f.problem.initial_state[models::kSigma] * models::kRadToDeg + dt, 1e-3);
  EXPECT_NEAR(ramp.x.back()[models::kSigma] * models::kRadToDeg, f.mission.limits.bank_max_deg,
              1e-3);
}

// The per-iteration API runs the same iterations as Optimize(): stepping by
// hand to the end gives the same history and optimum, and the run refuses a
// step after its end.
TEST(ScpOptimizer, SteppingByHandEqualsOptimize) {
  Fixture f;
  ScpSettings s;
  s.objective = Objective::kMaxFinalSpeed;
  s.algorithm = Algorithm::kTrustRegion;
  s.discretization = Discretization::kExact;
  const ScpResult whole = Optimize(f.model, f.problem, s);
  ASSERT_TRUE(whole.converged()) << whole.message;
  ScpOptimizer optimizer(f.model, f.problem, s);
  EXPECT_THROW(optimizer.Step(), ApiError);  // before Start()
  optimizer.Start();
  ASSERT_TRUE(optimizer.Step());
  // After one step the run is open: the result says so, the reference moved.
  const ScpResult one = optimizer.Result();
  EXPECT_EQ(one.status, ScpStatus::kMaxIterations);
  EXPECT_EQ(optimizer.iterations(), 1);
  ASSERT_EQ(optimizer.history().size(), 1u);
  while (optimizer.Step()) {
  }
  EXPECT_TRUE(optimizer.finished());
  EXPECT_EQ(optimizer.status(), ScpStatus::kConverged);
  const ScpResult stepped = optimizer.Result();
  EXPECT_EQ(stepped.iterations, whole.iterations);
  EXPECT_EQ(stepped.socp_solves, whole.socp_solves);
  EXPECT_DOUBLE_EQ(stepped.objective_value, whole.objective_value);
  ASSERT_EQ(stepped.history.size(), whole.history.size());
  for (std::size_t i = 0; i < whole.history.size(); ++i) {
    EXPECT_EQ(stepped.history[i].accepted, whole.history[i].accepted) << i;
    EXPECT_DOUBLE_EQ(stepped.history[i].merit, whole.history[i].merit) << i;
  }
  EXPECT_THROW(optimizer.Step(), ApiError);  // after the end
  // A guess off the grid is an API error.
  NodeTrajectory short_guess = stepped.trajectory;
  short_guess.x.pop_back();
  short_guess.u.pop_back();
  short_guess.time_s.pop_back();
  EXPECT_THROW(optimizer.Start(&short_guess), ApiError);
}

// Seed mode on the benchmark (docs/ablation.md): the printed constant-control
// guess (bank rate 0, so the entry bank of 0 deg, full lift up, is held) ends
// more than the 10 km trust region above the 25 km terminal altitude, so
// Algorithm 5.1's first subproblem, with the exact terminal conditions and
// the fixed box (5.46), is infeasible and the run ends with that status at
// subproblem 1 instead of running on. Corridor's default converges on the
// same problem (MinimumFinalSpeedBasicReproducesExample1).
TEST(Scp, SeedModeEndsAtAnInfeasibleFirstSubproblemWithAClearStatus) {
  Fixture f;
  ScpSettings s;
  ApplySeedMethod(s);
  const NodeTrajectory guess = InitialGuess(f.model, f.problem, s);
  const double final_altitude_m = f.model.scaling().AltitudeFromRadius(guess.x.back()[models::kR]);
  EXPECT_GT(final_altitude_m - f.mission.target.altitude_m, s.trust_region[0]);
  const ScpResult r = Optimize(f.model, f.problem, s);
  EXPECT_EQ(r.status, ScpStatus::kSolverFailure);
  ASSERT_EQ(r.history.size(), 1u);
  EXPECT_NE(r.history[0].solver_status.find("infeasible"), std::string::npos)
      << r.history[0].solver_status;
  EXPECT_NE(r.message.find("subproblem 1"), std::string::npos) << r.message;
}

// A guess that has left the models' domain (zero speed at one node: the
// flight-path and heading rates divide by the speed) has a non-finite
// linearization. The iteration ends with its own status and no subproblem is
// given to the solver, instead of an exception from the problem builder: an
// online guidance cycle then falls back to its last reference.
TEST(Scp, ANonFiniteLinearizationEndsTheRunWithAStatus) {
  Fixture f;
  ScpSettings s;
  s.intervals = 40;
  NodeTrajectory guess = InitialGuess(f.model, f.problem, s);
  guess.x[20][models::kV] = 0.0;
  ScpOptimizer optimizer(f.model, f.problem, s);
  optimizer.Start(&guess);
  EXPECT_FALSE(optimizer.Step());
  const ScpResult r = optimizer.Result();
  EXPECT_EQ(r.status, ScpStatus::kSolverFailure);
  EXPECT_EQ(r.socp_solves, 0);
  ASSERT_EQ(r.history.size(), 1u);
  EXPECT_EQ(r.history[0].solver_status, kNonFiniteLinearization);
  EXPECT_NE(r.message.find(kNonFiniteLinearization), std::string::npos) << r.message;
}

// FlyOnGrid's node i is the plant's state at the node's time, checked against
// the plant flown separately to that time (the same options as FlyOnGrid:
// tolerance 1e-8, the rate-limited actuator, no altitude floor). A sample
// taken before the node's time (the mutant scp-guess-grid-off-by-one: an
// output step of T / (N + 1), so the lag grows from 1 s at node 1 to 40 s at
// the last) is off by about 100 m of altitude at node 1 already.
TEST(Scp, FlownGridNodesAreThePlantStateAtTheNodeTimes) {
  const Fixture f;
  const int intervals = 40;  // 40 s steps
  const plant::BankCommand command({f.problem.initial_time_s, f.problem.final_time_s},
                                   {20.0, 60.0});
  const NodeTrajectory g = FlyOnGrid(f.model, f.problem, intervals, command);
  ASSERT_EQ(g.size(), 41u);
  plant::PlantOptions options;
  options.altitude_floor_m = -1e9;
  options.relative_tolerance = 1e-8;
  options.absolute_tolerance = 1e-8;
  options.bank_rate_limit_deg_s = f.problem.limits.bank_rate_max_deg_s;
  const plant::FlightState start = plant::FlightState::FromScaled(
      f.problem.initial_state, f.problem.initial_time_s, f.model.scaling());
  for (std::size_t i : {std::size_t{1}, std::size_t{7}, std::size_t{20}, std::size_t{40}}) {
    EXPECT_DOUBLE_EQ(g.time_s[i], f.problem.initial_time_s + 40.0 * static_cast<double>(i));
    options.output_step_s = g.time_s[i] - f.problem.initial_time_s;
    const plant::FlightSummary flown =
        plant::Fly(f.model, {}, options, start, command, g.time_s[i]);
    const plant::FlightState node =
        plant::FlightState::FromScaled(g.x[i], g.time_s[i], f.model.scaling());
    EXPECT_NEAR(node.altitude_m, flown.final_state.altitude_m, 1.0) << "node " << i;
    EXPECT_NEAR(node.speed_m_s, flown.final_state.speed_m_s, 0.01) << "node " << i;
    EXPECT_NEAR(node.longitude_deg, flown.final_state.longitude_deg, 1e-4) << "node " << i;
    EXPECT_NEAR(node.bank_deg, flown.final_state.bank_deg, 1e-3) << "node " << i;
  }
}

// The benchmark mission retargeted to the sweep mission `name`
// (bench/core/scp/mission_sweep.csv).
Fixture SweepFixture(const std::string& name) {
  const std::vector<sweep::SweepMission> missions = sweep::LoadSweep();
  EXPECT_GE(missions.size(), 12u);
  const auto it = std::find_if(missions.begin(), missions.end(),
                               [&name](const sweep::SweepMission& m) { return m.name == name; });
  if (it == missions.end()) throw std::runtime_error("no sweep mission " + name);
  Fixture f;
  f.mission = it->mission;
  f.problem = ProblemFromMission(f.mission, f.model.scaling());
  return f;
}

// A short subset of the mission sweep (bench/core/scp/mission_sweep.csv; the
// whole sweep is bench_core_scp's sweep/ benchmarks and the table in
// docs/scp.md): the 13 deg / 70.5 deg target with the trust-region
// algorithm, exact discretization, converges for max V(tf) to the
// dynamic-pressure bound at the final node, sqrt(2 q_max / rho(25 km)) =
// 947.69 m/s as on the benchmark (the target moves, the final altitude and
// q limit do not), and for min heat load (where the basic algorithm stops at
// the iteration limit); each meets its terminal and path constraints and
// flies what it plans.
TEST(ScpSweep, TrustRegionConvergesForTheOffsetTarget) {
  const Fixture f = SweepFixture("lon13-lat70.5");
  const ScpResult max_v = RunScp(f, Objective::kMaxFinalSpeed, Algorithm::kTrustRegion);
  ASSERT_TRUE(max_v.converged()) << max_v.message;
  EXPECT_NEAR(max_v.objective_value, 947.69, 0.5);
  ExpectFeasible(f, max_v);
  ExpectFlownMatchesOptimized(f, max_v);
  const ScpResult heat = RunScp(f, Objective::kMinHeatLoad, Algorithm::kTrustRegion);
  ASSERT_TRUE(heat.converged()) << heat.message;
  ExpectFeasible(f, heat);
  ExpectFlownMatchesOptimized(f, heat);
}

// Trust-region settings for max V(tf) with `intervals` intervals and
// `max_iterations` iterations (the tests of the terminal penalty).
ScpSettings MaxSpeedTrustRegion(int intervals, int max_iterations) {
  ScpSettings s;
  s.objective = Objective::kMaxFinalSpeed;
  s.algorithm = Algorithm::kTrustRegion;
  s.intervals = intervals;
  s.max_iterations = max_iterations;
  return s;
}

// The mission of the sweep on which every objective stopped at the
// trust-region iteration limit, 27-28 km short of the target, while the
// subproblems imposed the terminal conditions as equalities under the
// continuation (docs/scp.md). With the terminal penalty
// (ScpSettings::terminal_penalty) min V(tf) converges there, meets the
// terminal and path constraints and flies what it plans.
TEST(ScpSweep, TrustRegionConvergesWhereTheHardTerminalConditionsStalled) {
  const Fixture f = SweepFixture("lon14-lat71");
  const ScpResult r = RunScp(f, Objective::kMinFinalSpeed, Algorithm::kTrustRegion);
  ASSERT_TRUE(r.converged()) << r.message;
  ExpectFeasible(f, r);
  ExpectFlownMatchesOptimized(f, r);
  // Without the penalty the run stalls as before.
  ScpSettings hard;
  hard.objective = Objective::kMinFinalSpeed;
  hard.algorithm = Algorithm::kTrustRegion;
  hard.terminal_penalty = false;
  EXPECT_FALSE(Optimize(f.model, f.problem, hard).converged());
}

// A terminal penalty too light for the target (100 on the 14 deg / 71 deg
// mission at N = 100) first converges short of it: the steps fall within the
// tolerance with the target missed. The penalty is then raised and the trust
// region restarted until the run converges on the target.
TEST(TrustRegion, ATooLightTerminalPenaltyIsRaisedUntilTheTargetIsMet) {
  const Fixture f = SweepFixture("lon14-lat71");
  ScpSettings s = MaxSpeedTrustRegion(100, 80);
  s.terminal_penalty_weight = 100.0;
  const ScpResult r = Optimize(f.model, f.problem, s);
  ASSERT_TRUE(r.converged()) << r.message;
  ExpectFeasible(f, r);
  // Some accepted iteration before the last had every change within the
  // tolerance: a convergence refused because the target was missed.
  const StateVectorSi tol = s.Tolerance();
  int refused = 0;
  for (std::size_t i = 0; i + 1 < r.history.size(); ++i) {
    const IterationRecord& h = r.history[i];
    bool within = h.accepted && h.iteration > 1;
    for (std::size_t j = 0; j < 7; ++j) within = within && h.max_change[j] <= tol[j];
    refused += within ? 1 : 0;
  }
  EXPECT_GE(refused, 1);
}

// A run that stops at the iteration limit with its target beyond the range
// of full lift up ends kTerminalUnreachable and says by how much; one whose
// target is within that range keeps kMaxIterations. The benchmark's target
// at 12 deg of longitude is within it; at 60 deg it lies about 800 km beyond.
TEST(Scp, AnIterationLimitWithTheTargetOutOfReachEndsTerminalUnreachable) {
  for (const double longitude_deg : {12.0, 60.0}) {
    Fixture f;
    f.Retarget(longitude_deg, 70.0);
    ScpSettings s = MaxSpeedTrustRegion(50, 2);
    const ScpResult r = Optimize(f.model, f.problem, s);
    if (longitude_deg < 20.0) {
      EXPECT_EQ(r.status, ScpStatus::kMaxIterations) << r.message;
    } else {
      EXPECT_EQ(r.status, ScpStatus::kTerminalUnreachable) << r.message;
      EXPECT_NE(r.message.find("beyond the range of full lift up"), std::string::npos) << r.message;
    }
    EXPECT_FALSE(r.converged());
  }
}

// A terminal penalty far too light even after its three raises (1e-6 up to
// 1e-3 on the benchmark at N = 50) converges short of the target each time:
// the run ends kTerminalUnreachable and names the penalty it stopped at.
TEST(TrustRegion, AStallShortOfTheTargetAtTheLargestPenaltyEndsTerminalUnreachable) {
  const Fixture f;
  ScpSettings s = MaxSpeedTrustRegion(50, 200);
  s.terminal_penalty_weight = 1e-6;
  const ScpResult r = Optimize(f.model, f.problem, s);
  EXPECT_EQ(r.status, ScpStatus::kTerminalUnreachable) << r.message;
  EXPECT_LT(r.iterations, s.max_iterations);
  EXPECT_NE(r.message.find("at the largest terminal penalty (0.001)"), std::string::npos)
      << r.message;
}

}  // namespace
}  // namespace corridor::scp
