#include "core/solver/ldl.h"

#include <amd.h>
#include <camd.h>
// ldl.h has no C++ linkage guard.
extern "C" {
#include <ldl.h>
}

#include <cmath>
#include <string>

#include "core/common/error.h"

namespace corridor::socp {
namespace {

// Calls f(p, pi, pj) for every entry p of the compressed-column pattern
// (col_start, rows) of an n x n matrix, where (pi, pj) is the entry's
// position (row, column) after the permutation `inverse_perm` (old index to
// new index).
template <typename F>
void ForEachPermutedEntry(int n, const std::vector<int>& col_start, const std::vector<int>& rows,
                          const std::vector<int>& inverse_perm, F&& f) {
  for (int j = 0; j < n; ++j) {
    const int pj = inverse_perm[static_cast<std::size_t>(j)];
    for (int p = col_start[static_cast<std::size_t>(j)];
         p < col_start[static_cast<std::size_t>(j) + 1]; ++p) {
      f(p, inverse_perm[static_cast<std::size_t>(rows[static_cast<std::size_t>(p)])], pj);
    }
  }
}

}  // namespace

void QuasiDefiniteLdl::Analyze(int n, const std::vector<int>& col_start,
                               const std::vector<int>& rows,
                               const std::vector<int>& constraint_sets) {
  if (n < 0 || col_start.size() != static_cast<std::size_t>(n) + 1 || col_start[0] != 0 ||
      rows.size() != static_cast<std::size_t>(col_start.back())) {
    throw ApiError("QuasiDefiniteLdl::Analyze: inconsistent compressed column arrays");
  }
  n_ = n;
  const auto un = static_cast<std::size_t>(n);
  const std::size_t nnz = rows.size();
  // Check the pattern: upper triangle, diagonal present, no duplicates.
  std::vector<int> mark(un, -1);
  for (int j = 0; j < n; ++j) {
    bool has_diagonal = false;
    for (int p = col_start[static_cast<std::size_t>(j)];
         p < col_start[static_cast<std::size_t>(j) + 1]; ++p) {
      const int i = rows[static_cast<std::size_t>(p)];
      if (i < 0 || i > j) {
        throw ApiError("QuasiDefiniteLdl::Analyze: entry outside the upper triangle in column " +
                       std::to_string(j));
      }
      if (mark[static_cast<std::size_t>(i)] == j) {
        throw ApiError("QuasiDefiniteLdl::Analyze: duplicate entry in column " + std::to_string(j));
      }
      mark[static_cast<std::size_t>(i)] = j;
      if (i == j) has_diagonal = true;
    }
    if (!has_diagonal) {
      throw ApiError("QuasiDefiniteLdl::Analyze: missing diagonal in column " + std::to_string(j));
    }
  }

  // Fill-reducing ordering of the symmetric pattern.
  perm_.assign(un, 0);
  inverse_perm_.assign(un, 0);
  if (!constraint_sets.empty() && constraint_sets.size() != un) {
    throw ApiError("QuasiDefiniteLdl::Analyze: constraint_sets must be empty or have n entries");
  }
  if (n > 0 && constraint_sets.empty()) {
    double control[AMD_CONTROL];
    double info[AMD_INFO];
    amd_defaults(control);
    const int status = amd_order(n, col_start.data(), rows.data(), perm_.data(), control, info);
    if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) {
      throw ApiError("QuasiDefiniteLdl::Analyze: AMD ordering failed with status " +
                     std::to_string(status));
    }
  } else if (n > 0) {
    double control[CAMD_CONTROL];
    double info[CAMD_INFO];
    camd_defaults(control);
    const int status = camd_order(n, col_start.data(), rows.data(), perm_.data(), control, info,
                                  constraint_sets.data());
    if (status != CAMD_OK && status != CAMD_OK_BUT_JUMBLED) {
      throw ApiError("QuasiDefiniteLdl::Analyze: CAMD ordering failed with status " +
                     std::to_string(status));
    }
  }
  for (std::size_t k = 0; k < un; ++k)
    inverse_perm_[static_cast<std::size_t>(perm_[k])] = static_cast<int>(k);

  // Permuted upper triangle C = P A P' and the map from input entries.
  c_start_.assign(un + 1, 0);
  ForEachPermutedEntry(n, col_start, rows, inverse_perm_, [&](int, int pi, int pj) {
    ++c_start_[static_cast<std::size_t>(std::max(pi, pj)) + 1];
  });
  for (std::size_t k = 0; k < un; ++k) c_start_[k + 1] += c_start_[k];
  std::vector<int> next(c_start_.begin(), c_start_.end() - 1);
  c_rows_.assign(nnz, 0);
  entry_map_.assign(nnz, 0);
  ForEachPermutedEntry(n, col_start, rows, inverse_perm_, [&](int p, int pi, int pj) {
    const int q = next[static_cast<std::size_t>(std::max(pi, pj))]++;
    c_rows_[static_cast<std::size_t>(q)] = std::min(pi, pj);
    entry_map_[static_cast<std::size_t>(p)] = q;
  });
  values_.assign(nnz, 0.0);

  // Elimination tree and column counts of L (SuiteSparse LDL, no permutation
  // since C is already permuted).
  parent_.assign(un, -1);
  l_start_.assign(un + 1, 0);
  l_count_.assign(un, 0);
  flag_.assign(un, 0);
  pattern_.assign(un, 0);
  work_.assign(un, 0.0);
  d_.assign(un, 0.0);
  if (n > 0) {
    ldl_symbolic(n, c_start_.data(), c_rows_.data(), l_start_.data(), parent_.data(),
                 l_count_.data(), flag_.data(), nullptr, nullptr);
  }
  const auto lnz = static_cast<std::size_t>(l_start_.back());
  l_rows_.assign(lnz, 0);
  l_values_.assign(lnz, 0.0);
}

int QuasiDefiniteLdl::Factor(const std::vector<signed char>& sign, double epsilon, double delta) {
  // Up-looking factorization: row k of L is found by a sparse triangular solve
  // with the already computed rows, whose pattern is the set of etree
  // ancestors reached from the nonzeros of column k of C.
  int regularized = 0;
  for (int k = 0; k < n_; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    work_[uk] = 0.0;
    int top = n_;
    flag_[uk] = k;
    l_count_[uk] = 0;
    for (int p = c_start_[uk]; p < c_start_[uk + 1]; ++p) {
      int i = c_rows_[static_cast<std::size_t>(p)];
      work_[static_cast<std::size_t>(i)] += values_[static_cast<std::size_t>(p)];
      int length = 0;
      while (flag_[static_cast<std::size_t>(i)] != k) {
        pattern_[static_cast<std::size_t>(length++)] = i;
        flag_[static_cast<std::size_t>(i)] = k;
        i = parent_[static_cast<std::size_t>(i)];
      }
      while (length > 0)
        pattern_[static_cast<std::size_t>(--top)] = pattern_[static_cast<std::size_t>(--length)];
    }
    double d = work_[uk];
    work_[uk] = 0.0;
    for (int t = top; t < n_; ++t) {
      const int i = pattern_[static_cast<std::size_t>(t)];
      const auto ui = static_cast<std::size_t>(i);
      const double yi = work_[ui];
      work_[ui] = 0.0;
      const int start = l_start_[ui];
      const int end = start + l_count_[ui];
      for (int p = start; p < end; ++p) {
        work_[static_cast<std::size_t>(l_rows_[static_cast<std::size_t>(p)])] -=
            l_values_[static_cast<std::size_t>(p)] * yi;
      }
      const double lki = yi / d_[ui];
      d -= lki * yi;
      l_rows_[static_cast<std::size_t>(end)] = k;
      l_values_[static_cast<std::size_t>(end)] = lki;
      ++l_count_[ui];
    }
    const double s = static_cast<double>(sign[static_cast<std::size_t>(perm_[uk])]);
    if (!std::isfinite(d)) return -1;
    if (s * d <= epsilon) {
      d = s * delta;
      ++regularized;
    }
    d_[uk] = d;
  }
  return regularized;
}

void QuasiDefiniteLdl::Solve(Eigen::Ref<Eigen::VectorXd> b) {
  const auto un = static_cast<std::size_t>(n_);
  for (std::size_t k = 0; k < un; ++k) work_[k] = b(perm_[k]);
  for (std::size_t j = 0; j < un; ++j) {
    const double xj = work_[j];
    for (int p = l_start_[j]; p < l_start_[j + 1]; ++p) {
      work_[static_cast<std::size_t>(l_rows_[static_cast<std::size_t>(p)])] -=
          l_values_[static_cast<std::size_t>(p)] * xj;
    }
  }
  for (std::size_t j = 0; j < un; ++j) work_[j] /= d_[j];
  for (std::size_t j = un; j-- > 0;) {
    double xj = work_[j];
    for (int p = l_start_[j]; p < l_start_[j + 1]; ++p) {
      xj -= l_values_[static_cast<std::size_t>(p)] *
            work_[static_cast<std::size_t>(l_rows_[static_cast<std::size_t>(p)])];
    }
    work_[j] = xj;
  }
  for (std::size_t k = 0; k < un; ++k) b(perm_[k]) = work_[k];
  for (std::size_t k = 0; k < un; ++k) work_[k] = 0.0;
}

}  // namespace corridor::socp
