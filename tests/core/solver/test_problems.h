#pragma once
// Random SOCPs whose outcome is known by construction, shared by the solver
// tests.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/solver/socp.h"

namespace corridor::socp::testing {

// Random sparse matrix with the given density (entries uniform in [-1, 1]).
// The pattern depends only on (rows, cols, density, pattern_seed); the values
// on value_seed.
inline SparseMatrix RandomSparse(int rows, int cols, double density, unsigned pattern_seed,
                                 unsigned value_seed) {
  std::mt19937 pattern_rng(pattern_seed);
  std::mt19937 value_rng(value_seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double, int>> t;
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      if (u01(pattern_rng) < density) t.emplace_back(i, j, value(value_rng));
    }
  }
  // Every row and column gets at least one entry (diagonal-ish) so that the
  // pattern is not degenerate.
  for (int i = 0; i < std::max(rows, cols); ++i) {
    if (rows > 0 && cols > 0) t.emplace_back(i % rows, i % cols, 1.0 + 0.5 * value(value_rng));
  }
  SparseMatrix M(rows, cols);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
  return M;
}

// A point of the boundary or interior of each cone block, with a
// complementary partner: on return s, z in K with s'z = 0.
inline void ComplementaryPair(const Cones& cones, std::mt19937& rng, Eigen::VectorXd& s,
                              Eigen::VectorXd& z) {
  std::uniform_real_distribution<double> u(0.1, 2.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int m = cones.Dimension();
  s.setZero(m);
  z.setZero(m);
  for (int i = 0; i < cones.nonnegative; ++i) {
    if (i % 2 == 0) {
      s(i) = u(rng);
    } else {
      z(i) = u(rng);
    }
  }
  int o = cones.nonnegative;
  int k = 0;
  for (const int q : cones.second_order) {
    if (q == 1 || k % 3 == 2) {
      // One strictly interior, the other zero.
      s(o) = u(rng);
      if (q > 1) {
        Eigen::VectorXd v(q - 1);
        for (int r = 0; r < q - 1; ++r) v(r) = normal(rng);
        s.segment(o + 1, q - 1) = 0.5 * s(o) * v / v.norm();
      }
    } else {
      Eigen::VectorXd v(q - 1);
      for (int r = 0; r < q - 1; ++r) v(r) = normal(rng);
      const double scale_s = u(rng);
      const double scale_z = u(rng);
      s(o) = scale_s * v.norm();
      s.segment(o + 1, q - 1) = scale_s * v;
      z(o) = scale_z * v.norm();
      z.segment(o + 1, q - 1) = -scale_z * v;
    }
    o += q;
    ++k;
  }
}

// A random point in the interior of K.
inline Eigen::VectorXd InteriorPoint(const Cones& cones, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.5, 2.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd v(cones.Dimension());
  for (int i = 0; i < cones.nonnegative; ++i) v(i) = u(rng);
  int o = cones.nonnegative;
  for (const int q : cones.second_order) {
    double tail = 0.0;
    for (int r = 1; r < q; ++r) {
      v(o + r) = normal(rng);
      tail += v(o + r) * v(o + r);
    }
    v(o) = std::sqrt(tail) + u(rng);
    o += q;
  }
  return v;
}

// A feasible, bounded problem with a known primal-dual optimal solution.
struct KnownSolution {
  Problem problem;
  Eigen::VectorXd x, y, z, s;
  double optimal_value = 0.0;
};

// value_seed changes the numbers but not the sparsity pattern.
inline KnownSolution RandomFeasible(int n, int p, const Cones& cones, unsigned pattern_seed,
                                    unsigned value_seed) {
  KnownSolution k;
  std::mt19937 rng(value_seed * 7919u + 13u);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int m = cones.Dimension();
  Problem& pr = k.problem;
  pr.cones = cones;
  pr.A = RandomSparse(p, n, 0.3, pattern_seed, value_seed);
  pr.G = RandomSparse(m, n, 0.3, pattern_seed + 1, value_seed + 1);
  k.x = Eigen::VectorXd::NullaryExpr(n, [&]() { return normal(rng); });
  k.y = Eigen::VectorXd::NullaryExpr(p, [&]() { return normal(rng); });
  ComplementaryPair(cones, rng, k.s, k.z);
  pr.b = pr.A * k.x;
  pr.h = pr.G * k.x + k.s;
  pr.c = -(pr.A.transpose() * k.y + pr.G.transpose() * k.z);
  pr.objective_constant = 0.25;
  k.optimal_value = pr.c.dot(k.x) + pr.objective_constant;
  return k;
}

// A primal infeasible problem: y, z with A'y + G'z = 0, z in K, b'y + h'z = -1.
inline Problem RandomPrimalInfeasible(int n, int p, const Cones& cones, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int m = cones.Dimension();
  Problem pr;
  pr.cones = cones;
  Eigen::MatrixXd A = Eigen::MatrixXd(RandomSparse(p, n, 0.4, seed, seed + 1));
  Eigen::MatrixXd G = Eigen::MatrixXd(RandomSparse(m, n, 0.4, seed + 2, seed + 3));
  const Eigen::VectorXd y = Eigen::VectorXd::NullaryExpr(p, [&]() { return normal(rng); });
  const Eigen::VectorXd z = InteriorPoint(cones, rng);
  const Eigen::VectorXd r = A.transpose() * y + G.transpose() * z;
  G -= z * r.transpose() / z.squaredNorm();
  pr.A = A.sparseView();
  pr.G = G.sparseView();
  pr.b = Eigen::VectorXd::NullaryExpr(p, [&]() { return normal(rng); });
  pr.h = Eigen::VectorXd::NullaryExpr(m, [&]() { return normal(rng); });
  pr.h += z * (-1.0 - pr.b.dot(y) - pr.h.dot(z)) / z.squaredNorm();
  pr.c = Eigen::VectorXd::NullaryExpr(n, [&]() { return normal(rng); });
  return pr;
}

// A dual infeasible (primal unbounded) problem: x, s with A x = 0,
// G x + s = 0, s in K, c'x = -1, and a strictly feasible primal point.
inline Problem RandomDualInfeasible(int n, int p, const Cones& cones, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Problem pr;
  pr.cones = cones;
  Eigen::MatrixXd A = Eigen::MatrixXd(RandomSparse(p, n, 0.4, seed, seed + 1));
  Eigen::MatrixXd G = Eigen::MatrixXd(RandomSparse(cones.Dimension(), n, 0.4, seed + 2, seed + 3));
  const Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(n, [&]() { return normal(rng); });
  const Eigen::VectorXd s = InteriorPoint(cones, rng);
  A -= (A * x) * x.transpose() / x.squaredNorm();
  G -= (G * x + s) * x.transpose() / x.squaredNorm();
  pr.A = A.sparseView();
  pr.G = G.sparseView();
  pr.c = Eigen::VectorXd::NullaryExpr(n, [&]() { return normal(rng); });
  pr.c += x * (-1.0 - pr.c.dot(x)) / x.squaredNorm();
  const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&]() { return normal(rng); });
  pr.b = A * x0;
  pr.h = G * x0 + InteriorPoint(cones, rng);
  return pr;
}

// Distance of v from the cone (0 when v in K): the largest violation.
inline double ConeViolation(const Cones& cones, const Eigen::VectorXd& v) {
  double worst = 0.0;
  for (int i = 0; i < cones.nonnegative; ++i) worst = std::max(worst, -v(i));
  int o = cones.nonnegative;
  for (const int q : cones.second_order) {
    worst = std::max(worst, v.segment(o + 1, q - 1).norm() - v(o));
    o += q;
  }
  return worst;
}

// The same problem with its variables and constraint rows rescaled by factors
// 10^u, u uniform in [-log10_range, log10_range]: x = D x' (c' = D c, A' = A D,
// G' = G D) and rows multiplied by positive factors (one factor per
// second-order cone, so that the cone is kept; b and h with them). The
// optimal value is unchanged and x' = D^{-1} x maps the solutions onto each
// other; the numbers the solver sees span up to 10^(4 log10_range) more
// orders of magnitude than the original's.
inline Problem Rescaled(const Problem& original, double log10_range, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> exponent(-log10_range, log10_range);
  auto factor = [&]() { return std::pow(10.0, exponent(rng)); };
  const auto n = original.c.size();
  Eigen::VectorXd col(n), row_a(original.A.rows()), row_g(original.G.rows());
  for (Eigen::Index j = 0; j < n; ++j) col(j) = factor();
  for (Eigen::Index i = 0; i < row_a.size(); ++i) row_a(i) = factor();
  for (int i = 0; i < original.cones.nonnegative; ++i) row_g(i) = factor();
  int o = original.cones.nonnegative;
  for (const int q : original.cones.second_order) {
    row_g.segment(o, q).setConstant(factor());
    o += q;
  }
  Problem p = original;
  p.c = original.c.cwiseProduct(col);
  p.A = row_a.asDiagonal() * original.A * col.asDiagonal();
  p.G = row_g.asDiagonal() * original.G * col.asDiagonal();
  p.A.makeCompressed();
  p.G.makeCompressed();
  p.b = original.b.cwiseProduct(row_a);
  p.h = original.h.cwiseProduct(row_g);
  return p;
}

}  // namespace corridor::socp::testing
