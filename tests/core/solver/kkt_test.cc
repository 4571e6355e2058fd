#include "core/solver/kkt.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <array>
#include <random>

#include "tests/core/solver/test_problems.h"

namespace corridor::socp {
namespace {

// Dense reduced KKT matrix [0 A' G'; A 0 0; G 0 -W^2] as an independent reference.
Eigen::MatrixXd DenseKkt(const SparseMatrix& A, const SparseMatrix& G, const ConeSet& cones,
                         const NtScaling& w) {
  const int n = static_cast<int>(A.cols()), p = static_cast<int>(A.rows()),
            m = static_cast<int>(G.rows());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + p + m, n + p + m);
  const Eigen::MatrixXd Ad(A), Gd(G);
  K.block(0, n, n, p) = Ad.transpose();
  K.block(n, 0, p, n) = Ad;
  K.block(0, n + p, n, m) = Gd.transpose();
  K.block(n + p, 0, m, n) = Gd;
  Eigen::VectorXd col(m);
  for (int j = 0; j < m; ++j) {
    cones.ApplyWSquared(w, Eigen::VectorXd::Unit(m, j), col);
    K.block(n + p, n + p + j, m, 1) = -col;
  }
  return K;
}

class KktTest : public ::testing::TestWithParam<int> {};

// A small random system: 10 variables, 3 equalities, an orthant of 4 and
// cones of dimensions 3, 6, 1 and 9, scaled at a random interior point
// drawn from `seed`.
struct RandomSystem {
  explicit RandomSystem(unsigned seed)
      : cs{4, {3, 6, 1, 9}},
        cones(cs),
        m(cones.dimension()),
        A(testing::RandomSparse(p, n, 0.4, 1, 2)),
        G(testing::RandomSparse(m, n, 0.3, 3, 4)) {
    std::mt19937 rng(seed);
    const Eigen::VectorXd s = testing::InteriorPoint(cs, rng);
    const Eigen::VectorXd z = testing::InteriorPoint(cs, rng);
    cones.Allocate(w);
    scaled = cones.ComputeScaling(s, z, w);
  }
  Cones cs;
  ConeSet cones;
  int n = 10, p = 3, m;
  SparseMatrix A, G;
  NtScaling w;
  bool scaled = false;
};

TEST_P(KktTest, SolvesAgainstTheDenseMatrix) {
  const int dense_max = GetParam();  // 64: all cones dense; 2: cones of dim > 2 expanded
  const RandomSystem sys(5);
  ASSERT_TRUE(sys.scaled);
  const ConeSet& cones = sys.cones;
  const int n = sys.n, p = sys.p, m = sys.m;
  const SparseMatrix& A = sys.A;
  const SparseMatrix& G = sys.G;
  const NtScaling& w = sys.w;
  KktSolver kkt(A, G, cones, dense_max, 1e-8, 1e-8);
  if (dense_max < 9) {
    EXPECT_EQ(kkt.expanded_size(), n + p + m + 2 * 3);
  } else {
    EXPECT_EQ(kkt.expanded_size(), n + p + m);
  }
  ASSERT_TRUE(kkt.Factor(w, 1e-13, 2e-7));
  const Eigen::MatrixXd K = DenseKkt(A, G, cones, w);
  const Eigen::VectorXd rhs = Eigen::VectorXd::Random(n + p + m);
  Eigen::VectorXd sol(n + p + m), product(n + p + m);
  const double residual = kkt.Solve(rhs, sol, 10, 1e-14);
  const Eigen::VectorXd reference = K.fullPivLu().solve(rhs);
  EXPECT_LT(residual, 1e-12);
  EXPECT_LT((sol - reference).norm(), 1e-10 * reference.norm());
  // Multiply is the unregularized matrix.
  kkt.Multiply(rhs, product);
  EXPECT_LT((product - K * rhs).norm(), 1e-12 * (K * rhs).norm());
  // Without refinement the static regularization leaves a small error only.
  kkt.Solve(rhs, sol, 0, 1e-14);
  EXPECT_LT((sol - reference).norm(), 1e-5 * reference.norm());
}

TEST_P(KktTest, SolvePairAndMultiplyPairAreBitIdenticalToTwoCalls) {
  const int dense_max = GetParam();
  const RandomSystem sys(7);
  ASSERT_TRUE(sys.scaled);
  const int n = sys.n, p = sys.p, m = sys.m;
  KktSolver kkt(sys.A, sys.G, sys.cones, dense_max, 1e-6, 1e-8);
  ASSERT_TRUE(kkt.Factor(sys.w, 1e-13, 2e-7));
  // The first right-hand side is small, so that its absolute refinement
  // threshold (tolerance * (1 + ||rhs||)) is reached steps before the
  // second's: the two columns stop refining after different steps.
  const Eigen::VectorXd r1 = 1e-6 * Eigen::VectorXd::Random(n + p + m);
  const Eigen::VectorXd r2 = Eigen::VectorXd::Random(n + p + m);
  {
    Eigen::VectorXd k1(n + p + m), k2(n + p + m), j1(n + p + m), j2(n + p + m);
    kkt.Multiply(r1, k1);
    kkt.Multiply(r2, k2);
    kkt.MultiplyPair(r1, r2, j1, j2);
    for (int i = 0; i < n + p + m; ++i) {
      ASSERT_EQ(k1(i), j1(i)) << i;
      ASSERT_EQ(k2(i), j2(i)) << i;
    }
  }
  for (const int steps : {0, 1, 2, 10}) {
    Eigen::VectorXd a1(n + p + m), a2(n + p + m), b1(n + p + m), b2(n + p + m);
    const double e1 = kkt.Solve(r1, a1, steps, 1e-14);
    const double e2 = kkt.Solve(r2, a2, steps, 1e-14);
    const std::array<double, 2> e = kkt.SolvePair(r1, b1, r2, b2, steps, 1e-14);
    EXPECT_EQ(e[0], e1) << steps;
    EXPECT_EQ(e[1], e2) << steps;
    for (int i = 0; i < n + p + m; ++i) {
      ASSERT_EQ(a1(i), b1(i)) << steps << " " << i;
      ASSERT_EQ(a2(i), b2(i)) << steps << " " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DenseAndExpanded, KktTest, ::testing::Values(64, 2));

}  // namespace
}  // namespace corridor::socp
