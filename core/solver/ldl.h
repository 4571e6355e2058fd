#pragma once
// Sparse LDL' factorization of symmetric quasi-definite matrices with a
// fill-reducing ordering and dynamic regularization.
//
// Usage: Analyze() once per sparsity pattern (AMD ordering from SuiteSparse,
// elimination tree, column counts and row patterns), then for each new set of
// values write them through value_index() into values(), call Factor() and
// Solve(). Factor() and Solve() allocate nothing.
//
// The symbolic analysis is a pure function of the pattern, so each thread
// keeps its most recent analyses (at most 64, at most 128 MiB) and Analyze()
// of a pattern seen before on that thread reuses it instead of ordering
// again: the guidance builds a new solver for every cycle, and cycle k of
// every trial of a campaign has the same pattern. Results do not depend on
// whether the analysis came from the cache.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace corridor::socp {

// The ordering and symbolic factor of one pattern (immutable once built,
// shared between factorizations of that pattern).
struct LdlSymbolic {
  int n = 0;
  // The pattern it was computed for (the cache's key).
  std::vector<int> key_col_start, key_rows, key_sets;
  // The fill-reducing permutation: row k of P A P' is row perm[k] of A.
  std::vector<int> perm, inverse_perm;
  // Permuted upper triangle C in compressed column form, and where each
  // input entry lands in it.
  std::vector<int> c_start, c_rows, entry_map;
  // Columns of L: start and row indices.
  std::vector<int> l_start, l_rows;
  // Rows of L: row k's columns in the order the factorization visits them,
  // and each entry's position in l_rows.
  std::vector<int> row_start, row_columns, row_positions;
  // Rows of L with their columns sorted (the forward solve's order), and the
  // slot there of each entry of row_columns.
  std::vector<int> row_sorted_columns, row_slot;

  std::size_t bytes() const;
};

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
  int value_index(int entry) const { return symbolic_->entry_map[static_cast<std::size_t>(entry)]; }
  // Values of the permuted matrix, written by the caller through value_index().
  double* values() { return values_.data(); }

  // Numeric factorization P A P' = L D L'. sign[i] (in the original ordering)
  // is +1 or -1, the expected sign of pivot i. A pivot d with sign * d <=
  // epsilon is replaced by sign * delta. Returns the number of such
  // replacements, or -1 if a non-finite pivot occurred.
  int Factor(const std::vector<signed char>& sign, double epsilon, double delta);

  // Solves A x = b in place (b is overwritten by x), b has size().
  void Solve(Eigen::Ref<Eigen::VectorXd> b);
  // Solves A x1 = b1 and A x2 = b2 in one pass over the factor. Each result
  // is bit-identical to Solve() on that right-hand side alone.
  void SolvePair(Eigen::Ref<Eigen::VectorXd> b1, Eigen::Ref<Eigen::VectorXd> b2);

  // Nonzeros strictly below the diagonal of L.
  long long factor_nonzeros() const { return static_cast<long long>(symbolic_->l_rows.size()); }
  // The fill-reducing permutation: row k of P A P' is row permutation()[k] of A.
  const std::vector<int>& permutation() const { return symbolic_->perm; }
  // The symbolic analysis in use (shared with every factorization of the
  // same pattern analyzed on this thread while it stays cached).
  const LdlSymbolic* symbolic() const { return symbolic_.get(); }
  // How many Analyze() calls on the calling thread reused a cached analysis.
  static std::uint64_t thread_cache_hits();

 private:
  int n_ = 0;
  std::shared_ptr<const LdlSymbolic> symbolic_;
  // Values of C, written by the caller through value_index().
  std::vector<double> values_;
  // Numeric factor: L by columns, L by rows (row_sorted_columns' order), D.
  std::vector<double> l_values_, row_values_, d_;
  // The triangular solves of Solve() (kColumns 1) and SolvePair() (2) on
  // the columns b[c], each of size().
  template <std::size_t kColumns>
  void SolveColumns(double* const* b);

  // Workspaces: Factor()'s (kept zero between rows) and the solves' (up to
  // two columns interleaved).
  std::vector<double> work_, solve_work_;
};

}  // namespace corridor::socp
