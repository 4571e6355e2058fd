#include "core/solver/cones.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

#include "core/common/error.h"
#include "tests/core/solver/test_problems.h"

namespace corridor::socp {
namespace {

const Cones kCones{3, {1, 2, 4, 7}};

TEST(ConeSet, LayoutAndDegree) {
  const ConeSet k(kCones);
  EXPECT_EQ(k.dimension(), 17);
  EXPECT_EQ(k.degree(), 7);
  EXPECT_EQ(k.soc_offset(2), 6);
  EXPECT_EQ(k.soc_dim(3), 7);
  EXPECT_THROW(ConeSet(Cones{-1, {}}), ApiError);
  EXPECT_THROW(ConeSet(Cones{0, {3, 0}}), ApiError);
}

TEST(ConeSet, NesterovToddScalingProperties) {
  const ConeSet k(kCones);
  std::mt19937 rng(8);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd s = testing::InteriorPoint(kCones, rng);
    const Eigen::VectorXd z = testing::InteriorPoint(kCones, rng);
    NtScaling w;
    k.Allocate(w);
    ASSERT_TRUE(k.ComputeScaling(s, z, w));
    const int m = k.dimension();
    Eigen::VectorXd wz(m), winv_s(m), a(m), b(m), v(m);
    k.ApplyW(w, z, wz);
    k.ApplyWInverse(w, s, winv_s);
    // W z = W^{-1} s = lambda.
    EXPECT_LT((wz - w.lambda).norm(), 1e-12 * wz.norm());
    EXPECT_LT((winv_s - w.lambda).norm(), 1e-12 * wz.norm());
    // W^{-1} W v = v and W^2 v = W (W v) for a random v; W is symmetric.
    v = Eigen::VectorXd::Random(m);
    k.ApplyW(w, v, a);
    k.ApplyWInverse(w, a, b);
    EXPECT_LT((b - v).norm(), 1e-12 * v.norm());
    k.ApplyW(w, a, b);
    k.ApplyWSquared(w, v, a);
    EXPECT_LT((a - b).norm(), 1e-12 * b.norm());
    Eigen::MatrixXd W(m, m);
    for (int j = 0; j < m; ++j) {
      k.ApplyW(w, Eigen::VectorXd::Unit(m, j), a);
      W.col(j) = a;
    }
    EXPECT_LT((W - W.transpose()).norm(), 1e-12 * W.norm());
    // lambda is interior and lambda o lambda has the same "duality" s'z.
    EXPECT_LT(k.MinIdentityShift(w.lambda), 0.0);
    EXPECT_NEAR(w.lambda.squaredNorm(), s.dot(z), 1e-10 * s.dot(z));
  }
  // Boundary points have no scaling.
  NtScaling w;
  k.Allocate(w);
  Eigen::VectorXd s = testing::InteriorPoint(kCones, rng);
  const Eigen::VectorXd z = testing::InteriorPoint(kCones, rng);
  s(0) = 0.0;
  EXPECT_FALSE(k.ComputeScaling(s, z, w));
}

TEST(ConeSet, JordanDivideInvertsJordanProduct) {
  const ConeSet k(kCones);
  std::mt19937 rng(9);
  const Eigen::VectorXd lambda = testing::InteriorPoint(kCones, rng);
  const Eigen::VectorXd v = Eigen::VectorXd::Random(k.dimension());
  Eigen::VectorXd x(k.dimension()), back(k.dimension());
  k.JordanDivide(lambda, v, x);
  k.JordanProduct(lambda, x, back);
  EXPECT_LT((back - v).norm(), 1e-12 * v.norm());
  // e is the identity of the product.
  Eigen::VectorXd e(k.dimension());
  k.SetIdentity(e);
  k.JordanProduct(e, v, back);
  EXPECT_LT((back - v).norm(), 1e-15);
}

TEST(ConeSet, MaxStepFindsTheBoundary) {
  const ConeSet k(kCones);
  std::mt19937 rng(10);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x = testing::InteriorPoint(kCones, rng);
    const Eigen::VectorXd d = 3.0 * Eigen::VectorXd::Random(k.dimension());
    const double alpha = k.MaxStep(x, d, 1e6);
    // Bisection on the violation as an independent reference.
    auto inside = [&](double a) { return testing::ConeViolation(kCones, x + a * d) <= 0.0; };
    double lo = 0.0, hi = 1e6;
    if (inside(hi)) {
      EXPECT_EQ(alpha, 1e6);
      continue;
    }
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (inside(mid) ? lo : hi) = mid;
    }
    EXPECT_NEAR(alpha, lo, 1e-9 * (1.0 + lo));
  }
}

TEST(ConeSet, MinIdentityShift) {
  const ConeSet k(Cones{2, {3}});
  Eigen::VectorXd v(5);
  v << 1.0, -0.5, 1.0, 3.0, 4.0;  // orthant needs +0.5, cone needs 5 - 1 = 4
  EXPECT_DOUBLE_EQ(k.MinIdentityShift(v), 4.0);
  v << 1.0, 2.0, 6.0, 3.0, 4.0;  // interior: the cone's margin 1 is the smallest
  EXPECT_DOUBLE_EQ(k.MinIdentityShift(v), -1.0);
}

}  // namespace
}  // namespace corridor::socp
