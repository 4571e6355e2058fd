// Tests of core/guidance/tracking.cc: the tracking QCQP (Problems 6.1/6.2)
// solved about the nominal reference, and about another trajectory.
#include "core/guidance/tracking.h"

#include <gtest/gtest.h>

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
