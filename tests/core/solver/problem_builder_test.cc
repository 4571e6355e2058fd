#include "core/solver/problem_builder.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>

#include "core/common/error.h"

namespace corridor::socp {
namespace {

SparseMatrix ToSparse(const Eigen::MatrixXd& m) {
  SparseMatrix s = m.sparseView();
  s.makeCompressed();
  return s;
}

TEST(FactorPsd, ReproducesDefiniteSemidefiniteAndDiagonalMatrices) {
  std::mt19937 rng(4);
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(6, 6, [&]() { return normal(rng); });
  const Eigen::MatrixXd definite = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(6, 6);
  const Eigen::MatrixXd C = Eigen::MatrixXd::NullaryExpr(6, 2, [&]() { return normal(rng); });
  Eigen::MatrixXd singular = Eigen::MatrixXd::Zero(7, 7);  // rank 2, one zero row/column
  singular.topLeftCorner(6, 6) = C * C.transpose();
  Eigen::MatrixXd diagonal = Eigen::MatrixXd::Zero(4, 4);
  diagonal.diagonal() << 2.0, 0.0, 9.0, 0.5;
  for (const Eigen::MatrixXd& P : {definite, singular, diagonal}) {
    const SparseMatrix F = FactorPsd(ToSparse(P));
    const Eigen::MatrixXd Fd(F);
    EXPECT_EQ(Fd.cols(), P.cols());
    EXPECT_LT((Fd.transpose() * Fd - P).norm(), 1e-10 * (1.0 + P.norm()));
  }
  EXPECT_EQ(FactorPsd(ToSparse(diagonal)).rows(), 3);
  EXPECT_LE(FactorPsd(ToSparse(singular)).rows(), 2);
}

TEST(FactorPsd, RejectsIndefiniteAndNonSymmetric) {
  Eigen::Matrix2d indefinite;
  indefinite << 1, 2, 2, 1;
  EXPECT_THROW(FactorPsd(ToSparse(indefinite)), ApiError);
  Eigen::Matrix2d nonsymmetric;
  nonsymmetric << 2, 1, 0, 2;
  EXPECT_THROW(FactorPsd(ToSparse(nonsymmetric)), ApiError);
  EXPECT_THROW(FactorPsd(ToSparse(Eigen::MatrixXd::Identity(2, 3))), ApiError);
  Eigen::Matrix2d negative_diagonal;
  negative_diagonal << -1, 0, 0, 1;
  EXPECT_THROW(FactorPsd(ToSparse(negative_diagonal)), ApiError);
}

TEST(ProblemBuilder, ProjectionOntoAHyperplaneIsAnalytic) {
  // min 0.5 ||x - x0||^2 s.t. sum(x) = 1: x = x0 - (sum(x0) - 1)/n.
  const Eigen::Vector4d x0(0.3, -1.0, 2.0, 0.7);
  ProblemBuilder b;
  const int x = b.AddVariables(4);
  std::vector<int> vars = {x, x + 1, x + 2, x + 3};
  b.AddQuadraticObjective(ToSparse(Eigen::MatrixXd::Identity(4, 4)), -x0, vars);
  b.AddObjective(AffineExpression(0.5 * x0.squaredNorm()));
  AffineExpression sum(-1.0);
  for (const int v : vars) sum.Add(v, 1.0);
  b.AddEquality(sum);
  const Problem pr = b.Build();
  const Result r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  const Eigen::Vector4d expected = x0 - Eigen::Vector4d::Constant((x0.sum() - 1.0) / 4.0);
  // In epigraph form a gap g allows |x - x*| ~ sqrt(g): 1e-8 tolerances give
  // about 1e-4 on x but 1e-8 on the objective.
  EXPECT_LT((r.x.head(4) - expected).norm(), 1e-4);
  EXPECT_NEAR(r.objective, 0.5 * (expected - x0).squaredNorm(), 1e-7);
  // Tighter gap tolerances give a correspondingly more accurate x.
  Settings tight;
  tight.absolute_gap_tolerance = 1e-13;
  tight.relative_gap_tolerance = 1e-13;
  const Result rt = Solve(pr, tight);
  ASSERT_EQ(rt.status, Status::kOptimal);
  EXPECT_LT((rt.x.head(4) - expected).norm(), 1e-5);
}

// The same projection with squared terms (the solver's quadratic diagonal,
// no epigraph): x comes out to the solver's tolerance, not its square root.
TEST(ProblemBuilder, SquaredTermsGiveTheProjectionToFullAccuracy) {
  const Eigen::Vector4d x0(0.3, -1.0, 2.0, 0.7);
  ProblemBuilder b;
  const int x = b.AddVariables(4);
  AffineExpression sum(-1.0);
  for (int j = 0; j < 4; ++j) {
    AffineExpression e(-x0(j));
    e.Add(x + j, 1.0);
    b.AddSquaredTerm(e, 0.5);  // 0.5 (x_j - x0_j)^2
    sum.Add(x + j, 1.0);
  }
  b.AddEquality(sum);
  const Problem pr = b.Build();
  EXPECT_EQ(pr.quadratic, Eigen::Vector4d::Ones());
  EXPECT_EQ(pr.c, -x0);
  EXPECT_DOUBLE_EQ(pr.objective_constant, 0.5 * x0.squaredNorm());
  EXPECT_TRUE(pr.cones.second_order.empty());
  const Result r = Solve(pr);
  ASSERT_EQ(r.status, Status::kOptimal);
  const Eigen::Vector4d expected = x0 - Eigen::Vector4d::Constant((x0.sum() - 1.0) / 4.0);
  EXPECT_LT((r.x - expected).norm(), 1e-8);
  EXPECT_NEAR(r.objective, 0.5 * (expected - x0).squaredNorm(), 1e-9);
  // Terms on one variable add up; weights scale the coefficient squared.
  ProblemBuilder twice;
  const int v = twice.AddVariables(1);
  AffineExpression e(1.0);
  e.Add(v, 3.0);
  twice.AddSquaredTerm(e, 2.0);  // 2 (3 v + 1)^2 = 18 v^2 + 12 v + 2
  twice.AddSquaredTerm(AffineExpression::Variable(v), 1.0);
  const Problem p2 = twice.Build();
  EXPECT_DOUBLE_EQ(p2.quadratic(0), 2.0 * 18.0 + 2.0);
  EXPECT_DOUBLE_EQ(p2.c(0), 12.0);
  EXPECT_DOUBLE_EQ(p2.objective_constant, 2.0);
}

TEST(ProblemBuilder, SquaredTermsRejectBadExpressionsAndWeights) {
  ProblemBuilder b;
  const int x = b.AddVariables(2);
  AffineExpression two;
  two.Add(x, 1.0);
  two.Add(x + 1, 1.0);
  EXPECT_THROW(b.AddSquaredTerm(two, 1.0), ApiError);
  EXPECT_THROW(b.AddSquaredTerm(AffineExpression(1.0), 1.0), ApiError);
  EXPECT_THROW(b.AddSquaredTerm(AffineExpression::Variable(x), -1.0), ApiError);
  EXPECT_THROW(
      b.AddSquaredTerm(AffineExpression::Variable(x), std::numeric_limits<double>::infinity()),
      ApiError);
  EXPECT_THROW(b.AddSquaredTerm(AffineExpression::Variable(x + 2), 1.0), ApiError);
}

TEST(ProblemBuilder, BoxConstrainedLeastSquaresMatchesTheClippedSolution) {
  // min 0.5 x'diag(d)x - q'x with bounds: separable, x_i = clip(q_i / d_i).
  const Eigen::Vector3d d(1.0, 4.0, 0.5);
  const Eigen::Vector3d q(3.0, -2.0, 0.2);
  ProblemBuilder b;
  const int x = b.AddVariables(3);
  Eigen::MatrixXd D = Eigen::MatrixXd(d.asDiagonal());
  b.AddQuadraticObjective(ToSparse(D), -q, {x, x + 1, x + 2});
  b.AddBounds(x, -1.0, 1.0);
  b.AddBounds(x + 1, -0.25, std::numeric_limits<double>::infinity());
  b.AddBounds(x + 2, -std::numeric_limits<double>::infinity(), 10.0);
  const Result r = Solve(b.Build());
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(r.x(0), 1.0, 1e-4);
  EXPECT_NEAR(r.x(1), -0.25, 1e-4);
  EXPECT_NEAR(r.x(2), 0.4, 1e-4);
  // Objective 0.5 d'x^2 - q'x at the clipped point.
  const Eigen::Vector3d xs(1.0, -0.25, 0.4);
  EXPECT_NEAR(r.objective, 0.5 * xs.dot(d.cwiseProduct(xs)) - q.dot(xs), 1e-7);
}

TEST(ProblemBuilder, QuadraticConstraintAndRotatedCone) {
  // max x1 + x2 s.t. x1^2 + x2^2 + x1 <= 2: the optimum of a linear function
  // over the disk centered (-1/2, 0) of radius 3/2: x = c + r (1, 1)/sqrt2.
  ProblemBuilder b;
  const int x = b.AddVariables(2);
  b.AddObjective(AffineExpression::Variable(x, -1.0) + AffineExpression::Variable(x + 1, -1.0));
  b.AddQuadraticConstraint(ToSparse(Eigen::Matrix2d::Identity()), Eigen::Vector2d(1.0, 0.0), 2.0,
                           {x, x + 1});
  const Result r = Solve(b.Build());
  ASSERT_EQ(r.status, Status::kOptimal);
  const double radius = 1.5;
  EXPECT_NEAR(r.x(0), -0.5 + radius / std::sqrt(2.0), 1e-4);
  EXPECT_NEAR(r.x(1), radius / std::sqrt(2.0), 1e-4);
  EXPECT_NEAR(r.objective, 0.5 - radius * std::sqrt(2.0), 1e-7);

  // Rotated cone: min t s.t. 2 t * 1 >= x^2, x = 3 -> t = 4.5.
  ProblemBuilder c;
  const int t = c.AddVariables(2);
  c.AddObjective(AffineExpression::Variable(t));
  c.AddEquality(AffineExpression::Variable(t + 1) += -3.0);
  c.AddRotatedCone(
      {AffineExpression::Variable(t), AffineExpression(1.0), AffineExpression::Variable(t + 1)});
  const Result rc = Solve(c.Build());
  ASSERT_EQ(rc.status, Status::kOptimal);
  EXPECT_NEAR(rc.objective, 4.5, 1e-7);
}

TEST(ProblemBuilder, LayoutAndPatternStability) {
  auto build = [](double scale) {
    ProblemBuilder b;
    const int x = b.AddVariables(3);
    b.AddObjective(AffineExpression::Variable(x, scale));
    b.AddInequality(AffineExpression::Variable(x, scale) += -1.0);  // scale x0 <= 1
    b.AddSecondOrderCone({AffineExpression(2.0), AffineExpression::Variable(x + 1, 0.0 * scale),
                          AffineExpression::Variable(x + 2)});
    b.AddBounds(x + 1, 0.0, 1.0);
    b.AddEquality(AffineExpression::Variable(x) + AffineExpression::Variable(x + 2));
    return b.Build();
  };
  const Problem p1 = build(1.0);
  const Problem p2 = build(3.0);
  EXPECT_EQ(p1.cones.nonnegative, 3);
  ASSERT_EQ(p1.cones.second_order.size(), 1u);
  EXPECT_EQ(p1.cones.second_order[0], 3);
  EXPECT_EQ(p1.G.rows(), 6);
  // The explicit zero coefficient is kept, so the patterns agree.
  ASSERT_EQ(p1.G.nonZeros(), p2.G.nonZeros());
  Solver solver(p1);
  EXPECT_NO_THROW(solver.UpdateData(p2.c, p2.A, p2.b, p2.G, p2.h));
  // Row 0: scale x0 + s = 1 (inequality scale x0 - 1 <= 0).
  EXPECT_DOUBLE_EQ(p2.G.coeff(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(p2.h(0), 1.0);
}

TEST(ProblemBuilder, RejectsBadIndicesAndBounds) {
  ProblemBuilder b;
  b.AddVariables(2);
  EXPECT_THROW(b.AddEquality(AffineExpression::Variable(2)), ApiError);
  EXPECT_THROW(b.AddBounds(0, 1.0, 0.0), ApiError);
  EXPECT_THROW(b.AddSecondOrderCone({}), ApiError);
  EXPECT_THROW(b.AddRotatedCone({AffineExpression(1.0)}), ApiError);
  EXPECT_THROW(b.AddQuadraticObjective(ToSparse(Eigen::Matrix2d::Identity()),
                                       Eigen::Vector3d::Zero(), {0, 1}),
               ApiError);
  EXPECT_THROW(b.AddVariables(-1), ApiError);
}

}  // namespace
}  // namespace corridor::socp
