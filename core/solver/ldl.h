#pragma once
// Sparse LDL' factorization of symmetric quasi-definite matrices with a
// fill-reducing ordering and dynamic regularization.
//
// Usage: Analyze() once per sparsity pattern (AMD ordering from SuiteSparse,
// elimination tree and column counts), then for each new set of values write
// them through value_index() into values(), call Factor() and Solve(). Factor()
// and Solve() allocate nothing.

#include <Eigen/Core>

#include <vector>

namespace corridor::socp {

class QuasiDefiniteLdl {
 public:
  // Analyzes the pattern of the upper triangle (row <= column) of a symmetric
  // n x n matrix given in compressed sparse column form (col_start has n + 1
  // entries, rows has col_start[n]). Every diagonal entry must be present and
  // entries must be unique. Throws corridor::ApiError otherwise.
  //
  // With `constraint_sets` empty the ordering is AMD. Otherwise it has n
  // entries and the ordering is constrained AMD (CAMD): every row of set 0 is
  // eliminated before any row of set 1, and so on.
  void Analyze(int n, const std::vector<int>& col_start, const std::vector<int>& rows,
               const std::vector<int>& constraint_sets = {});

  int size() const { return n_; }
  // Position in values() of the input entry number `entry` (in the order of
  // `rows` given to Analyze()).
  int value_index(int entry) const { return entry_map_[static_cast<std::size_t>(entry)]; }
  // Values of the permuted matrix, written by the caller through value_index().
  double* values() { return values_.data(); }

  // Numeric factorization P A P' = L D L'. sign[i] (in the original ordering)
  // is +1 or -1, the expected sign of pivot i. A pivot d with sign * d <=
  // epsilon is replaced by sign * delta. Returns the number of such
  // replacements, or -1 if a non-finite pivot occurred.
  int Factor(const std::vector<signed char>& sign, double epsilon, double delta);

  // Solves A x = b in place (b is overwritten by x), b has size().
  void Solve(Eigen::Ref<Eigen::VectorXd> b);

  // Nonzeros strictly below the diagonal of L.
  long long factor_nonzeros() const { return static_cast<long long>(l_start_.back()); }
  // The fill-reducing permutation: row k of P A P' is row permutation()[k] of A.
  const std::vector<int>& permutation() const { return perm_; }

 private:
  int n_ = 0;
  std::vector<int> perm_, inverse_perm_;
  // Permuted upper triangle in compressed column form.
  std::vector<int> c_start_, c_rows_;
  std::vector<double> values_;
  std::vector<int> entry_map_;
  // Symbolic factor.
  std::vector<int> parent_, l_start_, l_count_;
  // Numeric factor.
  std::vector<int> l_rows_;
  std::vector<double> l_values_, d_;
  // Workspace.
  std::vector<double> work_;
  std::vector<int> flag_, pattern_;
};

}  // namespace corridor::socp
