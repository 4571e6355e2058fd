#include "core/solver/socp.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>

#include "core/common/error.h"
#include "core/solver/cbf.h"
#include "core/solver/problem_builder.h"
#include "tests/core/solver/test_problems.h"

// Counts every heap allocation of the test program, so that a test can check
// that the interior-point iterations allocate nothing.
namespace {
std::atomic<long long> g_allocations{0};
}  // namespace

// The replacements pair malloc with free, which GCC cannot see through.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace corridor::socp {
namespace {

using testing::ConeViolation;
using testing::KnownSolution;
using testing::RandomDualInfeasible;
using testing::RandomFeasible;
using testing::RandomPrimalInfeasible;

SparseMatrix Dense(const Eigen::MatrixXd& m) {
  SparseMatrix s = m.sparseView();
  s.makeCompressed();
  return s;
}

// Residuals of the optimality conditions at a returned point.
void ExpectKkt(const Problem& pr, const Result& r, double tol) {
  EXPECT_LT((pr.A * r.x - pr.b).lpNorm<Eigen::Infinity>(), tol);
  EXPECT_LT((pr.G * r.x + r.s - pr.h).lpNorm<Eigen::Infinity>(), tol);
  EXPECT_LT((pr.c + pr.A.transpose() * r.y + pr.G.transpose() * r.z).lpNorm<Eigen::Infinity>(),
            tol);
  EXPECT_LT(ConeViolation(pr.cones, r.s), tol);
  EXPECT_LT(ConeViolation(pr.cones, r.z), tol);
  EXPECT_LT(std::abs(r.s.dot(r.z)), tol);
}

TEST(SocpStatus, NamesAreExact) {
  EXPECT_STREQ(ToString(Status::kUnsolved), "unsolved");
  EXPECT_STREQ(ToString(Status::kOptimal), "optimal");
  EXPECT_STREQ(ToString(Status::kOptimalInaccurate), "optimal_inaccurate");
  EXPECT_STREQ(ToString(Status::kPrimalInfeasible), "primal_infeasible");
  EXPECT_STREQ(ToString(Status::kDualInfeasible), "dual_infeasible");
  EXPECT_STREQ(ToString(Status::kPrimalInfeasibleInaccurate), "primal_infeasible_inaccurate");
  EXPECT_STREQ(ToString(Status::kDualInfeasibleInaccurate), "dual_infeasible_inaccurate");
  EXPECT_STREQ(ToString(Status::kMaxIterations), "max_iterations");
  EXPECT_STREQ(ToString(Status::kNumericalError), "numerical_error");
}

TEST(SocpSolver, TextbookLp) {
  // min -x1 - x2 s.t. x1 + 2 x2 <= 4, 3 x1 + x2 <= 6, x >= 0: x = (8/5, 6/5).
  Problem pr;
  pr.c = Eigen::Vector2d(-1.0, -1.0);
  pr.A.resize(0, 2);
  pr.b.resize(0);
  Eigen::MatrixXd G(4, 2);
  G << 1, 2, 3, 1, -1, 0, 0, -1;
  pr.G = Dense(G);
  pr.h = Eigen::Vector4d(4, 6, 0, 0);
  pr.cones.nonnegative = 4;
  const Result r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(r.x(0), 1.6, 1e-7);
  EXPECT_NEAR(r.x(1), 1.2, 1e-7);
  EXPECT_NEAR(r.objective, -2.8, 1e-8);
  // Duals of the two active constraints: c + G'z = 0 gives z = (2/5, 1/5).
  EXPECT_NEAR(r.z(0), 0.4, 1e-7);
  EXPECT_NEAR(r.z(1), 0.2, 1e-7);
  ExpectKkt(pr, r, 1e-7);
}

TEST(SocpSolver, LinearObjectiveOverBall) {
  // min a'x s.t. ||x|| <= 1: x = -a/||a||, value -||a||. Written as
  // s = (1, x) in Q^4, i.e. G = [0; -I], h = (1, 0, 0, 0), plus x1 = x2 / 2.
  const Eigen::Vector3d a(1.0, -2.0, 0.5);
  Problem pr;
  pr.c = a;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(4, 3);
  G.bottomRows(3) = -Eigen::Matrix3d::Identity();
  pr.G = Dense(G);
  pr.h = Eigen::Vector4d(1, 0, 0, 0);
  pr.cones.second_order = {4};
  pr.A.resize(0, 3);
  pr.b.resize(0);
  Result r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(r.objective, -a.norm(), 1e-8);
  EXPECT_LT((r.x + a / a.norm()).norm(), 1e-6);
  ExpectKkt(pr, r, 1e-7);

  // With the equality x1 = x2 / 2 the optimum is the minimum of a'x on the
  // unit circle of the plane spanned by (1, 2, 0)/sqrt5 and (0, 0, 1).
  pr.A = Dense((Eigen::MatrixXd(1, 3) << 1.0, -0.5, 0.0).finished());
  pr.b = Eigen::VectorXd::Zero(1);
  r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  const Eigen::Vector3d u1 = Eigen::Vector3d(1, 2, 0) / std::sqrt(5.0);
  const Eigen::Vector3d u2(0, 0, 1);
  const double expected = -std::hypot(a.dot(u1), a.dot(u2));
  EXPECT_NEAR(r.objective, expected, 1e-8);
  ExpectKkt(pr, r, 1e-7);
}

TEST(SocpSolver, SmallestEnclosingCircleIsAnalytic) {
  // min t s.t. ||p_i - c|| <= t for three points of an equilateral triangle
  // with circumradius 2 centered at (1, -1): t = 2, c = (1, -1).
  Problem pr;
  pr.c = Eigen::Vector3d(0, 0, 1);  // variables (c_x, c_y, t)
  std::vector<Eigen::Triplet<double, int>> g;
  pr.h.setZero(9);
  for (int i = 0; i < 3; ++i) {
    const double angle = 2.0 * M_PI * i / 3.0 + 0.3;
    const double px = 1.0 + 2.0 * std::cos(angle), py = -1.0 + 2.0 * std::sin(angle);
    // s = (t, p - c) in Q^3: -G x = (t, -c), h = (0, p).
    g.emplace_back(3 * i, 2, -1.0);
    g.emplace_back(3 * i + 1, 0, 1.0);
    g.emplace_back(3 * i + 2, 1, 1.0);
    pr.h(3 * i + 1) = px;
    pr.h(3 * i + 2) = py;
  }
  pr.G.resize(9, 3);
  pr.G.setFromTriplets(g.begin(), g.end());
  pr.A.resize(0, 3);
  pr.b.resize(0);
  pr.cones.second_order = {3, 3, 3};
  const Result r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(r.x(2), 2.0, 1e-7);
  EXPECT_NEAR(r.x(0), 1.0, 1e-6);
  EXPECT_NEAR(r.x(1), -1.0, 1e-6);
}

struct RandomCase {
  int n, p;
  Cones cones;
};

std::vector<RandomCase> RandomCases() {
  return {
      {5, 2, {6, {}}},
      {8, 3, {4, {3, 3}}},
      {12, 4, {5, {4, 1, 6}}},
      {20, 5, {10, {3, 5, 8, 2}}},
      {30, 0, {12, {3, 3, 3, 7, 40}}},
  };
}

TEST(SocpSolver, RandomFeasibleProblemsReachTheConstructedOptimum) {
  unsigned seed = 1;
  for (const auto& rc : RandomCases()) {
    for (int trial = 0; trial < 3; ++trial, ++seed) {
      const KnownSolution k = RandomFeasible(rc.n, rc.p, rc.cones, seed, seed + 100);
      const Result r = Solve(k.problem);
      ASSERT_EQ(r.status, Status::kOptimal) << "case n=" << rc.n << " seed " << seed;
      EXPECT_NEAR(r.objective, k.optimal_value, 1e-6 * (1.0 + std::abs(k.optimal_value)))
          << "seed " << seed;
      ExpectKkt(k.problem, r, 1e-6);
    }
  }
}

// The optimal status needs BOTH residuals within the feasibility tolerance.
// With the gap tolerances made loose, the residual tests alone decide when
// the solver stops, so a stopping rule that let one residual lag (say, a
// dual residual accepted at 1e6 times the tolerance) would stop early with
// that residual far above it. Each residual reported with `optimal` must be
// within the tolerance, and the dual residual recomputed here from (y, z)
// must agree with the reported one.
TEST(SocpSolver, OptimalNeedsEveryResidualWithinTheFeasibilityTolerance) {
  Settings loose_gap;
  loose_gap.feasibility_tolerance = 1e-9;
  loose_gap.absolute_gap_tolerance = 1e3;
  loose_gap.relative_gap_tolerance = 1e3;
  unsigned seed = 500;
  for (const auto& rc : RandomCases()) {
    for (int trial = 0; trial < 3; ++trial, ++seed) {
      const KnownSolution k = RandomFeasible(rc.n, rc.p, rc.cones, seed, seed + 100);
      // Scale the objective so the dual residual starts far above the primal.
      Problem problem = k.problem;
      problem.c *= 1e3;
      const Result r = Solve(problem, loose_gap);
      ASSERT_EQ(r.status, Status::kOptimal) << "seed " << seed;
      EXPECT_LE(r.primal_residual, loose_gap.feasibility_tolerance) << "seed " << seed;
      EXPECT_LE(r.dual_residual, loose_gap.feasibility_tolerance) << "seed " << seed;
      const Eigen::VectorXd dual =
          problem.c + problem.A.transpose() * r.y + problem.G.transpose() * r.z;
      const double scale = 1.0 + problem.c.lpNorm<Eigen::Infinity>();
      EXPECT_LE(dual.lpNorm<Eigen::Infinity>() / scale, 1e3 * loose_gap.feasibility_tolerance)
          << "seed " << seed;
    }
  }
}

TEST(SocpSolver, ExpandedConeRepresentationAgreesWithDense) {
  // The cone of dimension 40 uses the sparse expansion by default (limit 32);
  // lowering the limit expands every cone, raising it makes all dense. All
  // three must reach the constructed optimum.
  const KnownSolution k = RandomFeasible(30, 3, Cones{6, {3, 40, 12}}, 77, 78);
  Settings all_dense;
  all_dense.dense_cone_max_dimension = 64;
  Settings all_expanded;
  all_expanded.dense_cone_max_dimension = 2;
  for (const Settings& st : {Settings{}, all_dense, all_expanded}) {
    const Result r = Solve(k.problem, st);
    ASSERT_EQ(r.status, Status::kOptimal) << "limit " << st.dense_cone_max_dimension;
    EXPECT_NEAR(r.objective, k.optimal_value, 1e-6 * (1.0 + std::abs(k.optimal_value)));
    ExpectKkt(k.problem, r, 1e-6);
  }
  // A suite problem whose rotated epigraph cone (dimension 85) is expanded by
  // default gives the same optimum with a dense block.
  const StandardFormProgram p =
      ToStandardForm(ReadCbfFile(CORRIDOR_SHARED_DIR "/socp-suite/mm-QPCBLEND.cbf"));
  Settings dense_suite;
  dense_suite.dense_cone_max_dimension = 128;
  const Result expanded = Solve(p.problem);
  const Result dense = Solve(p.problem, dense_suite);
  ASSERT_EQ(expanded.status, Status::kOptimal);
  ASSERT_EQ(dense.status, Status::kOptimal);
  EXPECT_NEAR(expanded.objective, dense.objective, 1e-7 * std::abs(dense.objective));
}

TEST(SocpSolver, PrimalInfeasibleProblemsGiveACertificate) {
  unsigned seed = 500;
  for (const auto& rc : RandomCases()) {
    const Problem pr = RandomPrimalInfeasible(rc.n, std::max(rc.p, 1), rc.cones, seed++);
    const Result r = Solve(pr);
    ASSERT_EQ(r.status, Status::kPrimalInfeasible) << "n=" << rc.n << " got " << ToString(r.status);
    EXPECT_NEAR(pr.b.dot(r.y) + pr.h.dot(r.z), -1.0, 1e-9);
    EXPECT_LT((pr.A.transpose() * r.y + pr.G.transpose() * r.z).lpNorm<Eigen::Infinity>(), 1e-7);
    EXPECT_LT(ConeViolation(pr.cones, r.z), 1e-9);
    EXPECT_TRUE(std::isinf(r.objective) && r.objective > 0);
  }
}

TEST(SocpSolver, DualInfeasibleProblemsGiveACertificate) {
  unsigned seed = 900;
  for (const auto& rc : RandomCases()) {
    const Problem pr = RandomDualInfeasible(rc.n, rc.p, rc.cones, seed++);
    const Result r = Solve(pr);
    ASSERT_EQ(r.status, Status::kDualInfeasible) << "n=" << rc.n << " got " << ToString(r.status);
    EXPECT_NEAR(pr.c.dot(r.x), -1.0, 1e-9);
    EXPECT_LT((pr.A * r.x).lpNorm<Eigen::Infinity>(), 1e-7);
    EXPECT_LT((pr.G * r.x + r.s).lpNorm<Eigen::Infinity>(), 1e-7);
    EXPECT_LT(ConeViolation(pr.cones, r.s), 1e-9);
    EXPECT_TRUE(std::isinf(r.objective) && r.objective < 0);
  }
}

TEST(SocpSolver, UpdateDataEqualsAFreshSolve) {
  const Cones cones{8, {3, 4, 8}};
  const KnownSolution first = RandomFeasible(25, 4, cones, 42, 1);
  const KnownSolution second = RandomFeasible(25, 4, cones, 42, 2);  // same pattern
  ASSERT_EQ(first.problem.G.nonZeros(), second.problem.G.nonZeros());
  Solver solver(first.problem);
  const Result r1 = solver.Solve();
  ASSERT_EQ(r1.status, Status::kOptimal);
  EXPECT_NEAR(r1.objective, first.optimal_value, 1e-6 * (1 + std::abs(first.optimal_value)));
  const Problem& q = second.problem;
  solver.UpdateData(q.c, q.A, q.b, q.G, q.h);
  const Result r2 = solver.Solve();
  const Result fresh = Solve(q);
  ASSERT_EQ(r2.status, Status::kOptimal);
  ASSERT_EQ(fresh.status, Status::kOptimal);
  EXPECT_EQ(r2.iterations, fresh.iterations);
  EXPECT_NEAR(r2.objective, fresh.objective, 1e-12 * (1 + std::abs(fresh.objective)));
  EXPECT_LT((r2.x - fresh.x).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_NEAR(r2.objective, second.optimal_value, 1e-6 * (1 + std::abs(second.optimal_value)));
  // Going back reproduces the first solve.
  solver.UpdateData(first.problem.c, first.problem.A, first.problem.b, first.problem.G,
                    first.problem.h);
  EXPECT_NEAR(solver.Solve().objective, r1.objective, 1e-12 * (1 + std::abs(r1.objective)));
}

TEST(SocpSolver, UpdateDataRejectsAnotherPattern) {
  const Cones cones{4, {3}};
  const KnownSolution k = RandomFeasible(6, 2, cones, 3, 4);
  Solver solver(k.problem);
  const KnownSolution other = RandomFeasible(6, 2, cones, 99, 4);  // different pattern
  const Problem& q = other.problem;
  EXPECT_THROW(solver.UpdateData(q.c, q.A, q.b, k.problem.G, q.h), ApiError);
  EXPECT_THROW(solver.UpdateData(q.c, k.problem.A, q.b, q.G, q.h), ApiError);
  EXPECT_THROW(solver.UpdateData(Eigen::VectorXd::Zero(5), k.problem.A, k.problem.b, k.problem.G,
                                 k.problem.h),
               ApiError);
  // The solver still works with its old data.
  EXPECT_EQ(solver.Solve().status, Status::kOptimal);
}

TEST(SocpSolver, IterationsAllocateNoHeapMemory) {
  // Solve() allocates only for its result: the count does not depend on the
  // number of iterations run.
  const KnownSolution k = RandomFeasible(40, 5, Cones{10, {3, 8, 8, 5}}, 11, 12);
  auto allocations = [&](int iterations) {
    Settings st;
    st.max_iterations = iterations;
    Solver solver(k.problem, st);
    const long long before = g_allocations.load();
    const Result r = solver.Solve();
    const long long count = g_allocations.load() - before;
    EXPECT_EQ(r.iterations, iterations);
    return count;
  };
  const long long few = allocations(1);
  const long long many = allocations(4);
  EXPECT_EQ(few, many);
  EXPECT_LE(many, 16);
}

TEST(SocpSolver, IterationLimitIsReported) {
  const KnownSolution k = RandomFeasible(20, 3, Cones{6, {4, 4}}, 5, 6);
  Settings st;
  st.max_iterations = 2;
  const Result r = Solve(k.problem, st);
  EXPECT_EQ(r.status, Status::kMaxIterations);
  EXPECT_EQ(r.iterations, 2);
}

// minimize sum(x) subject to x_i >= 1e5 (i < 3), x_3 + x_4 = 2e5 with
// x_3, x_4 >= 0: optimum 5e5, while ||c||_inf / |objective| = 2e-6 is far
// below the reduced infeasibility tolerance. Any positive z then made
// -(A'y + G'z) / (b'y + h'z) look like a primal infeasibility certificate, and
// a solve stopped early reported this feasible problem
// "primal_infeasible_inaccurate". Interrupted at every iteration count, it
// must never claim infeasibility; run to the end it is optimal.
Problem LargeObjectiveLp() {
  Problem pr;
  pr.c = Eigen::VectorXd::Ones(5);
  Eigen::MatrixXd A(1, 5);
  A << 0, 0, 0, 1, 1;
  pr.A = Dense(A);
  pr.b = Eigen::VectorXd::Constant(1, 2e5);
  pr.G = Dense(-Eigen::MatrixXd::Identity(5, 5));
  pr.h = Eigen::VectorXd::Zero(5);
  pr.h.head(3).setConstant(-1e5);
  pr.cones.nonnegative = 5;
  return pr;
}

TEST(SocpSolver, FeasibleProblemsStoppedEarlyNeverClaimInfeasibility) {
  const Problem pr = LargeObjectiveLp();
  const Result full = Solve(pr);
  ASSERT_EQ(full.status, Status::kOptimal) << ToString(full.status);
  EXPECT_NEAR(full.objective, 5e5, 1e-8 * 5e5);
  for (int limit = 0; limit < full.iterations; ++limit) {
    Settings st;
    st.max_iterations = limit;
    const Result r = Solve(pr, st);
    EXPECT_TRUE(r.status == Status::kMaxIterations || r.status == Status::kOptimalInaccurate)
        << "limit " << limit << ": " << ToString(r.status);
  }
}

// The same for a badly scaled suite problem whose objective is large
// (HS118, 664.8, with rows and columns rescaled).
TEST(SocpSolver, BadlyScaledSuiteProblemStoppedEarlyNeverClaimsInfeasibility) {
  const StandardFormProgram program =
      ToStandardForm(ReadCbfFile(CORRIDOR_SHARED_DIR "/socp-suite/mm-HS118.cbf"));
  const Problem scaled = testing::Rescaled(program.problem, 4.0, 3);
  for (int limit = 0; limit < 12; ++limit) {
    Settings st;
    st.max_iterations = limit;
    const Result r = Solve(scaled, st);
    EXPECT_NE(r.status, Status::kPrimalInfeasibleInaccurate) << "limit " << limit;
    EXPECT_NE(r.status, Status::kDualInfeasibleInaccurate) << "limit " << limit;
    EXPECT_NE(r.status, Status::kPrimalInfeasible) << "limit " << limit;
    EXPECT_NE(r.status, Status::kDualInfeasible) << "limit " << limit;
  }
}

// Infeasible problems rescaled by 1e-4..1e4 still end with a certificate,
// and whatever certificate is reported holds in the rescaled data the caller
// gave at the tolerance of its status (the full one, or the reduced one for
// the "_inaccurate" status: with entries spanning 16 orders of magnitude an
// absolute residual of 1e-8 is not always reachable in floating point).
TEST(SocpSolver, BadlyScaledInfeasibleProblemsGiveACertificate) {
  const Settings defaults;
  unsigned seed = 700;
  int exact = 0;
  for (const auto& rc : RandomCases()) {
    const Problem pr = testing::Rescaled(
        RandomPrimalInfeasible(rc.n, std::max(rc.p, 1), rc.cones, seed), 4.0, seed);
    ++seed;
    const Result r = Solve(pr);
    ASSERT_TRUE(r.status == Status::kPrimalInfeasible ||
                r.status == Status::kPrimalInfeasibleInaccurate)
        << "n=" << rc.n << " got " << ToString(r.status);
    const double tol = r.status == Status::kPrimalInfeasible
                           ? defaults.infeasibility_tolerance
                           : defaults.reduced_infeasibility_tolerance;
    exact += r.status == Status::kPrimalInfeasible;
    EXPECT_NEAR(pr.b.dot(r.y) + pr.h.dot(r.z), -1.0, 1e-9);
    EXPECT_LE((pr.A.transpose() * r.y + pr.G.transpose() * r.z).lpNorm<Eigen::Infinity>(), tol);
    EXPECT_LE(ConeViolation(pr.cones, r.z), tol * (1.0 + r.z.lpNorm<Eigen::Infinity>()));
    const Problem dual =
        testing::Rescaled(RandomDualInfeasible(rc.n, rc.p, rc.cones, seed), 4.0, seed);
    ++seed;
    const Result rd = Solve(dual);
    ASSERT_TRUE(rd.status == Status::kDualInfeasible ||
                rd.status == Status::kDualInfeasibleInaccurate)
        << "n=" << rc.n << " got " << ToString(rd.status);
    const double dtol = rd.status == Status::kDualInfeasible
                            ? defaults.infeasibility_tolerance
                            : defaults.reduced_infeasibility_tolerance;
    exact += rd.status == Status::kDualInfeasible;
    EXPECT_NEAR(dual.c.dot(rd.x), -1.0, 1e-9);
    EXPECT_LE((dual.A * rd.x).lpNorm<Eigen::Infinity>(), dtol);
    EXPECT_LE((dual.G * rd.x + rd.s).lpNorm<Eigen::Infinity>(), dtol);
    EXPECT_LE(ConeViolation(dual.cones, rd.s), dtol * (1.0 + rd.s.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_GE(exact, 5);  // most reach the full tolerance
}

// "optimal_inaccurate" exactly when a solve stopped early meets the reduced
// tolerances: its reported residuals and gap are then within them, and a
// stop that does not meet them stays "max_iterations".
TEST(SocpSolver, InaccurateStatusExactlyWhenReducedTolerancesHold) {
  const KnownSolution k = RandomFeasible(20, 3, Cones{6, {4, 4}}, 5, 6);
  const Settings defaults;
  const Result full = Solve(k.problem);
  ASSERT_EQ(full.status, Status::kOptimal);
  int inaccurate = 0;
  for (int limit = 0; limit < full.iterations; ++limit) {
    Settings st;
    st.max_iterations = limit;
    const Result r = Solve(k.problem, st);
    const bool reduced_hold = r.primal_residual <= defaults.reduced_feasibility_tolerance &&
                              r.dual_residual <= defaults.reduced_feasibility_tolerance &&
                              (r.gap <= defaults.reduced_absolute_gap_tolerance ||
                               r.relative_gap <= defaults.reduced_relative_gap_tolerance);
    EXPECT_EQ(r.status, reduced_hold ? Status::kOptimalInaccurate : Status::kMaxIterations)
        << "limit " << limit;
    if (reduced_hold) {
      ++inaccurate;
      EXPECT_NEAR(r.objective, k.optimal_value, 1e-3 * (1.0 + std::abs(k.optimal_value)));
    }
  }
  EXPECT_GE(inaccurate, 1);  // the sequence passes through the reduced band
}

// Finite data whose products overflow (c'x with c = 1e300 and x of order
// 1e300): the solve cannot make progress and ends "numerical_error", not
// "optimal" or a certificate, and does not throw. (The problems of the
// tests above, all well posed, never end "numerical_error".)
TEST(SocpSolver, OverflowingDataEndsNumericalError) {
  for (const double big : {1e200, 1e300}) {
    Problem pr;
    pr.c = Eigen::VectorXd::Constant(2, big);
    pr.A = Dense(Eigen::MatrixXd::Ones(1, 2));
    pr.b = Eigen::VectorXd::Constant(1, big);
    pr.G = Dense(-Eigen::MatrixXd::Identity(2, 2));
    pr.h = Eigen::VectorXd::Zero(2);
    pr.cones.nonnegative = 2;
    Result r;
    EXPECT_NO_THROW(r = Solve(pr));
    EXPECT_EQ(r.status, Status::kNumericalError) << big << ": " << ToString(r.status);
  }
}

// The quadratic diagonal: min (1/2) sum q_j x_j^2 + c'x s.t. sum x_j = 1 has
// the closed form x_j = -(c_j + y) / q_j with y = -(1 + sum c_j / q_j) /
// sum(1 / q_j) (stationarity q_j x_j + c_j + y = 0 and the equality).
TEST(SocpQuadratic, EqualityConstrainedQpMatchesTheClosedForm) {
  const Eigen::Vector4d q(1.0, 4.0, 0.25, 2.0);
  const Eigen::Vector4d c(0.5, -1.0, 2.0, 0.0);
  Problem pr;
  pr.c = c;
  pr.quadratic = q;
  pr.A = Dense(Eigen::MatrixXd::Ones(1, 4));
  pr.b = Eigen::VectorXd::Ones(1);
  pr.G.resize(0, 4);
  pr.h.resize(0);
  const Result r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  const double y = -(1.0 + c.cwiseQuotient(q).sum()) / q.cwiseInverse().sum();
  const Eigen::Vector4d x = -(c.array() + y).matrix().cwiseQuotient(q);
  EXPECT_LT((r.x - x).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(r.objective, 0.5 * x.dot(q.cwiseProduct(x)) + c.dot(x), 1e-8);
  EXPECT_NEAR(r.y(0), y, 1e-6);
  EXPECT_NEAR(r.dual_objective, r.objective, 1e-7);
}

// The projection of a onto the unit ball, min (1/2) ||x - a||^2 s.t.
// ||x|| <= 1, is a / ||a|| for ||a|| > 1; the bound's multiplier is ||a|| -
// 1 (stationarity x - a + z1 x / ||x|| = 0 with the cone's dual z).
TEST(SocpQuadratic, ProjectionOntoTheBallIsAnalytic) {
  const Eigen::Vector3d a(1.5, -2.0, 0.5);
  ProblemBuilder b;
  const int x = b.AddVariables(3);
  std::vector<AffineExpression> cone{AffineExpression(1.0)};
  for (int j = 0; j < 3; ++j) {
    AffineExpression e(-a(j));
    e.Add(x + j, 1.0);
    b.AddSquaredTerm(e, 0.5);
    cone.push_back(AffineExpression::Variable(x + j));
  }
  b.AddSecondOrderCone(cone);
  const Problem pr = b.Build();
  ASSERT_EQ(pr.quadratic.size(), 3);
  const Result r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_LT((r.x - a / a.norm()).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(r.objective, 0.5 * (a.norm() - 1.0) * (a.norm() - 1.0), 1e-7);
  EXPECT_NEAR(r.z(0), a.norm() - 1.0, 1e-6);
}

// A second method: the same random QPs (random feasible cone constraints,
// a diagonal quadratic cost) with the cost written as epigraph cones
// (ProblemBuilder::AddQuadraticObjective) reach the same optimum.
TEST(SocpQuadratic, AgreesWithTheEpigraphFormulation) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const KnownSolution base = RandomFeasible(12, 3, Cones{5, {3, 4}}, 300 + seed, 1);
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(12, 0.5, 3.0);
    q(static_cast<Eigen::Index>(seed)) = 0.0;  // a variable with no quadratic term
    Problem quadratic = base.problem;
    quadratic.quadratic = q;
    const Result rq = Solve(quadratic);
    ASSERT_EQ(rq.status, Status::kOptimal) << "seed " << seed;
    // Epigraph form: the same data, t >= (1/2) x'diag(q) x as a rotated cone.
    ProblemBuilder b;
    const int x = b.AddVariables(12);
    const Problem& p0 = base.problem;
    for (int i = 0; i < p0.A.rows(); ++i) {
      AffineExpression e(-p0.b(i));
      for (int j = 0; j < 12; ++j)
        if (p0.A.coeff(i, j) != 0.0) e.Add(x + j, p0.A.coeff(i, j));
      b.AddEquality(e);
    }
    auto row = [&](int i) {  // h_i - G_i x
      AffineExpression e(p0.h(i));
      for (int j = 0; j < 12; ++j)
        if (p0.G.coeff(i, j) != 0.0) e.Add(x + j, -p0.G.coeff(i, j));
      return e;
    };
    for (int i = 0; i < p0.cones.nonnegative; ++i) b.AddInequality(-1.0 * row(i));
    int offset = p0.cones.nonnegative;
    for (const int dim : p0.cones.second_order) {
      std::vector<AffineExpression> cone;
      for (int r = 0; r < dim; ++r) cone.push_back(row(offset + r));
      b.AddSecondOrderCone(cone);
      offset += dim;
    }
    AffineExpression linear(p0.objective_constant);
    for (int j = 0; j < 12; ++j) linear.Add(x + j, p0.c(j));
    b.AddObjective(linear);
    std::vector<int> vars(12);
    for (int j = 0; j < 12; ++j) vars[static_cast<std::size_t>(j)] = x + j;
    b.AddQuadraticObjective(SparseMatrix(q.asDiagonal()), Eigen::VectorXd::Zero(12), vars);
    const Result re = Solve(b.Build());
    ASSERT_EQ(re.status, Status::kOptimal) << "seed " << seed;
    EXPECT_NEAR(rq.objective, re.objective, 1e-6 * (1.0 + std::abs(re.objective)))
        << "seed " << seed;
    EXPECT_LT((rq.x - re.x.head(12)).lpNorm<Eigen::Infinity>(), 1e-4) << "seed " << seed;
  }
}

// min -x s.t. x >= 0 is unbounded without a quadratic term (a dual
// certificate) and has the optimum x = 1 with (1/2) x^2.
TEST(SocpQuadratic, TheQuadraticTermBoundsAnUnboundedLp) {
  Problem pr;
  pr.c = -Eigen::VectorXd::Ones(1);
  pr.A.resize(0, 1);
  pr.b.resize(0);
  pr.G = Dense(-Eigen::MatrixXd::Ones(1, 1));
  pr.h = Eigen::VectorXd::Zero(1);
  pr.cones.nonnegative = 1;
  EXPECT_EQ(Solve(pr).status, Status::kDualInfeasible);
  pr.quadratic = Eigen::VectorXd::Zero(1);  // present but zero: still unbounded
  EXPECT_EQ(Solve(pr).status, Status::kDualInfeasible);
  pr.quadratic = Eigen::VectorXd::Ones(1);
  const Result r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(r.x(0), 1.0, 1e-7);
  EXPECT_NEAR(r.objective, -0.5, 1e-8);
}

namespace {

// min (1/2)(2 x1^2 + x2^2) + c'x on x1 + x2 = 1, no cones.
Problem TwoVariableQp(const Eigen::Vector2d& c) {
  Problem pr;
  pr.c = c;
  pr.quadratic = Eigen::Vector2d(2.0, 1.0);
  pr.A = Dense(Eigen::MatrixXd::Ones(1, 2));
  pr.b = Eigen::VectorXd::Ones(1);
  pr.G.resize(0, 2);
  pr.h.resize(0);
  return pr;
}

}  // namespace

TEST(SocpQuadratic, UpdateDataKeepsTheQuadraticTerm) {
  const Problem pr = TwoVariableQp(Eigen::Vector2d(1.0, -1.0));
  Solver solver(pr);
  ASSERT_EQ(solver.Solve().status, Status::kOptimal);
  // New c = 0: x = argmin x1^2 + x2^2 / 2 on x1 + x2 = 1, i.e. (1/3, 2/3).
  solver.UpdateData(Eigen::Vector2d::Zero(), pr.A, pr.b, pr.G, pr.h);
  const Result r = solver.Solve();
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(r.x(0), 1.0 / 3.0, 1e-7);
  EXPECT_NEAR(r.x(1), 2.0 / 3.0, 1e-7);
}

// UpdateData with a new diagonal: min (1/2)(q1 x1^2 + q2 x2^2) on x1 + x2 = 1
// has x = (q2, q1) / (q1 + q2), here with the diagonal changed twice (one
// entry to zero: then x1 takes everything it can, x = (1, 0)), each against
// the closed form. A diagonal of the wrong size, or one given to a solver
// built without a quadratic term, is an ApiError that keeps the data.
TEST(SocpQuadratic, UpdateDataReplacesTheQuadraticTerm) {
  const Problem pr = TwoVariableQp(Eigen::Vector2d::Zero());
  Solver solver(pr);
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(1.0, 4.0), Eigen::Vector2d(0.0, 3.0)}) {
    solver.UpdateData(pr.c, pr.A, pr.b, pr.G, pr.h, q);
    const Result r = solver.Solve();
    ASSERT_EQ(r.status, Status::kOptimal) << q.transpose();
    EXPECT_NEAR(r.x(0), q(1) / (q(0) + q(1)), 1e-7) << q.transpose();
    EXPECT_NEAR(r.x(1), q(0) / (q(0) + q(1)), 1e-7) << q.transpose();
    EXPECT_NEAR(r.objective, 0.5 * q(0) * q(1) / (q(0) + q(1)), 1e-8) << q.transpose();
  }
  EXPECT_THROW(solver.UpdateData(pr.c, pr.A, pr.b, pr.G, pr.h, Eigen::Vector3d::Ones()), ApiError);
  EXPECT_THROW(solver.UpdateData(pr.c, pr.A, pr.b, pr.G, pr.h, Eigen::Vector2d(1.0, -1.0)),
               ApiError);
  const Result kept = solver.Solve();  // still the diagonal (0, 3)
  ASSERT_EQ(kept.status, Status::kOptimal);
  EXPECT_NEAR(kept.x(0), 1.0, 1e-7);
  Problem linear = pr;
  linear.quadratic.resize(0);
  Solver without(linear);
  EXPECT_THROW(without.UpdateData(pr.c, pr.A, pr.b, pr.G, pr.h, Eigen::Vector2d::Ones()), ApiError);
}

TEST(SocpQuadratic, ValidateRejectsABadDiagonal) {
  Problem pr;
  pr.c = Eigen::Vector2d(1.0, 1.0);
  pr.A.resize(0, 2);
  pr.b.resize(0);
  pr.G.resize(0, 2);
  pr.h.resize(0);
  pr.quadratic = Eigen::Vector3d(1.0, 1.0, 1.0);
  EXPECT_THROW(
      {
        try {
          pr.Validate();
        } catch (const ApiError& e) {
          EXPECT_NE(std::string(e.what()).find("quadratic has 3 entries"), std::string::npos);
          throw;
        }
      },
      ApiError);
  pr.quadratic = Eigen::Vector2d(1.0, -1.0);
  EXPECT_THROW(
      {
        try {
          pr.Validate();
        } catch (const ApiError& e) {
          EXPECT_NE(std::string(e.what()).find("quadratic[1] = -1"), std::string::npos);
          throw;
        }
      },
      ApiError);
  pr.quadratic = Eigen::Vector2d(1.0, std::nan(""));
  EXPECT_THROW(pr.Validate(), ApiError);
}

TEST(SocpSettings, ValidateNamesTheBadSetting) {
  auto expect_bad = [](Settings st, const std::string& name) {
    try {
      st.Validate();
      ADD_FAILURE() << name << " accepted";
    } catch (const ApiError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  Settings st;
  EXPECT_NO_THROW(st.Validate());
  st = {};
  st.feasibility_tolerance = 0.0;
  expect_bad(st, "feasibility_tolerance");
  st = {};
  st.relative_gap_tolerance = -1.0;
  expect_bad(st, "relative_gap_tolerance");
  st = {};
  st.max_iterations = -1;
  expect_bad(st, "max_iterations");
  st = {};
  st.step_fraction = 1.0;
  expect_bad(st, "step_fraction");
  st = {};
  st.static_regularization = -1e-9;
  expect_bad(st, "static_regularization");
  st = {};
  st.dynamic_regularization_delta = std::nan("");
  expect_bad(st, "dynamic_regularization_delta");
  st = {};
  st.refinement_steps = -2;
  expect_bad(st, "refinement_steps");
  st = {};
  st.equilibration_iterations = -1;
  expect_bad(st, "equilibration_iterations");
  st = {};
  st.dense_cone_max_dimension = 0;
  expect_bad(st, "dense_cone_max_dimension");
  // The solver validates its settings.
  const KnownSolution k = RandomFeasible(4, 1, Cones{4, {}}, 1, 2);
  Settings bad;
  bad.max_iterations = -5;
  EXPECT_THROW(Solver(k.problem, bad), ApiError);
}

TEST(SocpProblem, ValidateRejectsInconsistentDimensions) {
  const KnownSolution k = RandomFeasible(6, 2, Cones{3, {3}}, 1, 2);
  EXPECT_NO_THROW(k.problem.Validate());
  Problem p = k.problem;
  p.c = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(p.Validate(), ApiError);
  p = k.problem;
  p.h = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(p.Validate(), ApiError);
  p = k.problem;
  p.cones.second_order = {4};
  EXPECT_THROW(p.Validate(), ApiError);
  p = k.problem;
  p.cones.second_order = {0, 3};
  p.cones.nonnegative = 3;
  EXPECT_THROW(p.Validate(), ApiError);
  p = k.problem;
  p.b(0) = std::nan("");
  EXPECT_THROW(p.Validate(), ApiError);
  EXPECT_THROW(Solver{p}, ApiError);
}

// The shared external suite, solved at default settings. Tolerances are
// relative: 1e-6 where the reference has at least 7 significant digits, and
// the rounding of the reference (half a unit of its last digit, rounded up)
// otherwise.
struct SuiteCase {
  const char* file;
  double reference;
  double relative_tolerance;
};

class SocpSuite : public ::testing::TestWithParam<SuiteCase> {};

TEST_P(SocpSuite, ReachesTheReferenceValue) {
  const SuiteCase& c = GetParam();
  const std::string path = std::string(CORRIDOR_SHARED_DIR "/socp-suite/") + c.file;
  const StandardFormProgram program = ToStandardForm(ReadCbfFile(path));
  Solver solver(program.problem);
  const Result r = solver.Solve();
  ASSERT_EQ(r.status, Status::kOptimal) << c.file << ": " << ToString(r.status);
  const double objective = program.objective_sign * r.objective;
  EXPECT_NEAR(objective, c.reference, c.relative_tolerance * std::abs(c.reference)) << c.file;
  EXPECT_LE(r.primal_residual, 1e-8);
  EXPECT_LE(r.dual_residual, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(SharedSuite, SocpSuite,
                         ::testing::Values(SuiteCase{"dimacs-nb.cbf", -0.05070309, 1e-6},
                                           SuiteCase{"dimacs-qssp30.cbf", -6.496675, 1e-6},
                                           SuiteCase{"dimacs-nql30.cbf", -0.9460, 6e-5},
                                           SuiteCase{"mm-HS21.cbf", -99.96, 1e-6},
                                           SuiteCase{"mm-HS35.cbf", 0.1111111, 1e-6},
                                           SuiteCase{"mm-HS118.cbf", 664.82045, 1e-6},
                                           SuiteCase{"mm-QAFIRO.cbf", -1.5907818, 1e-6},
                                           SuiteCase{"mm-CVXQP1_S.cbf", 11590.718, 1e-6},
                                           SuiteCase{"mm-DUAL1.cbf", 0.0350130, 2e-6},
                                           SuiteCase{"mm-QPCBLEND.cbf", -0.0078425, 1e-5}),
                         [](const ::testing::TestParamInfo<SuiteCase>& param_info) {
                           std::string name = param_info.param.file;
                           name = name.substr(0, name.size() - 4);
                           for (char& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace corridor::socp

namespace corridor::socp {
namespace {

// Guidance tracking QCQPs (rotated-cone epigraphs of quadratic costs) that
// used to stall at the iteration limit with a gap of ~5e-7: the cone block
// of the KKT matrix carried the 1e-7 static regularization, which dominated
// the W^2 entries of the active constraints near the optimum. References:
// the same files solved with all tolerances at 1e-12 (iteration limit 200),
// which ends within a gap of 3e-9 (t01280) and 3e-11 (t01360); a re-solve
// at 1e-11 with the final settings agrees within 1.2e-9 and 1.6e-12.
struct TrackingCase {
  const char* file;
  double objective;
};

class TrackingQcqp : public ::testing::TestWithParam<TrackingCase> {};

TEST_P(TrackingQcqp, SolvesOptimalInFewIterations) {
  const std::string source = __FILE__;
  const std::string dir = source.substr(0, source.find_last_of('/'));
  const StandardFormProgram program = ToStandardForm(ReadCbfFile(dir + "/data/" + GetParam().file));
  const Result r = Solve(program.problem);
  EXPECT_EQ(r.status, Status::kOptimal) << ToString(r.status);
  EXPECT_LE(r.iterations, 40);
  EXPECT_NEAR(program.objective_sign * r.objective, GetParam().objective, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Tracking, TrackingQcqp,
                         ::testing::Values(TrackingCase{"tracking_t01280.0.cbf", 0.0094165892},
                                           TrackingCase{"tracking_t01360.0.cbf", 0.0076477444003}));

}  // namespace
}  // namespace corridor::socp

namespace corridor::socp {
namespace {

// Suite problems with rows and columns rescaled by factors in 1e-4..1e4
// (testing::Rescaled): the optimal value is the suite's reference value, and
// the solver must still reach it with status "optimal" and residuals at
// tolerance in the caller's (rescaled) data.
struct ScaledCase {
  const char* file;
  double reference;
  double relative_tolerance;
  unsigned seed;
};

class BadlyScaledSuite : public ::testing::TestWithParam<ScaledCase> {};

TEST_P(BadlyScaledSuite, ReachesTheReferenceValue) {
  const ScaledCase& c = GetParam();
  const std::string path = std::string(CORRIDOR_SHARED_DIR "/socp-suite/") + c.file;
  const StandardFormProgram program = ToStandardForm(ReadCbfFile(path));
  const Problem scaled = testing::Rescaled(program.problem, 4.0, c.seed);
  const Result r = Solve(scaled);
  ASSERT_EQ(r.status, Status::kOptimal) << c.file << ": " << ToString(r.status);
  EXPECT_NEAR(program.objective_sign * r.objective, c.reference,
              c.relative_tolerance * std::abs(c.reference))
      << c.file;
  EXPECT_LE(r.primal_residual, 1e-8);
  EXPECT_LE(r.dual_residual, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(SharedSuite, BadlyScaledSuite,
                         ::testing::Values(ScaledCase{"mm-HS21.cbf", -99.96, 1e-6, 1},
                                           ScaledCase{"mm-HS35.cbf", 0.1111111, 1e-6, 2},
                                           ScaledCase{"mm-HS118.cbf", 664.82045, 1e-6, 3},
                                           ScaledCase{"mm-QAFIRO.cbf", -1.5907818, 1e-6, 4},
                                           ScaledCase{"mm-QPCBLEND.cbf", -0.0078425, 1e-5, 5},
                                           ScaledCase{"mm-DUAL1.cbf", 0.0350130, 2e-6, 6},
                                           ScaledCase{"dimacs-nql30.cbf", -0.9460, 6e-5, 7}),
                         [](const ::testing::TestParamInfo<ScaledCase>& param_info) {
                           std::string name = param_info.param.file;
                           name = name.substr(0, name.size() - 4);
                           for (char& ch : name) {
                             if (ch == '-') ch = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace corridor::socp
