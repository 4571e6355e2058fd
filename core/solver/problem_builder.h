#pragma once
// Incremental construction of standard-form SOCPs (corridor::socp::Problem)
// from variables, affine expressions, linear equalities and inequalities,
// second-order (plain and rotated) cone constraints and convex quadratic
// terms. Coefficients are collected as sparse triplets and compressed once in
// Build().
//
// Pattern stability: Build() produces matrices whose sparsity pattern depends
// only on the sequence of calls and the variable indices in their terms, not
// on the coefficient values (zero coefficients are kept as explicit entries).
// A caller that rebuilds the same problem structure with new numbers (an SCP
// iteration, a guidance cycle) can therefore pass the new A, G to
// Solver::UpdateData(). Quadratic terms are the exception noted at
// FactorPsd().

#include <Eigen/Core>

#include <vector>

#include "core/solver/socp.h"

namespace corridor::socp {

struct LinearTerm {
  int variable = 0;
  double coefficient = 0.0;
};

// The affine function sum_k terms[k].coefficient * x[terms[k].variable] +
// constant. Repeated variables are summed.
struct AffineExpression {
  std::vector<LinearTerm> terms;
  double constant = 0.0;

  AffineExpression() = default;
  // The constant function.
  explicit AffineExpression(double value) : constant(value) {}
  // coefficient * x[variable].
  static AffineExpression Variable(int variable, double coefficient = 1.0);

  // Appends coefficient * x[variable]; returns *this.
  AffineExpression& Add(int variable, double coefficient);
  AffineExpression& operator+=(const AffineExpression& other);
  AffineExpression& operator-=(const AffineExpression& other);
  AffineExpression& operator+=(double value);
  AffineExpression& operator*=(double scale);
};

AffineExpression operator+(AffineExpression a, const AffineExpression& b);
AffineExpression operator-(AffineExpression a, const AffineExpression& b);
AffineExpression operator*(double scale, AffineExpression a);

// A factor F (r x k, r <= k) with F'F = P of a symmetric positive
// semidefinite k x k matrix P (both triangles stored). A diagonal P gives
// F = diag(sqrt(P_ii)) restricted to its positive entries; otherwise a sparse
// LDL' factorization with an AMD ordering of the rows and columns that are not
// identically zero is used, and if it meets a zero pivot (a singular P) a
// dense eigendecomposition (supported rows and columns only, at most 2000).
// The pattern of F depends on the values of P only through which diagonal
// entries (diagonal P) or pivots are zero. Throws corridor::ApiError if P is
// not square, not symmetric (relative tolerance 1e-12) or not positive
// semidefinite (a pivot or eigenvalue below -1e-12 times the largest), or if a
// singular P is too large for the dense fallback.
SparseMatrix FactorPsd(const SparseMatrix& P);

class ProblemBuilder {
 public:
  // Adds `count` >= 0 free variables and returns the index of the first.
  int AddVariables(int count);
  int num_variables() const { return num_variables_; }

  // Adds e to the objective (its constant goes to the objective constant).
  void AddObjective(const AffineExpression& e);

  // Accuracy note: in epigraph form a final gap g leaves x within about
  // sqrt(g / lambda_min(P)) of the minimizer (the objective itself is within
  // g); tighten Settings::absolute_gap_tolerance / relative_gap_tolerance
  // when the minimizer itself is needed to many digits.
  //
  // Adds 0.5 x_v'P x_v + q'x_v to the objective, where x_v are the variables
  // listed in `variables` (P is k x k symmetric PSD, q has k entries), through
  // a new epigraph variable t >= 0.5 x_v'P x_v expressed as the rotated cone
  // (t, 1, F x_v) with F = FactorPsd(P). Returns the index of t. Throws
  // corridor::ApiError on inconsistent sizes, a bad variable index or a P
  // that FactorPsd rejects.
  int AddQuadraticObjective(const SparseMatrix& P, const Eigen::VectorXd& q,
                            const std::vector<int>& variables);

  // Adds weight * e(x)^2 to the objective, e an affine expression of one
  // variable (a x_v + b): the solver's quadratic diagonal gets 2 weight a^2,
  // c gets 2 weight a b and the constant weight b^2, with no cone. weight >=
  // 0. Throws corridor::ApiError if e has other than one variable term or
  // weight is negative or not finite.
  void AddSquaredTerm(const AffineExpression& e, double weight);

  // e(x) = 0.
  void AddEquality(const AffineExpression& e);
  // e(x) <= 0.
  void AddInequality(const AffineExpression& e);
  // lower <= x[variable] <= upper; an infinite bound is omitted. Throws
  // corridor::ApiError if lower > upper or a bound is NaN.
  void AddBounds(int variable, double lower, double upper);
  // (e_0, ..., e_{q-1}) in the second-order cone: e_0 >= ||(e_1, ..., e_{q-1})||.
  // Requires q >= 1.
  void AddSecondOrderCone(const std::vector<AffineExpression>& e);
  // (e_0, ..., e_{q-1}) in the rotated cone: 2 e_0 e_1 >= ||(e_2, ...)||^2,
  // e_0, e_1 >= 0; stored as the standard cone ((e_0 + e_1)/sqrt2,
  // (e_0 - e_1)/sqrt2, e_2, ...). Requires q >= 2.
  void AddRotatedCone(const std::vector<AffineExpression>& e);
  // x_v'P x_v + a'x_v <= b over the listed variables (P symmetric PSD), as
  // the rotated cone ((b - a'x_v)/2, 1, F x_v) with F = FactorPsd(P).
  void AddQuadraticConstraint(const SparseMatrix& P, const Eigen::VectorXd& a, double b,
                              const std::vector<int>& variables);

  int num_equalities() const { return static_cast<int>(equalities_.size()); }
  int num_inequalities() const { return static_cast<int>(nonnegative_.size()); }
  int num_cones() const { return static_cast<int>(cones_.size()); }

  // The standard-form problem: equalities in insertion order; the orthant
  // rows (inequalities and bounds, in insertion order) first in s, then the
  // cones in insertion order.
  Problem Build() const;

 private:
  void Check(const AffineExpression& e, const char* where) const;

  int num_variables_ = 0;
  AffineExpression objective_;
  std::vector<std::pair<int, double>> quadratic_;  // (variable, q_v) terms of the diagonal
  std::vector<AffineExpression> equalities_;
  std::vector<AffineExpression> nonnegative_;  // each must be >= 0
  std::vector<std::vector<AffineExpression>> cones_;
};

}  // namespace corridor::socp
