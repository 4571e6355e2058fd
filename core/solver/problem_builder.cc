#include "core/solver/problem_builder.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

#include "core/common/error.h"

namespace corridor::socp {
namespace {

constexpr double kPsdTolerance = 1e-12;

// Rows of F as affine expressions of the listed variables: (F x_v)_r.
std::vector<AffineExpression> FactorRows(const SparseMatrix& F, const std::vector<int>& variables) {
  std::vector<AffineExpression> rows(static_cast<std::size_t>(F.rows()));
  for (int j = 0; j < F.cols(); ++j) {
    for (SparseMatrix::InnerIterator it(F, j); it; ++it) {
      rows[static_cast<std::size_t>(it.row())].Add(variables[static_cast<std::size_t>(j)],
                                                   it.value());
    }
  }
  return rows;
}

}  // namespace

AffineExpression AffineExpression::Variable(int variable, double coefficient) {
  AffineExpression e;
  e.terms.push_back({variable, coefficient});
  return e;
}

AffineExpression& AffineExpression::Add(int variable, double coefficient) {
  terms.push_back({variable, coefficient});
  return *this;
}

AffineExpression& AffineExpression::operator+=(const AffineExpression& other) {
  terms.insert(terms.end(), other.terms.begin(), other.terms.end());
  constant += other.constant;
  return *this;
}

AffineExpression& AffineExpression::operator-=(const AffineExpression& other) {
  for (const auto& t : other.terms) terms.push_back({t.variable, -t.coefficient});
  constant -= other.constant;
  return *this;
}

AffineExpression& AffineExpression::operator+=(double value) {
  constant += value;
  return *this;
}

AffineExpression& AffineExpression::operator*=(double scale) {
  for (auto& t : terms) t.coefficient *= scale;
  constant *= scale;
  return *this;
}

AffineExpression operator+(AffineExpression a, const AffineExpression& b) { return a += b; }
AffineExpression operator-(AffineExpression a, const AffineExpression& b) { return a -= b; }
AffineExpression operator*(double scale, AffineExpression a) { return a *= scale; }

SparseMatrix FactorPsd(const SparseMatrix& P_in) {
  if (P_in.rows() != P_in.cols()) {
    throw ApiError(fmt::format("FactorPsd: P is {} x {}, not square", P_in.rows(), P_in.cols()));
  }
  SparseMatrix P = P_in;
  P.makeCompressed();
  const int k = static_cast<int>(P.rows());
  double max_abs = 0.0;
  bool diagonal = true;
  for (int j = 0; j < k; ++j) {
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
      if (!std::isfinite(it.value())) throw ApiError("FactorPsd: P has a non-finite entry");
      max_abs = std::max(max_abs, std::abs(it.value()));
      if (it.row() != j && it.value() != 0.0) diagonal = false;
    }
  }
  const SparseMatrix Pt = P.transpose();
  if ((P - Pt).norm() >
      kPsdTolerance * std::max(1.0, max_abs) * std::sqrt(static_cast<double>(P.nonZeros()) + 1.0)) {
    throw ApiError("FactorPsd: P is not symmetric");
  }
  if (diagonal) {
    std::vector<Eigen::Triplet<double, int>> triplets;
    int row = 0;
    for (int j = 0; j < k; ++j) {
      const double d = P.coeff(j, j);
      if (d < -kPsdTolerance * max_abs) {
        throw ApiError(
            fmt::format("FactorPsd: P is not positive semidefinite (P[{0}][{0}] = {1})", j, d));
      }
      if (d > 0.0) triplets.emplace_back(row++, j, std::sqrt(d));
    }
    SparseMatrix F(row, k);
    F.setFromTriplets(triplets.begin(), triplets.end());
    return F;
  }
  // Restrict to the rows/columns that are not identically zero.
  std::vector<int> support;
  std::vector<int> position(static_cast<std::size_t>(k), -1);
  for (int j = 0; j < k; ++j) {
    bool nonzero = false;
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) nonzero = nonzero || it.value() != 0.0;
    if (nonzero) {
      position[static_cast<std::size_t>(j)] = static_cast<int>(support.size());
      support.push_back(j);
    }
  }
  const int r = static_cast<int>(support.size());
  std::vector<Eigen::Triplet<double, int>> sub_triplets;
  for (const int j : support) {
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
      const int i = position[static_cast<std::size_t>(it.row())];
      if (i >= 0) sub_triplets.emplace_back(i, position[static_cast<std::size_t>(j)], it.value());
    }
  }
  SparseMatrix S(r, r);
  S.setFromTriplets(sub_triplets.begin(), sub_triplets.end());
  std::vector<Eigen::Triplet<double, int>> triplets;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(S);
  bool sparse_ok = ldlt.info() == Eigen::Success;
  if (sparse_ok) {
    const Eigen::VectorXd D = ldlt.vectorD();
    const double dmax = D.size() > 0 ? D.cwiseAbs().maxCoeff() : 0.0;
    for (Eigen::Index i = 0; i < D.size(); ++i) {
      if (D(i) < -kPsdTolerance * dmax) {
        throw ApiError("FactorPsd: P is not positive semidefinite (negative pivot)");
      }
      if (!(D(i) > kPsdTolerance * dmax) || !std::isfinite(D(i))) sparse_ok = false;
    }
    if (sparse_ok) {
      // S = Perm^{-1} L D L' Perm, so F_sub = D^{1/2} L' Perm.
      const SparseMatrix Lt = SparseMatrix(ldlt.matrixL()).transpose();
      SparseMatrix Fsub = D.cwiseSqrt().asDiagonal() * Lt;
      Fsub = Fsub * ldlt.permutationP();
      for (int j = 0; j < Fsub.cols(); ++j) {
        for (SparseMatrix::InnerIterator it(Fsub, j); it; ++it) {
          triplets.emplace_back(static_cast<int>(it.row()), support[static_cast<std::size_t>(j)],
                                it.value());
        }
      }
      SparseMatrix F(r, k);
      F.setFromTriplets(triplets.begin(), triplets.end());
      return F;
    }
  }
  if (r > 2000) {
    throw ApiError(fmt::format(
        "FactorPsd: P is singular on {} supported rows, too many for the dense fallback (2000)",
        r));
  }
  const Eigen::MatrixXd dense = Eigen::MatrixXd(S);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(dense);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double lmax = r > 0 ? lambda.cwiseAbs().maxCoeff() : 0.0;
  int row = 0;
  for (int i = 0; i < r; ++i) {
    if (lambda(i) < -kPsdTolerance * lmax) {
      throw ApiError(
          fmt::format("FactorPsd: P is not positive semidefinite (eigenvalue {})", lambda(i)));
    }
    if (lambda(i) <= kPsdTolerance * lmax) continue;
    const double scale = std::sqrt(lambda(i));
    for (int j = 0; j < r; ++j) {
      triplets.emplace_back(row, support[static_cast<std::size_t>(j)],
                            scale * eig.eigenvectors()(j, i));
    }
    ++row;
  }
  SparseMatrix F(row, k);
  F.setFromTriplets(triplets.begin(), triplets.end());
  return F;
}

int ProblemBuilder::AddVariables(int count) {
  if (count < 0) throw ApiError("ProblemBuilder::AddVariables: count must be >= 0");
  const int first = num_variables_;
  num_variables_ += count;
  return first;
}

void ProblemBuilder::Check(const AffineExpression& e, const char* where) const {
  for (const auto& t : e.terms) {
    if (t.variable < 0 || t.variable >= num_variables_) {
      throw ApiError(fmt::format("ProblemBuilder::{}: variable index {} out of range [0, {})",
                                 where, t.variable, num_variables_));
    }
    if (!std::isfinite(t.coefficient)) {
      throw ApiError(fmt::format("ProblemBuilder::{}: non-finite coefficient", where));
    }
  }
  if (!std::isfinite(e.constant)) {
    throw ApiError(fmt::format("ProblemBuilder::{}: non-finite constant", where));
  }
}

void ProblemBuilder::AddObjective(const AffineExpression& e) {
  Check(e, "AddObjective");
  objective_ += e;
}

void ProblemBuilder::AddSquaredTerm(const AffineExpression& e, double weight) {
  Check(e, "AddSquaredTerm");
  if (e.terms.size() != 1) {
    throw ApiError(
        fmt::format("ProblemBuilder::AddSquaredTerm: the expression has {} variable "
                    "terms, one expected",
                    e.terms.size()));
  }
  if (!(weight >= 0.0) || !std::isfinite(weight)) {
    throw ApiError(fmt::format(
        "ProblemBuilder::AddSquaredTerm: weight = {} must be a finite number >= 0", weight));
  }
  const int v = e.terms.front().variable;
  const double a = e.terms.front().coefficient;
  quadratic_.emplace_back(v, 2.0 * weight * a * a);
  objective_.Add(v, 2.0 * weight * a * e.constant);
  objective_.constant += weight * e.constant * e.constant;
}

int ProblemBuilder::AddQuadraticObjective(const SparseMatrix& P, const Eigen::VectorXd& q,
                                          const std::vector<int>& variables) {
  const auto k = static_cast<Eigen::Index>(variables.size());
  if (P.rows() != k || P.cols() != k || q.size() != k) {
    throw ApiError(fmt::format(
        "ProblemBuilder::AddQuadraticObjective: P is {} x {} and q has {} entries for {} variables",
        P.rows(), P.cols(), q.size(), k));
  }
  AffineExpression linear;
  for (Eigen::Index i = 0; i < k; ++i) linear.Add(variables[static_cast<std::size_t>(i)], q(i));
  Check(linear, "AddQuadraticObjective");
  const SparseMatrix F = FactorPsd(P);
  const int t = AddVariables(1);
  std::vector<AffineExpression> cone;
  cone.push_back(AffineExpression::Variable(t));
  cone.emplace_back(1.0);
  for (auto& row : FactorRows(F, variables)) cone.push_back(std::move(row));
  AddRotatedCone(cone);
  linear.Add(t, 1.0);
  objective_ += linear;
  return t;
}

void ProblemBuilder::AddEquality(const AffineExpression& e) {
  Check(e, "AddEquality");
  equalities_.push_back(e);
}

void ProblemBuilder::AddInequality(const AffineExpression& e) {
  Check(e, "AddInequality");
  nonnegative_.push_back(-1.0 * e);
}

void ProblemBuilder::AddBounds(int variable, double lower, double upper) {
  if (variable < 0 || variable >= num_variables_) {
    throw ApiError(fmt::format("ProblemBuilder::AddBounds: variable index {} out of range [0, {})",
                               variable, num_variables_));
  }
  if (std::isnan(lower) || std::isnan(upper) || lower > upper) {
    throw ApiError(fmt::format("ProblemBuilder::AddBounds: invalid bounds [{}, {}] on variable {}",
                               lower, upper, variable));
  }
  if (std::isfinite(lower)) nonnegative_.push_back(AffineExpression::Variable(variable) += -lower);
  if (std::isfinite(upper)) {
    nonnegative_.push_back(AffineExpression::Variable(variable, -1.0) += upper);
  }
}

void ProblemBuilder::AddSecondOrderCone(const std::vector<AffineExpression>& e) {
  if (e.empty()) throw ApiError("ProblemBuilder::AddSecondOrderCone: the cone needs >= 1 entry");
  for (const auto& x : e) Check(x, "AddSecondOrderCone");
  cones_.push_back(e);
}

void ProblemBuilder::AddRotatedCone(const std::vector<AffineExpression>& e) {
  if (e.size() < 2) throw ApiError("ProblemBuilder::AddRotatedCone: the cone needs >= 2 entries");
  for (const auto& x : e) Check(x, "AddRotatedCone");
  const double r = std::sqrt(0.5);
  std::vector<AffineExpression> standard;
  standard.push_back(r * (e[0] + e[1]));
  standard.push_back(r * (e[0] - e[1]));
  standard.insert(standard.end(), e.begin() + 2, e.end());
  cones_.push_back(std::move(standard));
}

void ProblemBuilder::AddQuadraticConstraint(const SparseMatrix& P, const Eigen::VectorXd& a,
                                            double b, const std::vector<int>& variables) {
  const auto k = static_cast<Eigen::Index>(variables.size());
  if (P.rows() != k || P.cols() != k || a.size() != k) {
    throw ApiError(fmt::format(
        "ProblemBuilder::AddQuadraticConstraint: P is {} x {} and a has {} entries for {} "
        "variables",
        P.rows(), P.cols(), a.size(), k));
  }
  AffineExpression slack(0.5 * b);  // (b - a'x) / 2
  for (Eigen::Index i = 0; i < k; ++i)
    slack.Add(variables[static_cast<std::size_t>(i)], -0.5 * a(i));
  Check(slack, "AddQuadraticConstraint");
  const SparseMatrix F = FactorPsd(P);
  std::vector<AffineExpression> cone;
  cone.push_back(std::move(slack));
  cone.emplace_back(1.0);
  for (auto& row : FactorRows(F, variables)) cone.push_back(std::move(row));
  AddRotatedCone(cone);
}

Problem ProblemBuilder::Build() const {
  Problem pr;
  const int n = num_variables_;
  pr.c.setZero(n);
  for (const auto& t : objective_.terms) pr.c(t.variable) += t.coefficient;
  pr.objective_constant = objective_.constant;
  if (!quadratic_.empty()) {
    pr.quadratic.setZero(n);
    for (const auto& [v, qv] : quadratic_) pr.quadratic(v) += qv;
  }
  std::vector<Eigen::Triplet<double, int>> a, g;
  const auto p = static_cast<Eigen::Index>(equalities_.size());
  pr.b.setZero(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const auto& e = equalities_[static_cast<std::size_t>(i)];
    for (const auto& t : e.terms) a.emplace_back(static_cast<int>(i), t.variable, t.coefficient);
    pr.b(i) = -e.constant;
  }
  int m = static_cast<int>(nonnegative_.size());
  for (const auto& cone : cones_) m += static_cast<int>(cone.size());
  pr.h.setZero(m);
  int row = 0;
  // A row e(x) in the cone: s = e(x), i.e. -e.terms x + s = e.constant.
  auto add_row = [&](const AffineExpression& e) {
    for (const auto& t : e.terms) g.emplace_back(row, t.variable, -t.coefficient);
    pr.h(row) = e.constant;
    ++row;
  };
  for (const auto& e : nonnegative_) add_row(e);
  for (const auto& cone : cones_) {
    for (const auto& e : cone) add_row(e);
    pr.cones.second_order.push_back(static_cast<int>(cone.size()));
  }
  pr.cones.nonnegative = static_cast<int>(nonnegative_.size());
  pr.A.resize(p, n);
  pr.A.setFromTriplets(a.begin(), a.end());
  pr.A.makeCompressed();
  pr.G.resize(m, n);
  pr.G.setFromTriplets(g.begin(), g.end());
  pr.G.makeCompressed();
  return pr;
}

}  // namespace corridor::socp
