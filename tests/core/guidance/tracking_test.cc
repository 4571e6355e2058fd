// Tests of core/guidance/tracking.cc: the tracking QCQP (Problems 6.1/6.2)
// solved about the nominal reference, and about another trajectory.
#include "core/guidance/tracking.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "core/guidance/closed_loop.h"
#include "core/plant/plant.h"
#include "core/scp/transcription.h"
#include "core/scp/verification.h"

namespace corridor::guidance {
namespace {

const std::string kMission = std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";

// An exactly discretized reference holds each rate on its interval; resampled
// onto a grid whose nodes fall between the reference's, each new rate is the
// average held rate, so the bank still moves node to node as the reference's.
TEST(Tracking, ResampleAveragesHeldRates) {
  scp::NodeTrajectory t;
  t.time_s = {0.0, 10.0, 20.0};
  models::Vector7 x0 = models::Vector7::Zero(), x1 = x0, x2 = x0;
  x1[models::kSigma] = 10.0;  // rate 1 on [0, 10]
  x2[models::kSigma] = 40.0;  // rate 3 on [10, 20]
  t.x = {x0, x1, x2};
  t.u = {1.0, 3.0, 0.0};
  const scp::NodeTrajectory r = Resample(t, 5.0, 20.0, 2, scp::Discretization::kExact);
  ASSERT_EQ(r.size(), 3u);
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    const double step = r.time_s[i + 1] - r.time_s[i];
    EXPECT_NEAR(r.x[i][models::kSigma] + step * r.u[i], r.x[i + 1][models::kSigma], 1e-12) << i;
  }
  // [5, 12.5]: 5 s at rate 1 and 2.5 s at rate 3.
  EXPECT_NEAR(r.u[0], (5.0 * 1.0 + 2.5 * 3.0) / 7.5, 1e-12);
}

TEST(Tracking, ResampleInterpolatesLinearly) {
  scp::NodeTrajectory t;
  t.time_s = {0.0, 10.0, 20.0};
  t.x = {models::Vector7::Zero(), models::Vector7::Constant(1.0), models::Vector7::Constant(3.0)};
  t.u = {0.0, 1.0, 3.0};
  const scp::NodeTrajectory r = Resample(t, 5.0, 20.0, 3, scp::Discretization::kTrapezoid);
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
    // An exactly discretized reference, which the tracking tests below track
    // with the exact discretization too (Exact()).
    scp::ScpSettings settings =
        scp::ParseScpSettings(ConfigNode::LoadFile(kMission).Child("optimizer"));
    settings.discretization = scp::Discretization::kExact;
    const scp::NodeTrajectory reference = OptimizeReference(*mission_, *model_, settings);
    grid_ = new scp::NodeTrajectory(
        Resample(reference, 0.0, mission_->flight_time_s, 200, scp::Discretization::kExact));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete model_;
    delete mission_;
  }

  // The entry state off the reference: 1.5 km high, 40 m/s fast, 0.1 deg
  // shallower.
  static models::Vector7 Perturbed(double scale = 1.0) {
    models::Vector7 x = grid_->x.front();
    const models::Scaling& s = model_->scaling();
    x[models::kR] += scale * 1500.0 / s.length_m();
    x[models::kV] += scale * 40.0 / s.speed_m_s();
    x[models::kGamma] += scale * 0.1 * models::kDegToRad;
    return x;
  }

  static TrackingSettings Exact() {
    TrackingSettings t;
    t.discretization = scp::Discretization::kExact;
    return t;
  }

  static mission::Mission* mission_;
  static models::EntryModel* model_;
  static scp::NodeTrajectory* grid_;
};

mission::Mission* TrackingProblem::mission_ = nullptr;
models::EntryModel* TrackingProblem::model_ = nullptr;
scp::NodeTrajectory* TrackingProblem::grid_ = nullptr;

// The plan's bank history flown through the plant (nominal environment) from
// the plan's first state, and the largest differences at the plan's nodes:
// altitude (m), speed (m/s), flight path (deg).
struct PredictionError {
  double altitude_m = 0.0, speed_m_s = 0.0, flight_path_deg = 0.0;
};
PredictionError FlyPlan(const models::EntryModel& model, const mission::Mission& m,
                        const scp::NodeTrajectory& plan) {
  const models::Scaling& s = model.scaling();
  plant::PlantOptions o = m.plant;
  o.output_step_s = plan.time_s[1] - plan.time_s[0];
  o.altitude_floor_m = -1e9;
  const plant::FlightState start = plant::FlightState::FromScaled(plan.x[0], plan.time_s[0], s);
  plant::Trajectory traj;
  plant::Fly(model, {}, o, start, scp::BankCommandOf(plan), plan.time_s.back(), &traj);
  EXPECT_EQ(traj.size(), plan.size());
  PredictionError e;
  for (std::size_t i = 0; i < std::min(traj.size(), plan.size()); ++i) {
    const plant::FlightState p = plant::FlightState::FromScaled(plan.x[i], plan.time_s[i], s);
    const plant::FlightState f = traj.StateAt(i);
    e.altitude_m = std::max(e.altitude_m, std::abs(f.altitude_m - p.altitude_m));
    e.speed_m_s = std::max(e.speed_m_s, std::abs(f.speed_m_s - p.speed_m_s));
    e.flight_path_deg =
        std::max(e.flight_path_deg, std::abs(f.flight_path_deg - p.flight_path_deg));
  }
  return e;
}

// With zero error, the plan is the reference, and flown nominally it stays on
// it: the reference is an exactly discretized optimum on this grid (8 s, no
// resampling), so its nodes are the flight to RK4 accuracy plus the SCP's
// last-step change (100 m, 1 m/s); the tracking correction is zero.
TEST_F(TrackingProblem, ZeroErrorPlanFlownNominallyStaysOnTheReference) {
  TrackingSettings settings = Exact();
  settings.path_margin = {0.0, 0.0, 0.0};  // the reference holds the untightened limits
  const TrackingResult r =
      SolveTracking(*model_, *grid_, grid_->x.front(), mission_->limits, settings);
  ASSERT_TRUE(r.usable);
  const models::Scaling& s = model_->scaling();
  for (std::size_t i = 0; i < r.plan.size(); ++i) {
    EXPECT_LT(std::abs(r.plan.x[i][models::kR] - grid_->x[i][models::kR]) * s.length_m(), 100.0)
        << i;
    EXPECT_LT(std::abs(r.plan.x[i][models::kV] - grid_->x[i][models::kV]) * s.speed_m_s(), 2.0)
        << i;
  }
  const PredictionError e = FlyPlan(*model_, *mission_, r.plan);
  EXPECT_LT(e.altitude_m, 100.0);
  EXPECT_LT(e.speed_m_s, 2.0);
  EXPECT_LT(e.flight_path_deg, 0.05);
}

// With the default path margins the reference violates the tightened limits,
// so even from the reference's own state the law corrects (the bank moves by
// up to its 20 deg error bound). The plan is then the linear model's
// prediction of the flight, with an error second order in the correction
// plus the discretization's. The exact discretization's prediction must stay
// within the optimizer's flown-versus-optimized bounds (100 m, 2 m/s) and
// beat the trapezoid's several times over (same law, same state). From a
// state off the reference the bank correction saturates as well and the
// second-order error of cos(sigma) dominates both discretizations alike
// (docs/guidance.md).
TEST_F(TrackingProblem, PlanPredictsTheNominalFlight) {
  TrackingSettings trapezoid;
  trapezoid.discretization = scp::Discretization::kTrapezoid;
  const models::Vector7 x0 = grid_->x.front();
  const TrackingResult exact = SolveTracking(*model_, *grid_, x0, mission_->limits, Exact());
  const TrackingResult trap = SolveTracking(*model_, *grid_, x0, mission_->limits, trapezoid);
  ASSERT_TRUE(exact.usable);
  ASSERT_TRUE(trap.usable);
  const PredictionError e = FlyPlan(*model_, *mission_, exact.plan);
  const PredictionError t = FlyPlan(*model_, *mission_, trap.plan);
  EXPECT_LT(e.altitude_m, 100.0);
  EXPECT_LT(e.speed_m_s, 2.0);
  EXPECT_LT(e.altitude_m, 0.2 * t.altitude_m);
  EXPECT_LT(e.speed_m_s, 0.2 * t.speed_m_s);
}

// Linearizing about another trajectory changes the model, not the cost: about
// the perturbed flight's own plan, the law still starts from the measured
// state and its prediction of the flight is at least as good.
TEST_F(TrackingProblem, LinearizingAboutThePlanKeepsTheStateAndThePrediction) {
  const TrackingResult first =
      SolveTracking(*model_, *grid_, Perturbed(), mission_->limits, Exact());
  ASSERT_TRUE(first.usable);
  const TrackingResult about =
      SolveTracking(*model_, *grid_, Perturbed(), mission_->limits, Exact(), &first.plan);
  ASSERT_TRUE(about.usable);
  EXPECT_LT((about.plan.x.front() - Perturbed()).cwiseAbs().maxCoeff(), 1e-9);
  // A different linearization point gives a different (not bit-identical) plan.
  EXPECT_GT((about.plan.x.back() - first.plan.x.back()).cwiseAbs().maxCoeff(), 0.0);
  const PredictionError a = FlyPlan(*model_, *mission_, about.plan);
  const PredictionError f = FlyPlan(*model_, *mission_, first.plan);
  EXPECT_LT(a.altitude_m, f.altitude_m + 10.0);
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
  TrackingSettings free_sign = Exact();
  free_sign.keep_reference_bank_sign = false;
  const models::Vector7 x0 = LowAndSlow(*grid_, model_->scaling());
  const TrackingResult crossing = SolveTracking(*model_, *grid_, x0, mission_->limits, free_sign);
  const TrackingResult kept = SolveTracking(*model_, *grid_, x0, mission_->limits, Exact());
  ASSERT_TRUE(crossing.usable);
  ASSERT_TRUE(kept.usable);
  // Without the constraint the linearized law reverses the bank against the
  // reference at some nodes (the tangent of cos(sigma) promises lift there).
  EXPECT_GT(SignCrossings(crossing.plan, *grid_), 0);
  EXPECT_EQ(SignCrossings(kept.plan, *grid_), 0);
  // Both still start from the measured state.
  EXPECT_LT((kept.plan.x.front() - x0).cwiseAbs().maxCoeff(), 1e-9);
}

// Under Corridor's law the first node's bank is the measured one, fixed by
// the initial condition: the bank bounds apply from the second node on. A
// measured bank 45 deg off the reference, outside the 40 deg bank-error
// bound (after an actuator lag or a fallback), leaves the QCQP feasible; the
// plan starts at the measured bank and is back within the bound at the next
// node (the 10 deg/s rate limit allows 80 deg in the 8 s interval). With the
// bounds on the first node too the QCQP was infeasible.
TEST_F(TrackingProblem, AMeasuredBankOutsideItsBoundsIsTheStartNotAConstraint) {
  TrackingSettings t = Exact();
  t.bank_error_max_deg = 40.0;
  models::Vector7 x0 = grid_->x.front();
  const double ref_bank = x0[models::kSigma];
  x0[models::kSigma] = ref_bank + (ref_bank >= 0.0 ? -1.0 : 1.0) * 45.0 * models::kDegToRad;
  const TrackingResult r = SolveTracking(*model_, *grid_, x0, mission_->limits, t);
  ASSERT_TRUE(r.usable) << socp::ToString(r.status);
  EXPECT_EQ(r.status, socp::Status::kOptimal);
  EXPECT_LT((r.plan.x.front() - x0).cwiseAbs().maxCoeff(), 1e-9);
  for (std::size_t k = 1; k < r.plan.size(); ++k) {
    EXPECT_LE(std::abs(r.plan.x[k][models::kSigma] - grid_->x[k][models::kSigma]),
              40.0 * models::kDegToRad + 1e-7)
        << k;
  }
}

TEST_F(TrackingProblem, PathMarginTightensTheLinearizedLimits) {
  // The reference rides the dynamic-pressure limit late in the flight. With
  // a 5 % margin the plan's linearized dynamic pressure stays at or under
  // 95 % of the limit there; without it, it reaches above.
  TrackingSettings none = Exact();
  none.path_margin = {0.0, 0.0, 0.0};
  TrackingSettings five = Exact();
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

// A linearization trajectory that has left the models' domain (zero speed at
// one node) gives no QCQP to solve: the result is a failed, unusable solve
// (the cycle falls back), not an exception that would end the trial.
TEST_F(TrackingProblem, ANonFiniteLinearizationIsAFailedSolveNotAnError) {
  scp::NodeTrajectory about = *grid_;
  about.x[10][models::kV] = 0.0;
  const TrackingResult r =
      SolveTracking(*model_, *grid_, Perturbed(), mission_->limits, Exact(), &about);
  EXPECT_FALSE(r.usable);
  EXPECT_EQ(r.status, socp::Status::kNumericalError);
  EXPECT_EQ(r.iterations, 0);
}

// The printed law (Problem 6.1 with the bank as the control) against a
// second formulation of the same problem: with every inequality inactive
// (limits and bounds far away) the QCQP is the equality-constrained LQ
// problem. Its bank errors v = (dsigma_0, du_0 .. du_{M-1}) are eliminated
// through the interval models by forward substitution, z_i = G_i v + h_i, and
// the cost P |z_M|^2 + sum_i w_i dt (Q |z_i|^2 + R dsigma_i^2) (z the six
// flight states) is minimized as a dense least-squares problem by QR. The
// QCQP's plan must have that optimum's cost and banks.
TEST_F(TrackingProblem, PrintedLawMatchesTheLeastSquaresSolutionOfItsLqProblem) {
  const scp::NodeTrajectory grid =
      Resample(*grid_, 0.0, mission_->flight_time_s, 40, scp::Discretization::kExact);
  const int m = static_cast<int>(grid.size()) - 1;
  TrackingSettings settings = Exact();
  ApplyTrackingLaw(settings, TrackingLaw::kPrinted);
  settings.bank_error_max_deg = 179.0;
  settings.path_margin = {0.0, 0.0, 0.0};
  settings.keep_reference_bank_sign = false;
  for (double& e : settings.error_tolerance) e = 1e9;
  mission::Limits loose = mission_->limits;
  loose.heat_rate_W_m2 *= 100.0;
  loose.dynamic_pressure_Pa *= 100.0;
  loose.normal_load_g *= 100.0;
  loose.bank_max_deg = 179.0;
  const models::Vector7 x0 = Perturbed(0.3);
  const TrackingResult r = SolveTracking(*model_, grid, x0, loose, settings);
  ASSERT_TRUE(r.usable);
  ASSERT_EQ(r.status, socp::Status::kOptimal);

  const double dt = model_->scaling().TimeToScaled(grid.time_s[1] - grid.time_s[0]);
  scp::DiscretizationOptions options;
  options.kind = scp::Discretization::kExact;
  options.linearize_rotation = true;
  const std::vector<scp::IntervalDynamics> d =
      scp::Discretize(*model_, grid.x, grid.u, dt, options);
  const int n = m + 1;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(7, n);
  Eigen::VectorXd h = Eigen::VectorXd::Zero(7);
  h.head(6) = (x0 - grid.x[0]).head(6);
  g(models::kSigma, 0) = 1.0;
  const double p = settings.terminal_weight, q = settings.state_weight,
               rw = settings.control_weight;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(7 * (m + 1) + 6, n);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(a.rows());
  int row = 0;
  auto add_rows = [&](int i) {
    const double w = (i == 0 || i == m ? 0.5 : 1.0) * dt;
    for (int j = 0; j < 7; ++j) {
      const double sw = std::sqrt(w * (j == models::kSigma ? rw : q));
      a.row(row) = sw * g.row(j);
      c(row++) = sw * h(j);
    }
  };
  add_rows(0);
  for (int k = 0; k < m; ++k) {
    const scp::IntervalDynamics& dk = d[static_cast<std::size_t>(k)];
    const auto kk = static_cast<std::size_t>(k);
    // The defect of the reference on the interval (its value at z = 0).
    const models::Vector7 defect =
        dk.to * grid.x[kk + 1] - dk.from * grid.x[kk] - dk.rate_from * grid.u[kk] - dk.affine;
    Eigen::MatrixXd g_next = dk.from * g;
    g_next.col(k + 1) += dk.rate_from;
    Eigen::VectorXd h_next = dk.from * h - defect;
    for (int j = 0; j < 7; ++j) {
      g_next.row(j) /= dk.to(j, j);
      h_next(j) /= dk.to(j, j);
    }
    g = g_next;
    h = h_next;
    add_rows(k + 1);
  }
  for (int j = 0; j < 6; ++j) {
    a.row(row) = std::sqrt(p) * g.row(j);
    c(row++) = std::sqrt(p) * h(j);
  }
  const Eigen::VectorXd v = a.colPivHouseholderQr().solve(-c);
  const double lq_cost = (a * v + c).squaredNorm();

  // The QCQP plan's cost, evaluated the same way from its states.
  double plan_cost = 0.0;
  for (int i = 0; i <= m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const models::Vector7 z = r.plan.x[k] - grid.x[k];
    const double w = (i == 0 || i == m ? 0.5 : 1.0) * dt;
    plan_cost += w * (q * z.head(6).squaredNorm() + rw * z[models::kSigma] * z[models::kSigma]);
    if (i == m) plan_cost += p * z.head(6).squaredNorm();
  }
  ASSERT_GT(lq_cost, 0.0);
  // Measured: 1.5648347e-2 both, 7e-8 apart; the banks 4.6e-6 rad apart on
  // a correction of up to 0.142 rad.
  EXPECT_NEAR(plan_cost, lq_cost, 1e-6 * lq_cost);
  // The LQ banks, node by node (dsigma_0 and then the held rates).
  double dsigma = v(0), worst = 0.0, largest = 0.0;
  for (int i = 0; i <= m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (i > 0) dsigma += dt * v(i);
    const double plan_dsigma = r.plan.x[k][models::kSigma] - grid.x[k][models::kSigma];
    worst = std::max(worst, std::abs(plan_dsigma - dsigma));
    largest = std::max(largest, std::abs(dsigma));
  }
  EXPECT_GT(largest, 1.0 * models::kDegToRad);  // the correction is not trivial
  EXPECT_LT(worst, 1e-4 * largest);
  // The inequalities were indeed inactive: the banks stay well inside 179 deg.
  EXPECT_LT(largest, 90.0 * models::kDegToRad);
}

// Under the printed law the bank is the control, so the measured bank does
// not enter the problem: 10 deg off the reference at the first node, the plan
// is the one from the reference's bank. Corridor's law starts from it.
TEST_F(TrackingProblem, PrintedLawIgnoresTheMeasuredBank) {
  TrackingSettings printed = Exact();
  ApplyTrackingLaw(printed, TrackingLaw::kPrinted);
  models::Vector7 banked = Perturbed();
  banked[models::kSigma] += 10.0 * models::kDegToRad;
  const TrackingResult a = SolveTracking(*model_, *grid_, Perturbed(), mission_->limits, printed);
  const TrackingResult b = SolveTracking(*model_, *grid_, banked, mission_->limits, printed);
  ASSERT_TRUE(a.usable);
  ASSERT_TRUE(b.usable);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.plan.size(); ++i)
    worst = std::max(worst, std::abs(a.plan.x[i][models::kSigma] - b.plan.x[i][models::kSigma]));
  EXPECT_LT(worst, 1e-3 * models::kDegToRad);
  // The flight states still start from the measured state.
  EXPECT_LT((b.plan.x.front() - banked).head(6).cwiseAbs().maxCoeff(), 1e-9);
  const TrackingResult corridor = SolveTracking(*model_, *grid_, banked, mission_->limits, Exact());
  ASSERT_TRUE(corridor.usable);
  EXPECT_NEAR(corridor.plan.x.front()[models::kSigma], banked[models::kSigma], 1e-9);
}

TEST(TrackingSettings, LawsSetTheirWeights) {
  TrackingSettings s;
  EXPECT_EQ(s.law, TrackingLaw::kCorridor);
  s.path_margin.heat_rate = 0.1;
  ApplyTrackingLaw(s, TrackingLaw::kPrinted);
  EXPECT_EQ(s.law, TrackingLaw::kPrinted);
  EXPECT_DOUBLE_EQ(s.terminal_weight, 50.0);
  EXPECT_DOUBLE_EQ(s.state_weight, 1.0);
  EXPECT_DOUBLE_EQ(s.control_weight, 1.0);
  EXPECT_DOUBLE_EQ(s.path_margin.heat_rate, 0.1);  // not the law's
  ApplyTrackingLaw(s, TrackingLaw::kCorridor);
  EXPECT_EQ(s.law, TrackingLaw::kCorridor);
  EXPECT_DOUBLE_EQ(s.terminal_weight, 500.0);
  EXPECT_DOUBLE_EQ(s.bank_state_weight, 0.01);
  EXPECT_STREQ(ToString(TrackingLaw::kPrinted), "printed");
  EXPECT_STREQ(ToString(TrackingLaw::kCorridor), "corridor");
}

TEST_F(TrackingProblem, RejectsALinearizationOffTheGrid) {
  scp::NodeTrajectory shorter = *grid_;
  shorter.time_s.pop_back();
  shorter.x.pop_back();
  shorter.u.pop_back();
  EXPECT_THROW(SolveTracking(*model_, *grid_, Perturbed(), mission_->limits, Exact(), &shorter),
               ApiError);
}

}  // namespace
}  // namespace corridor::guidance
