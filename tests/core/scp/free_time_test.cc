// Tests of core/scp/free_time.cc against a second method: fixed-time
// solutions of core/scp/scp.cc (Optimize with the exact discretization).
// With the bounds pinned, the free-final-time optimizer must recover the
// fixed-time optimum; with open bounds, its optimum must be no worse than the
// best of a sweep of fixed-time solves and its flight time must lie where the
// sweep puts the minimum. The duration sensitivity itself is checked against
// finite differences in transcription_test.cc.
#include "core/scp/free_time.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/common/error.h"
#include "core/scp/verification.h"

namespace corridor::scp {
namespace {

const std::string kMission =
    std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry-free-tf.yaml";

// A 16 s grid keeps the sweep fast; every solve below uses it. The
// max-final-speed objective converges in 6 to 13 iterations there (basic
// algorithm, exact discretization), the other two need 30 or more.
constexpr int kIntervals = 100;

struct Fixture {
  mission::Mission mission = mission::LoadMission(kMission);
  models::EntryModel model{mission.model};

  ScpSettings Settings(Objective objective) const {
    ScpSettings s;
    s.objective = objective;
    s.algorithm = Algorithm::kBasic;
    s.intervals = kIntervals;
    s.discretization = Discretization::kExact;
    return s;
  }
  ScpProblem ProblemAt(double flight_time_s) const {
    ScpProblem p = ProblemFromMission(mission, model.scaling());
    p.final_time_s = p.initial_time_s + flight_time_s;
    return p;
  }
};

// Pinned at 1625 s, where the maximum final speed depends on tf (891 m/s,
// against 947.7 m/s on the plateau below 1600 s), the free optimizer must
// return the fixed-time optimum.
TEST(FreeFinalTime, PinnedBoundsRecoverTheFixedTimeSolution) {
  const Fixture f;
  const ScpSettings settings = f.Settings(Objective::kMaxFinalSpeed);
  const ScpProblem problem = f.ProblemAt(1625.0);
  const ScpResult fixed = Optimize(f.model, problem, settings);
  ASSERT_TRUE(fixed.converged()) << fixed.message;
  FreeTimeSettings pinned;
  pinned.min_flight_time_s = pinned.max_flight_time_s = 1625.0;
  const ScpResult free = OptimizeFreeFinalTime(f.model, problem, settings, pinned);
  ASSERT_TRUE(free.converged()) << free.message;
  EXPECT_NEAR(free.trajectory.time_s.back(), 1625.0, 1e-9);
  // Both stop when every state changes by less than its tolerance (1 m/s for
  // the speed, 100 m for the altitude); the solutions agree to that.
  EXPECT_NEAR(free.objective_value, fixed.objective_value, 1.0);
  const models::Scaling& s = f.model.scaling();
  double worst_altitude_m = 0.0;
  for (std::size_t i = 0; i < free.trajectory.size(); ++i) {
    worst_altitude_m = std::max(worst_altitude_m,
                                std::abs(s.AltitudeFromRadius(free.trajectory.x[i][models::kR]) -
                                         s.AltitudeFromRadius(fixed.trajectory.x[i][models::kR])));
  }
  EXPECT_LT(worst_altitude_m, 200.0);
}

// The sweep of fixed-time maxima of the final speed: 947.69 m/s at 1550 and
// 1600 s (a plateau; the published fixed-time optimum at 1600 s), 808.6 m/s
// at 1650 s. The free optimum over [1500, 1700] s must be no worse than the
// best of the sweep, and its tf must lie where the sweep is at its best
// (within half a sweep step of the best points).
TEST(FreeFinalTime, OptimumIsNoWorseThanASweepOfFixedTimes) {
  const Fixture f;
  const ScpSettings settings = f.Settings(Objective::kMaxFinalSpeed);
  const double times[] = {1550.0, 1600.0, 1650.0};
  std::vector<double> values;
  for (double t : times) {
    const ScpResult r = Optimize(f.model, f.ProblemAt(t), settings);
    ASSERT_TRUE(r.converged()) << t << ": " << r.message;
    values.push_back(r.objective_value);
  }
  const double best = *std::max_element(values.begin(), values.end());
  double best_low = 1e9, best_high = -1e9;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i] >= best - 0.5) {
      best_low = std::min(best_low, times[i] - 25.0);
      best_high = std::max(best_high, times[i] + 25.0);
    }
  }
  // The sweep is not flat: tf matters.
  EXPECT_GT(best - *std::min_element(values.begin(), values.end()), 50.0);
  FreeTimeSettings open;
  open.min_flight_time_s = 1500.0;
  open.max_flight_time_s = 1700.0;
  const ScpResult free = OptimizeFreeFinalTime(f.model, f.ProblemAt(1650.0), settings, open);
  ASSERT_TRUE(free.converged()) << free.message;
  const double tf = free.trajectory.time_s.back();
  EXPECT_GE(free.objective_value, best - 0.5);
  EXPECT_GE(tf, best_low);
  EXPECT_LE(tf, best_high);
  // The free optimum is dynamically consistent at its own tf.
  EXPECT_LT(free.history.back().defect_norm, 1e-6);
}

// The shipped free-final-time benchmark (N = 200) as `corridor optimize`
// solves it, flown through the plant to its terminal event: the issue-13
// bounds (100 m altitude, 0.01 deg longitude and latitude, 2 m/s, 0.05 deg
// flight path and heading of the optimizer's final state, flown path peaks
// within 0.5 % of the optimizer's) and an event within 1 m of the
// interface altitude. Min V needs the interface clearance: its fixed-time
// optimum dips below 25 km and would end at the first crossing.
TEST(FreeFinalTime, ShippedBenchmarkIsFlightVerified) {
  const Fixture f;
  for (Objective objective : {Objective::kMaxFinalSpeed, Objective::kMinFinalSpeed}) {
    ScpSettings settings = ParseScpSettings(ConfigNode::LoadFile(kMission).Child("optimizer"));
    settings.objective = objective;
    const ScpResult r = OptimizeMission(f.mission, f.model, settings);
    ASSERT_TRUE(r.converged()) << ToString(objective) << ": " << r.message;
    const double tf = r.trajectory.time_s.back();
    EXPECT_GT(tf, f.mission.flight_time_bounds->min_s);
    EXPECT_LT(tf, f.mission.flight_time_bounds->max_s);
    const Verification v = Verify(f.mission, f.model, r);
    const plant::FlightState& flown = v.propagated.flight.final_state;
    const plant::FlightState& planned = v.optimized.flight.final_state;
    EXPECT_EQ(v.propagated.flight.termination, plant::Termination::kTerminalAltitude)
        << ToString(objective);
    EXPECT_NEAR(flown.altitude_m, f.mission.terminal->condition.level, 1.0);
    EXPECT_NEAR(flown.time_s, tf, 1.0) << ToString(objective);
    EXPECT_NEAR(flown.altitude_m, planned.altitude_m, 100.0);
    EXPECT_NEAR(flown.longitude_deg, planned.longitude_deg, 0.01);
    EXPECT_NEAR(flown.latitude_deg, planned.latitude_deg, 0.01);
    EXPECT_NEAR(flown.speed_m_s, planned.speed_m_s, 2.0);
    EXPECT_NEAR(flown.flight_path_deg, planned.flight_path_deg, 0.05);
    EXPECT_NEAR(flown.heading_deg, planned.heading_deg, 0.05);
    const mission::FlightReport& a = v.propagated;
    const mission::FlightReport& b = v.optimized;
    EXPECT_NEAR(a.flight.heat_rate_W_m2.value / b.flight.heat_rate_W_m2.value, 1.0, 0.005);
    EXPECT_NEAR(a.flight.dynamic_pressure_Pa.value / b.flight.dynamic_pressure_Pa.value, 1.0,
                0.005);
    EXPECT_NEAR(a.flight.normal_load_g.value / b.flight.normal_load_g.value, 1.0, 0.005);
  }
}

// A guess with zero speed at one node has a non-finite linearization: the
// run ends at subproblem 1 with that status, nothing given to the solver (as
// in the fixed-time optimizer, scp_test.cc).
TEST(FreeFinalTime, ANonFiniteLinearizationEndsTheRunWithAStatus) {
  const Fixture f;
  const ScpSettings settings = f.Settings(Objective::kMaxFinalSpeed);
  const ScpProblem problem = f.ProblemAt(1600.0);
  NodeTrajectory guess = InitialGuess(f.model, problem, settings);
  guess.x[50][models::kV] = 0.0;
  const ScpResult r = OptimizeFreeFinalTime(f.model, problem, settings, {}, &guess);
  EXPECT_EQ(r.status, ScpStatus::kSolverFailure);
  EXPECT_EQ(r.socp_solves, 0);
  ASSERT_EQ(r.history.size(), 1u);
  EXPECT_EQ(r.history[0].solver_status, kNonFiniteLinearization);
}

// The settings the fixed-time optimizer honours hold here too.
// - Retries: from the ramp-grid guess (it ends 5.8 km above the interface,
//   11 deg of longitude off) the first subproblem is infeasible in the plain
//   trust region; without the retries the run ends there after one solve, with
//   them it is solved in a widened one.
// - Continuation: one iteration from the optimum towards a target moved 5 km
//   up ends exactly at the new target with the exact terminal conditions, and
//   0.3 of the 10 km trust region (3 km) above the old one with the
//   continuation (the interface clearance is off, so the old trajectory is
//   not held above the new target).
// - Export: every solved subproblem is written as CBF.
TEST(FreeFinalTime, TerminalContinuationRetriesAndExportFollowTheSettings) {
  const Fixture f;
  const models::Scaling& s = f.model.scaling();
  ScpSettings settings = f.Settings(Objective::kMaxFinalSpeed);
  settings.max_iterations = 1;
  const ScpProblem problem = f.ProblemAt(1600.0);
  settings.infeasibility_retries = false;
  const ScpResult plain = OptimizeFreeFinalTime(f.model, problem, settings, {});
  EXPECT_EQ(plain.status, ScpStatus::kSolverFailure);
  EXPECT_EQ(plain.socp_solves, 1);
  settings.infeasibility_retries = true;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("free-time-export-{}", ::getpid());
  settings.export_directory = dir.string();
  const ScpResult retried = OptimizeFreeFinalTime(f.model, problem, settings, {});
  EXPECT_EQ(retried.status, ScpStatus::kMaxIterations) << retried.message;
  EXPECT_GT(retried.socp_solves, 1);
  EXPECT_TRUE(std::filesystem::exists(dir / "iteration_001.cbf"));
  std::filesystem::remove_all(dir);
  settings.export_directory.clear();

  settings.max_iterations = 30;
  FreeTimeSettings free_time;
  free_time.stay_above_interface = false;
  const ScpResult optimum = OptimizeFreeFinalTime(f.model, problem, settings, free_time);
  ASSERT_TRUE(optimum.converged()) << optimum.message;
  ScpProblem raised = problem;
  raised.final_time_s = optimum.trajectory.time_s.back();
  raised.target.altitude_m += 5000.0;
  settings.max_iterations = 1;
  auto final_altitude_m = [&](bool continuation) {
    settings.terminal_continuation = continuation;
    const ScpResult r =
        OptimizeFreeFinalTime(f.model, raised, settings, free_time, &optimum.trajectory);
    EXPECT_EQ(r.status, ScpStatus::kMaxIterations) << r.message;
    return s.AltitudeFromRadius(r.trajectory.x.back()[models::kR]);
  };
  EXPECT_NEAR(final_altitude_m(false), raised.target.altitude_m, 1.0);
  EXPECT_NEAR(final_altitude_m(true), problem.target.altitude_m + 0.3 * settings.trust_region[0],
              1.0);
  settings.step_acceleration = true;  // not implemented under a free final time
  EXPECT_THROW(OptimizeFreeFinalTime(f.model, problem, settings, {}), ApiError);
}

TEST(FreeFinalTime, ApiErrors) {
  const Fixture f;
  ScpSettings settings = f.Settings(Objective::kMinFinalSpeed);
  FreeTimeSettings bounds;
  settings.discretization = Discretization::kTrapezoid;
  EXPECT_THROW(OptimizeFreeFinalTime(f.model, f.ProblemAt(1600.0), settings, bounds), ApiError);
  settings.discretization = Discretization::kExact;
  settings.algorithm = Algorithm::kTrustRegion;
  EXPECT_THROW(OptimizeFreeFinalTime(f.model, f.ProblemAt(1600.0), settings, bounds), ApiError);
  settings.algorithm = Algorithm::kBasic;
  EXPECT_THROW(OptimizeFreeFinalTime(f.model, f.ProblemAt(2100.0), settings, bounds), ApiError);
  bounds.max_flight_time_s = 1000.0;
  EXPECT_THROW(bounds.Validate(), ApiError);
  bounds = {};
  bounds.trust_region_s = 0.0;
  EXPECT_THROW(bounds.Validate(), ApiError);
  const FreeTimeSettings from = FreeTimeSettingsFromMission(f.mission);
  EXPECT_DOUBLE_EQ(from.min_flight_time_s, 1200.0);
  EXPECT_DOUBLE_EQ(from.max_flight_time_s, 2000.0);
  mission::Mission fixed = f.mission;
  fixed.flight_time_bounds.reset();
  EXPECT_THROW(FreeTimeSettingsFromMission(fixed), ApiError);
}

}  // namespace
}  // namespace corridor::scp
