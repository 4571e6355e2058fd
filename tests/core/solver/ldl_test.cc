#include "core/solver/ldl.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cstdint>
#include <random>
#include <vector>

#include "core/common/error.h"

namespace corridor::socp {
namespace {

// Upper-triangle CSC arrays of a dense symmetric matrix's nonzero pattern
// (diagonal always included) and the matching values.
void ToUpperCsc(const Eigen::MatrixXd& M, std::vector<int>& start, std::vector<int>& rows,
                std::vector<double>& values) {
  const int n = static_cast<int>(M.rows());
  start.assign(1, 0);
  rows.clear();
  values.clear();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      if (i == j || M(i, j) != 0.0) {
        rows.push_back(i);
        values.push_back(M(i, j));
      }
    }
    start.push_back(static_cast<int>(rows.size()));
  }
}

// A random sparse quasi-definite matrix [H B'; B -C] with H, C positive definite.
Eigen::MatrixXd RandomQuasiDefinite(int n1, int n2, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int n = n1 + n2;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) M(i, i) = (i < n1 ? 1.0 : -1.0) * (0.5 + u01(rng));
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) {
      if (u01(rng) < 0.15) {
        const bool same_block = (i < n1) == (j < n1);
        const double v = same_block ? 0.1 * u(rng) : u(rng);
        M(i, j) = M(j, i) = v;
      }
    }
  }
  return M;
}

TEST(QuasiDefiniteLdl, SolvesRandomQuasiDefiniteSystems) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const int n1 = 12, n2 = 9;
    const Eigen::MatrixXd M = RandomQuasiDefinite(n1, n2, seed);
    std::vector<int> start, rows;
    std::vector<double> values;
    ToUpperCsc(M, start, rows, values);
    QuasiDefiniteLdl ldl;
    ldl.Analyze(n1 + n2, start, rows);
    for (std::size_t p = 0; p < values.size(); ++p) {
      ldl.values()[ldl.value_index(static_cast<int>(p))] = values[p];
    }
    std::vector<signed char> sign(static_cast<std::size_t>(n1 + n2), -1);
    for (int i = 0; i < n1; ++i) sign[static_cast<std::size_t>(i)] = 1;
    EXPECT_EQ(ldl.Factor(sign, 1e-13, 1e-7), 0);
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n1 + n2);
    Eigen::VectorXd x = b;
    ldl.Solve(x);
    const Eigen::VectorXd reference = M.fullPivLu().solve(b);
    EXPECT_LT((x - reference).norm(), 1e-11 * reference.norm());
    // The permutation is a permutation.
    std::vector<int> perm = ldl.permutation();
    std::sort(perm.begin(), perm.end());
    for (int i = 0; i < n1 + n2; ++i) EXPECT_EQ(perm[static_cast<std::size_t>(i)], i);
  }
}

// Analyzes and factors M with expected signs (+ for the first n1 rows).
void AnalyzeAndFactor(const Eigen::MatrixXd& M, int n1, QuasiDefiniteLdl& ldl,
                      const std::vector<int>& sets = {}) {
  std::vector<int> start, rows;
  std::vector<double> values;
  ToUpperCsc(M, start, rows, values);
  ldl.Analyze(static_cast<int>(M.rows()), start, rows, sets);
  for (std::size_t p = 0; p < values.size(); ++p) {
    ldl.values()[ldl.value_index(static_cast<int>(p))] = values[p];
  }
  std::vector<signed char> sign(static_cast<std::size_t>(M.rows()), -1);
  for (int i = 0; i < n1; ++i) sign[static_cast<std::size_t>(i)] = 1;
  ASSERT_EQ(ldl.Factor(sign, 1e-13, 1e-7), 0);
}

TEST(QuasiDefiniteLdl, SolvePairIsBitIdenticalToTwoSolves) {
  const int n1 = 30, n2 = 20;
  const Eigen::MatrixXd M = RandomQuasiDefinite(n1, n2, 11);
  QuasiDefiniteLdl ldl;
  AnalyzeAndFactor(M, n1, ldl);
  const Eigen::VectorXd b1 = Eigen::VectorXd::Random(n1 + n2);
  const Eigen::VectorXd b2 = Eigen::VectorXd::Random(n1 + n2);
  Eigen::VectorXd x1 = b1, x2 = b2, y1 = b1, y2 = b2;
  ldl.Solve(x1);
  ldl.Solve(x2);
  ldl.SolvePair(y1, y2);
  for (int i = 0; i < n1 + n2; ++i) {
    EXPECT_EQ(x1(i), y1(i)) << i;  // exact: the same operations in the same order
    EXPECT_EQ(x2(i), y2(i)) << i;
  }
  EXPECT_LT((M * y2 - b2).norm(), 1e-11 * b2.norm());
}

TEST(QuasiDefiniteLdl, ReusesTheAnalysisOfAPatternSeenBefore) {
  const int n1 = 14, n2 = 10;
  const Eigen::MatrixXd M = RandomQuasiDefinite(n1, n2, 21);
  QuasiDefiniteLdl first, second, other_sets;
  AnalyzeAndFactor(M, n1, first);
  const std::uint64_t hits = QuasiDefiniteLdl::thread_cache_hits();
  // The same pattern with other values: the analysis is shared and the
  // factorization is that of the new values.
  const Eigen::MatrixXd M2 = 2.0 * M;
  AnalyzeAndFactor(M2, n1, second);
  EXPECT_EQ(QuasiDefiniteLdl::thread_cache_hits(), hits + 1);
  EXPECT_EQ(first.symbolic(), second.symbolic());
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n1 + n2);
  Eigen::VectorXd x1 = b, x2 = b;
  first.Solve(x1);
  second.Solve(x2);
  EXPECT_LT((M * x1 - b).norm(), 1e-11 * b.norm());
  EXPECT_LT((M2 * x2 - b).norm(), 1e-11 * b.norm());
  // Another constraint-set vector is another analysis (the ordering differs).
  std::vector<int> sets(static_cast<std::size_t>(n1 + n2), 0);
  sets.back() = 1;
  AnalyzeAndFactor(M, n1, other_sets, sets);
  EXPECT_NE(other_sets.symbolic(), first.symbolic());
  EXPECT_EQ(other_sets.permutation().back(), n1 + n2 - 1);  // set 1 is eliminated last
  // Another pattern is another analysis too.
  Eigen::MatrixXd M3 = M;
  M3(0, n1 + n2 - 1) = M3(n1 + n2 - 1, 0) = M3(0, n1 + n2 - 1) == 0.0 ? 0.5 : 0.0;
  QuasiDefiniteLdl third;
  AnalyzeAndFactor(M3, n1, third);
  EXPECT_NE(third.symbolic(), first.symbolic());
  Eigen::VectorXd x3 = b;
  third.Solve(x3);
  EXPECT_LT((M3 * x3 - b).norm(), 1e-11 * b.norm());
}

TEST(QuasiDefiniteLdl, AnalysesStayCorrectAfterTheCacheEvictsThem) {
  // More distinct patterns than the cache holds: every factorization still
  // solves its own matrix, and the first pattern is analyzed again.
  const Eigen::MatrixXd M0 = RandomQuasiDefinite(8, 6, 100);
  QuasiDefiniteLdl keep;
  AnalyzeAndFactor(M0, 8, keep);
  for (unsigned seed = 101; seed < 101 + 80; ++seed) {
    const Eigen::MatrixXd M = RandomQuasiDefinite(8, 6, seed);
    QuasiDefiniteLdl ldl;
    AnalyzeAndFactor(M, 8, ldl);
    Eigen::VectorXd x = Eigen::VectorXd::Ones(14);
    ldl.Solve(x);
    EXPECT_LT((M * x - Eigen::VectorXd::Ones(14)).norm(), 1e-11) << seed;
  }
  QuasiDefiniteLdl again;
  AnalyzeAndFactor(M0, 8, again);
  EXPECT_NE(again.symbolic(), keep.symbolic());  // evicted, analyzed anew
  Eigen::VectorXd x = Eigen::VectorXd::Ones(14), y = x;
  keep.Solve(x);  // the evicted analysis lives on in the factorization using it
  again.Solve(y);
  for (int i = 0; i < 14; ++i) EXPECT_EQ(x(i), y(i));
}

TEST(QuasiDefiniteLdl, DynamicRegularizationReplacesBadPivots) {
  // diag(1, 0) with expected signs (+, -): the zero pivot becomes -delta.
  Eigen::Matrix2d M;
  M << 1.0, 0.0, 0.0, 0.0;
  std::vector<int> start, rows;
  std::vector<double> values;
  ToUpperCsc(M, start, rows, values);
  QuasiDefiniteLdl ldl;
  ldl.Analyze(2, start, rows);
  for (std::size_t p = 0; p < values.size(); ++p) {
    ldl.values()[ldl.value_index(static_cast<int>(p))] = values[p];
  }
  EXPECT_EQ(ldl.Factor({1, -1}, 1e-13, 0.5), 1);
  Eigen::VectorXd x = Eigen::Vector2d(2.0, 1.0);
  ldl.Solve(x);
  EXPECT_NEAR(x(0), 2.0, 1e-15);
  EXPECT_NEAR(x(1), -2.0, 1e-15);  // 1 / (-0.5)
}

TEST(QuasiDefiniteLdl, RejectsBadPatterns) {
  QuasiDefiniteLdl ldl;
  // Column 1 misses its diagonal.
  EXPECT_THROW(ldl.Analyze(2, {0, 1, 2}, {0, 0}), ApiError);
  // Lower-triangle entry.
  EXPECT_THROW(ldl.Analyze(2, {0, 2, 3}, {0, 1, 1}), ApiError);
  // Inconsistent arrays.
  EXPECT_THROW(ldl.Analyze(2, {0, 1}, {0}), ApiError);
}

}  // namespace
}  // namespace corridor::socp
