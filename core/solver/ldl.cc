#include "core/solver/ldl.h"

#include <amd.h>
#include <camd.h>
// ldl.h has no C++ linkage guard.
extern "C" {
#include <ldl.h>
}

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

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

namespace {

// Validates the pattern and computes its ordering and symbolic factor.
std::shared_ptr<const LdlSymbolic> ComputeSymbolic(int n, const std::vector<int>& col_start,
                                                   const std::vector<int>& rows,
                                                   const std::vector<int>& constraint_sets) {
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

  auto sym = std::make_shared<LdlSymbolic>();
  sym->n = n;
  sym->key_col_start = col_start;
  sym->key_rows = rows;
  sym->key_sets = constraint_sets;
  // Fill-reducing ordering of the symmetric pattern.
  sym->perm.assign(un, 0);
  sym->inverse_perm.assign(un, 0);
  if (n > 0 && constraint_sets.empty()) {
    double control[AMD_CONTROL];
    double info[AMD_INFO];
    amd_defaults(control);
    const int status = amd_order(n, col_start.data(), rows.data(), sym->perm.data(), control, info);
    if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED) {
      throw ApiError("QuasiDefiniteLdl::Analyze: AMD ordering failed with status " +
                     std::to_string(status));
    }
  } else if (n > 0) {
    double control[CAMD_CONTROL];
    double info[CAMD_INFO];
    camd_defaults(control);
    const int status = camd_order(n, col_start.data(), rows.data(), sym->perm.data(), control, info,
                                  constraint_sets.data());
    if (status != CAMD_OK && status != CAMD_OK_BUT_JUMBLED) {
      throw ApiError("QuasiDefiniteLdl::Analyze: CAMD ordering failed with status " +
                     std::to_string(status));
    }
  }
  for (std::size_t k = 0; k < un; ++k)
    sym->inverse_perm[static_cast<std::size_t>(sym->perm[k])] = static_cast<int>(k);

  // Permuted upper triangle C = P A P' and the map from input entries.
  sym->c_start.assign(un + 1, 0);
  ForEachPermutedEntry(n, col_start, rows, sym->inverse_perm, [&](int, int pi, int pj) {
    ++sym->c_start[static_cast<std::size_t>(std::max(pi, pj)) + 1];
  });
  for (std::size_t k = 0; k < un; ++k) sym->c_start[k + 1] += sym->c_start[k];
  std::vector<int> next(sym->c_start.begin(), sym->c_start.end() - 1);
  sym->c_rows.assign(nnz, 0);
  sym->entry_map.assign(nnz, 0);
  ForEachPermutedEntry(n, col_start, rows, sym->inverse_perm, [&](int p, int pi, int pj) {
    const int q = next[static_cast<std::size_t>(std::max(pi, pj))]++;
    sym->c_rows[static_cast<std::size_t>(q)] = std::min(pi, pj);
    sym->entry_map[static_cast<std::size_t>(p)] = q;
  });

  // Elimination tree and column counts of L (SuiteSparse LDL, no permutation
  // since C is already permuted).
  std::vector<int> parent(un, -1), count(un, 0), flag(un, 0), pattern(un, 0);
  sym->l_start.assign(un + 1, 0);
  if (n > 0) {
    ldl_symbolic(n, sym->c_start.data(), sym->c_rows.data(), sym->l_start.data(), parent.data(),
                 count.data(), flag.data(), nullptr, nullptr);
  }
  const auto lnz = static_cast<std::size_t>(sym->l_start.back());
  sym->l_rows.assign(lnz, 0);

  // The pattern of each row of L, in the order the up-looking factorization
  // visits it (the etree paths from the nonzeros of column k of C, each
  // reversed), and where each entry lands in its column of L. Factor() then
  // only does arithmetic, in exactly the order the traversal would give.
  sym->row_start.assign(un + 1, 0);
  sym->row_columns.assign(lnz, 0);
  sym->row_positions.assign(lnz, 0);
  std::fill(count.begin(), count.end(), 0);
  std::size_t next_entry = 0;
  for (int k = 0; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    int top = n;
    flag[uk] = k;
    for (int p = sym->c_start[uk]; p < sym->c_start[uk + 1]; ++p) {
      int i = sym->c_rows[static_cast<std::size_t>(p)];
      int length = 0;
      while (flag[static_cast<std::size_t>(i)] != k) {
        pattern[static_cast<std::size_t>(length++)] = i;
        flag[static_cast<std::size_t>(i)] = k;
        i = parent[static_cast<std::size_t>(i)];
      }
      while (length > 0)
        pattern[static_cast<std::size_t>(--top)] = pattern[static_cast<std::size_t>(--length)];
    }
    for (int t = top; t < n; ++t) {
      const int i = pattern[static_cast<std::size_t>(t)];
      const auto ui = static_cast<std::size_t>(i);
      const int position = sym->l_start[ui] + count[ui]++;
      sym->row_columns[next_entry] = i;
      sym->row_positions[next_entry] = position;
      sym->l_rows[static_cast<std::size_t>(position)] = k;
      ++next_entry;
    }
    sym->row_start[uk + 1] = static_cast<int>(next_entry);
  }
  if (next_entry != lnz) {
    throw ApiError("QuasiDefiniteLdl::Analyze: the row patterns do not match the column counts");
  }
  // Each row's columns in increasing order, for the forward solve's gather
  // form (the same subtractions in the same order as the column form), and
  // where the factorization's t-th entry goes in it.
  sym->row_sorted_columns.assign(lnz, 0);
  sym->row_slot.assign(lnz, 0);
  std::vector<std::pair<int, int>> row;  // (column, visiting index)
  for (std::size_t k = 0; k < un; ++k) {
    row.clear();
    for (int t = sym->row_start[k]; t < sym->row_start[k + 1]; ++t)
      row.emplace_back(sym->row_columns[static_cast<std::size_t>(t)], t);
    std::sort(row.begin(), row.end());
    for (std::size_t r = 0; r < row.size(); ++r) {
      const auto slot = static_cast<std::size_t>(sym->row_start[k]) + r;
      sym->row_sorted_columns[slot] = row[r].first;
      sym->row_slot[static_cast<std::size_t>(row[r].second)] = static_cast<int>(slot);
    }
  }
  return sym;
}

std::uint64_t HashPattern(int n, const std::vector<int>& col_start, const std::vector<int>& rows,
                          const std::vector<int>& constraint_sets) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the three arrays
  auto mix = [&h](int v) { h = (h ^ static_cast<std::uint32_t>(v)) * 1099511628211ull; };
  mix(n);
  for (const int v : col_start) mix(v);
  for (const int v : rows) mix(v);
  mix(-1);
  for (const int v : constraint_sets) mix(v);
  return h;
}

// The symbolic analyses this thread computed most recently, the most
// recently used last. Bounded by kCacheEntries and kCacheBytes.
struct SymbolicCache {
  struct Entry {
    std::uint64_t hash;
    std::shared_ptr<const LdlSymbolic> symbolic;
  };
  std::vector<Entry> entries;
  std::size_t bytes = 0;
  std::uint64_t hits = 0;
};

constexpr std::size_t kCacheEntries = 64;
constexpr std::size_t kCacheBytes = std::size_t{128} << 20;

SymbolicCache& ThreadCache() {
  thread_local SymbolicCache cache;
  return cache;
}

}  // namespace

std::size_t LdlSymbolic::bytes() const {
  const std::size_t ints = key_col_start.size() + key_rows.size() + key_sets.size() + perm.size() +
                           inverse_perm.size() + c_start.size() + c_rows.size() + entry_map.size() +
                           l_start.size() + l_rows.size() + row_start.size() + row_columns.size() +
                           row_positions.size() + row_sorted_columns.size() + row_slot.size();
  return ints * sizeof(int);
}

std::uint64_t QuasiDefiniteLdl::thread_cache_hits() { return ThreadCache().hits; }

void QuasiDefiniteLdl::Analyze(int n, const std::vector<int>& col_start,
                               const std::vector<int>& rows,
                               const std::vector<int>& constraint_sets) {
  if (n < 0 || col_start.size() != static_cast<std::size_t>(n) + 1 || col_start[0] != 0 ||
      rows.size() != static_cast<std::size_t>(col_start.back())) {
    throw ApiError("QuasiDefiniteLdl::Analyze: inconsistent compressed column arrays");
  }
  if (!constraint_sets.empty() && constraint_sets.size() != static_cast<std::size_t>(n)) {
    throw ApiError("QuasiDefiniteLdl::Analyze: constraint_sets must be empty or have n entries");
  }
  SymbolicCache& cache = ThreadCache();
  const std::uint64_t hash = HashPattern(n, col_start, rows, constraint_sets);
  symbolic_.reset();
  for (std::size_t e = 0; e < cache.entries.size(); ++e) {
    const LdlSymbolic& s = *cache.entries[e].symbolic;
    if (cache.entries[e].hash == hash && s.n == n && s.key_col_start == col_start &&
        s.key_rows == rows && s.key_sets == constraint_sets) {
      symbolic_ = cache.entries[e].symbolic;
      std::rotate(cache.entries.begin() + static_cast<std::ptrdiff_t>(e),
                  cache.entries.begin() + static_cast<std::ptrdiff_t>(e) + 1, cache.entries.end());
      ++cache.hits;
      break;
    }
  }
  if (!symbolic_) {
    symbolic_ = ComputeSymbolic(n, col_start, rows, constraint_sets);
    cache.entries.push_back({hash, symbolic_});
    cache.bytes += symbolic_->bytes();
    while (cache.entries.size() > 1 &&
           (cache.entries.size() > kCacheEntries || cache.bytes > kCacheBytes)) {
      cache.bytes -= cache.entries.front().symbolic->bytes();
      cache.entries.erase(cache.entries.begin());
    }
  }
  const auto un = static_cast<std::size_t>(n);
  n_ = n;
  values_.assign(rows.size(), 0.0);
  l_values_.assign(symbolic_->l_rows.size(), 0.0);
  row_values_.assign(symbolic_->l_rows.size(), 0.0);
  d_.assign(un, 0.0);
  work_.assign(un, 0.0);
  solve_work_.assign(2 * un, 0.0);
}

int QuasiDefiniteLdl::Factor(const std::vector<signed char>& sign, double epsilon, double delta) {
  // Up-looking factorization: row k of L is a sparse triangular solve with
  // the rows above it, over the row pattern computed by Analyze(). The
  // entries of column i of L above row k are those before row k's entry.
  const LdlSymbolic& sym = *symbolic_;
  int regularized = 0;
  for (int k = 0; k < n_; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    work_[uk] = 0.0;
    for (int p = sym.c_start[uk]; p < sym.c_start[uk + 1]; ++p) {
      work_[static_cast<std::size_t>(sym.c_rows[static_cast<std::size_t>(p)])] +=
          values_[static_cast<std::size_t>(p)];
    }
    double d = work_[uk];
    work_[uk] = 0.0;
    for (int t = sym.row_start[uk]; t < sym.row_start[uk + 1]; ++t) {
      const auto ui = static_cast<std::size_t>(sym.row_columns[static_cast<std::size_t>(t)]);
      const int end = sym.row_positions[static_cast<std::size_t>(t)];
      const double yi = work_[ui];
      work_[ui] = 0.0;
      for (int p = sym.l_start[ui]; p < end; ++p) {
        work_[static_cast<std::size_t>(sym.l_rows[static_cast<std::size_t>(p)])] -=
            l_values_[static_cast<std::size_t>(p)] * yi;
      }
      const double lki = yi / d_[ui];
      d -= lki * yi;
      l_values_[static_cast<std::size_t>(end)] = lki;
      row_values_[static_cast<std::size_t>(sym.row_slot[static_cast<std::size_t>(t)])] = lki;
    }
    const double s = static_cast<double>(sign[static_cast<std::size_t>(sym.perm[uk])]);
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
  double* columns[1] = {b.data()};
  SolveColumns<1>(columns);
}

void QuasiDefiniteLdl::SolvePair(Eigen::Ref<Eigen::VectorXd> b1, Eigen::Ref<Eigen::VectorXd> b2) {
  double* columns[2] = {b1.data(), b2.data()};
  SolveColumns<2>(columns);
}

template <std::size_t kColumns>
void QuasiDefiniteLdl::SolveColumns(double* const* b) {
  // The columns interleaved in solve_work_ (entry k of column c at
  // kColumns k + c), each updated by the same operations in the same order
  // as it would be alone, so that a pass over L serves them all.
  const LdlSymbolic& sym = *symbolic_;
  const auto un = static_cast<std::size_t>(n_);
  double* w = solve_work_.data();
  for (std::size_t k = 0; k < un; ++k) {
    const auto pk = static_cast<std::size_t>(sym.perm[k]);
    for (std::size_t c = 0; c < kColumns; ++c) w[kColumns * k + c] = b[c][pk];
  }
  // Forward: row k of L y = b in gather form, columns in increasing order.
  for (std::size_t k = 0; k < un; ++k) {
    double x[kColumns];
    for (std::size_t c = 0; c < kColumns; ++c) x[c] = w[kColumns * k + c];
    for (int t = sym.row_start[k]; t < sym.row_start[k + 1]; ++t) {
      const double l = row_values_[static_cast<std::size_t>(t)];
      const std::size_t r =
          kColumns * static_cast<std::size_t>(sym.row_sorted_columns[static_cast<std::size_t>(t)]);
      for (std::size_t c = 0; c < kColumns; ++c) x[c] -= l * w[r + c];
    }
    for (std::size_t c = 0; c < kColumns; ++c) w[kColumns * k + c] = x[c];
  }
  for (std::size_t j = 0; j < un; ++j) {
    for (std::size_t c = 0; c < kColumns; ++c) w[kColumns * j + c] /= d_[j];
  }
  // Backward: L' x = y over the columns of L, last to first.
  for (std::size_t j = un; j-- > 0;) {
    double x[kColumns];
    for (std::size_t c = 0; c < kColumns; ++c) x[c] = w[kColumns * j + c];
    for (int p = sym.l_start[j]; p < sym.l_start[j + 1]; ++p) {
      const double l = l_values_[static_cast<std::size_t>(p)];
      const std::size_t r =
          kColumns * static_cast<std::size_t>(sym.l_rows[static_cast<std::size_t>(p)]);
      for (std::size_t c = 0; c < kColumns; ++c) x[c] -= l * w[r + c];
    }
    for (std::size_t c = 0; c < kColumns; ++c) w[kColumns * j + c] = x[c];
  }
  for (std::size_t k = 0; k < un; ++k) {
    const auto pk = static_cast<std::size_t>(sym.perm[k]);
    for (std::size_t c = 0; c < kColumns; ++c) b[c][pk] = w[kColumns * k + c];
  }
}

}  // namespace corridor::socp
