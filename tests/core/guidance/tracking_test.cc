// Tests of core/guidance/tracking.cc: the tracking QCQP (Problems 6.1/6.2)
// solved about the nominal reference, and about another trajectory.
#include "core/guidance/tracking.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/guidance/closed_loop.h"

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

TEST(Tracking, ResampleInterpolatesLinearly) {
  scp::NodeTrajectory t;
  t.time_s = {0.0, 10.0, 20.0};
  t.x = {models::Vector7::Zero(), models::Vector7::Constant(1.0), models::Vector7::Constant(3.0)};
  t.u = {0.0, 1.0, 3.0};
  const scp::NodeTrajectory r = Resample(t, 5.0, 20.0, 3);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_DOUBLE_EQ(r.time_s[1], 10.0);
  EXPECT_DOUBLE_EQ(r.x[0][0], 0.5);
  EXPECT_DOUBLE_EQ(r.x[2][3], 2.0);
  EXPECT_DOUBLE_EQ(r.u[3], 3.0);
}

// The nominal reference, on the grid of the first guidance cycle.
class TrackingProblem : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mission_ = new mission::Mission(mission::LoadMission(kMission));
    model_ = new models::EntryModel(mission_->model);
    const scp::NodeTrajectory reference =
        OptimizeReference(*mission_, *model_, scp::ParseScpSettings(*mission_->optimizer));
    grid_ = new scp::NodeTrajectory(Resample(reference, 0.0, mission_->flight_time_s, 200));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete model_;
    delete mission_;
  }

  // The entry state off the reference: 1.5 km high, 40 m/s fast, 0.1 deg
  // shallower.
  static models::Vector7 Perturbed() {
    models::Vector7 x = grid_->x.front();
    const models::Scaling& s = model_->scaling();
    x[models::kR] += 1500.0 / s.length_m();
    x[models::kV] += 40.0 / s.speed_m_s();
    x[models::kGamma] += 0.1 * models::kDegToRad;
    return x;
  }

  static mission::Mission* mission_;
  static models::EntryModel* model_;
  static scp::NodeTrajectory* grid_;
};

mission::Mission* TrackingProblem::mission_ = nullptr;
models::EntryModel* TrackingProblem::model_ = nullptr;
scp::NodeTrajectory* TrackingProblem::grid_ = nullptr;

TEST_F(TrackingProblem, LinearizingAboutTheReferenceIsTheDefault) {
  const TrackingSettings settings;
  const TrackingResult a =
      SolveTracking(*model_, *grid_, Perturbed(), mission_->limits, settings, nullptr);
  const TrackingResult b =
      SolveTracking(*model_, *grid_, Perturbed(), mission_->limits, settings, grid_);
  ASSERT_TRUE(a.usable);
  ASSERT_TRUE(b.usable);
  ASSERT_EQ(a.plan.size(), b.plan.size());
  for (std::size_t i = 0; i < a.plan.size(); ++i) {
    EXPECT_EQ(a.plan.x[i], b.plan.x[i]) << "node " << i;
    EXPECT_EQ(a.plan.u[i], b.plan.u[i]) << "node " << i;
  }
  // The plan starts at the current state and corrects toward the reference.
  EXPECT_LT((a.plan.x.front() - Perturbed()).cwiseAbs().maxCoeff(), 1e-9);
}

// The entry state 1.5 km low and 40 m/s slow: the law wants more lift than
// the reference's bank gives.
models::Vector7 LowAndSlow(const scp::NodeTrajectory& grid, const models::Scaling& s) {
  models::Vector7 x = grid.x.front();
  x[models::kR] -= 1500.0 / s.length_m();
  x[models::kV] -= 40.0 / s.speed_m_s();
  x[models::kGamma] -= 0.1 * models::kDegToRad;
  return x;
}

// Nodes after the first where the plan's bank is on the other side of zero
// from the reference's (by more than 1e-6 rad).
int SignCrossings(const scp::NodeTrajectory& plan, const scp::NodeTrajectory& ref) {
  int n = 0;
  for (std::size_t i = 1; i < plan.size(); ++i) {
    const double p = plan.x[i][models::kSigma], r = ref.x[i][models::kSigma];
    if ((r >= 0.0 && p < -1e-6) || (r < 0.0 && p > 1e-6)) ++n;
  }
  return n;
}

TEST_F(TrackingProblem, KeepsTheBankOnTheReferencesSideOfZero) {
  TrackingSettings free_sign;
  free_sign.keep_reference_bank_sign = false;
  const models::Vector7 x0 = LowAndSlow(*grid_, model_->scaling());
  const TrackingResult crossing = SolveTracking(*model_, *grid_, x0, mission_->limits, free_sign);
  const TrackingResult kept = SolveTracking(*model_, *grid_, x0, mission_->limits, {});
  ASSERT_TRUE(crossing.usable);
  ASSERT_TRUE(kept.usable);
  // Without the constraint the linearized law reverses the bank against the
  // reference at some nodes (the tangent of cos(sigma) promises lift there).
  EXPECT_GT(SignCrossings(crossing.plan, *grid_), 0);
  EXPECT_EQ(SignCrossings(kept.plan, *grid_), 0);
  // Both still start from the measured state.
  EXPECT_LT((kept.plan.x.front() - x0).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(TrackingProblem, PathMarginTightensTheLinearizedLimits) {
  // The reference rides the dynamic-pressure limit late in the flight. With
  // a 5 % margin the plan's linearized dynamic pressure stays at or under
  // 95 % of the limit there; without it, it reaches above.
  TrackingSettings none;
  none.path_margin = {0.0, 0.0, 0.0};
  TrackingSettings five;
  five.path_margin = {0.0, 0.05, 0.0};
  const models::Vector7 x0 = grid_->x.front();
  const TrackingResult a = SolveTracking(*model_, *grid_, x0, mission_->limits, none);
  const TrackingResult b = SolveTracking(*model_, *grid_, x0, mission_->limits, five);
  ASSERT_TRUE(a.usable);
  ASSERT_TRUE(b.usable);
  const double q_max = mission_->limits.dynamic_pressure_Pa;
  auto linearized_q_peak = [&](const scp::NodeTrajectory& plan) {
    double peak = 0.0;
    for (std::size_t i = 2 * plan.size() / 3; i < plan.size(); ++i) {
      const models::PathValues p = model_->Path(grid_->x[i]);
      const models::Vector7 dx = plan.x[i] - grid_->x[i];
      peak = std::max(peak, p.dynamic_pressure_Pa + p.dynamic_pressure_gradient.dot(dx));
    }
    return peak;
  };
  EXPECT_GT(linearized_q_peak(a.plan), 0.97 * q_max);
  EXPECT_LE(linearized_q_peak(b.plan), 0.95 * q_max * (1.0 + 1e-6));
}

TEST_F(TrackingProblem, RejectsALinearizationOffTheGrid) {
  scp::NodeTrajectory shorter = *grid_;
  shorter.time_s.pop_back();
  shorter.x.pop_back();
  shorter.u.pop_back();
  EXPECT_THROW(
      SolveTracking(*model_, *grid_, Perturbed(), mission_->limits, TrackingSettings{}, &shorter),
      ApiError);
}

}  // namespace
}  // namespace corridor::guidance
