#include "core/solver/kkt.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/error.h"

namespace corridor::socp {
namespace {

// Coefficients of the sparse expansion of one second-order cone block:
// Wbar^2 = 2 w w' - J = D + u u' - v v' with D = diag(d1, 1, ..., 1),
// u = (u0, u1 w1), v = (0, v1 w1): matching entries gives d1 + u0^2 = a
// (a = 2 w0^2 - 1 >= 1), u0 u1 = 2 w0 and u1^2 - v1^2 = 2. The choice
// d1 = 1/2 keeps every diagonal pivot of D of order one.
struct Expansion {
  double d1, u0, u1, v1;
};

Expansion ExpandCone(double w0) {
  const double a = 2.0 * w0 * w0 - 1.0;
  Expansion e{};
  e.d1 = 0.5;
  e.u0 = std::sqrt(a - e.d1);
  e.u1 = 2.0 * w0 / e.u0;
  e.v1 = std::sqrt(2.0 * (1.0 + e.d1)) / e.u0;
  return e;
}

}  // namespace

KktSolver::KktSolver(const SparseMatrix& A, const SparseMatrix& G, const ConeSet& cones,
                     int dense_cone_max_dimension, double static_regularization,
                     double cone_regularization, const Eigen::VectorXd* quadratic)
    : A_(A),
      G_(G),
      cones_(cones),
      quadratic_(quadratic),
      n_(static_cast<int>(A.cols())),
      p_(static_cast<int>(A.rows())),
      m_(static_cast<int>(G.rows())),
      dense_max_(dense_cone_max_dimension),
      static_reg_(static_regularization),
      cone_reg_(cone_regularization) {
  if (!A.isCompressed() || !G.isCompressed())
    throw ApiError("KktSolver: A and G must be compressed");
  if (G.cols() != A.cols() || m_ != cones.dimension()) {
    throw ApiError("KktSolver: inconsistent dimensions of A, G and the cones");
  }
  for (int k = 0; k < cones.num_soc(); ++k) {
    if (cones.soc_dim(k) > dense_max_) expanded_cone_.push_back(k);
  }
  const int num_extra = 2 * static_cast<int>(expanded_cone_.size());
  const int total = n_ + p_ + m_ + num_extra;
  const auto utotal = static_cast<std::size_t>(total);

  // Row-wise views of A and G: for each row, the (column, storage index) pairs.
  auto transpose = [](const SparseMatrix& M, std::vector<int>& start, std::vector<int>& col,
                      std::vector<int>& index) {
    const auto rows = static_cast<std::size_t>(M.rows());
    start.assign(rows + 1, 0);
    const int* outer = M.outerIndexPtr();
    const int* inner = M.innerIndexPtr();
    const auto nnz = static_cast<std::size_t>(M.nonZeros());
    for (std::size_t p = 0; p < nnz; ++p) ++start[static_cast<std::size_t>(inner[p]) + 1];
    for (std::size_t i = 0; i < rows; ++i) start[i + 1] += start[i];
    std::vector<int> next(start.begin(), start.end() - 1);
    col.assign(nnz, 0);
    index.assign(nnz, 0);
    for (int j = 0; j < static_cast<int>(M.cols()); ++j) {
      for (int p = outer[j]; p < outer[j + 1]; ++p) {
        const int q = next[static_cast<std::size_t>(inner[p])]++;
        col[static_cast<std::size_t>(q)] = j;
        index[static_cast<std::size_t>(q)] = p;
      }
    }
  };
  std::vector<int> at_start, at_col, at_index, gt_start, gt_col, gt_index;
  transpose(A, at_start, at_col, at_index);
  transpose(G, gt_start, gt_col, gt_index);

  std::vector<int> col_start(utotal + 1, 0);
  std::vector<int> rows;
  rows.reserve(static_cast<std::size_t>(A.nonZeros() + G.nonZeros()) + 4 * utotal);
  a_pos_.assign(static_cast<std::size_t>(A.nonZeros()), 0);
  g_pos_.assign(static_cast<std::size_t>(G.nonZeros()), 0);
  x_diag_pos_.clear();
  y_diag_pos_.clear();
  cone_pos_.clear();
  sign_.assign(utotal, -1);
  auto add = [&rows](int row) {
    rows.push_back(row);
    return static_cast<int>(rows.size()) - 1;
  };
  int column = 0;
  auto close_column = [&]() {
    col_start[static_cast<std::size_t>(++column)] = static_cast<int>(rows.size());
  };
  for (int j = 0; j < n_; ++j) {
    x_diag_pos_.push_back(add(j));
    sign_[static_cast<std::size_t>(j)] = 1;
    close_column();
  }
  for (int i = 0; i < p_; ++i) {
    for (int q = at_start[static_cast<std::size_t>(i)];
         q < at_start[static_cast<std::size_t>(i) + 1]; ++q) {
      a_pos_[static_cast<std::size_t>(at_index[static_cast<std::size_t>(q)])] =
          add(at_col[static_cast<std::size_t>(q)]);
    }
    y_diag_pos_.push_back(add(n_ + i));
    close_column();
  }
  const int z0 = n_ + p_;
  // Cone column owning z row i: which cone and where it starts.
  std::vector<int> cone_of_row(static_cast<std::size_t>(m_), -1);
  for (int k = 0; k < cones.num_soc(); ++k) {
    for (int r = 0; r < cones.soc_dim(k); ++r) {
      cone_of_row[static_cast<std::size_t>(cones.soc_offset(k) + r)] = k;
    }
  }
  for (int i = 0; i < m_; ++i) {
    for (int q = gt_start[static_cast<std::size_t>(i)];
         q < gt_start[static_cast<std::size_t>(i) + 1]; ++q) {
      g_pos_[static_cast<std::size_t>(gt_index[static_cast<std::size_t>(q)])] =
          add(gt_col[static_cast<std::size_t>(q)]);
    }
    const int k = cone_of_row[static_cast<std::size_t>(i)];
    if (k >= 0 && cones.soc_dim(k) <= dense_max_) {
      for (int r = cones.soc_offset(k); r <= i; ++r) cone_pos_.push_back(add(z0 + r));
    } else {
      cone_pos_.push_back(add(z0 + i));
    }
    close_column();
  }
  // Extra columns of the expanded cones: u column (sign +1), then v column (-1).
  int extra = z0 + m_;
  for (const int k : expanded_cone_) {
    const int o = cones.soc_offset(k);
    const int q = cones.soc_dim(k);
    extra_u_.push_back(extra);
    for (int r = 0; r < q; ++r) cone_pos_.push_back(add(z0 + o + r));
    cone_pos_.push_back(add(extra));
    sign_[static_cast<std::size_t>(extra)] = 1;
    close_column();
    ++extra;
    for (int r = 1; r < q; ++r) cone_pos_.push_back(add(z0 + o + r));
    cone_pos_.push_back(add(extra));
    sign_[static_cast<std::size_t>(extra)] = -1;
    close_column();
    ++extra;
  }
  // The extra rows are eliminated last, all u rows before all v rows (CAMD
  // constraint sets 1 and 2): then the x, y, z block is quasi-definite, the u
  // pivots are positive and the v pivots negative, and no pivot of order
  // 1/w0^2 meets an off-diagonal of order w0 (no element growth).
  std::vector<int> sets;
  if (!expanded_cone_.empty()) {
    sets.assign(utotal, 0);
    for (int e = z0 + m_; e < total; ++e) {
      sets[static_cast<std::size_t>(e)] = ((e - z0 - m_) % 2 == 0) ? 1 : 2;
    }
  }
  ldl_.Analyze(total, col_start, rows, sets);
  for (int& pos : a_pos_) pos = ldl_.value_index(pos);
  for (int& pos : g_pos_) pos = ldl_.value_index(pos);
  for (int& pos : x_diag_pos_) pos = ldl_.value_index(pos);
  for (int& pos : y_diag_pos_) pos = ldl_.value_index(pos);
  for (int& pos : cone_pos_) pos = ldl_.value_index(pos);
  work_.setZero(total);
  work2_.setZero(total);
  residual_.setZero(reduced_size());
  residual2_.setZero(reduced_size());
  best_.setZero(reduced_size());
  best2_.setZero(reduced_size());
  wz_.setZero(m_);
  UpdateMatrices();
}

void KktSolver::UpdateMatrices() {
  double* values = ldl_.values();
  const double* a = A_.valuePtr();
  for (std::size_t p = 0; p < a_pos_.size(); ++p) values[a_pos_[p]] = a[p];
  const double* g = G_.valuePtr();
  for (std::size_t p = 0; p < g_pos_.size(); ++p) values[g_pos_[p]] = g[p];
  for (std::size_t j = 0; j < x_diag_pos_.size(); ++j) {
    const double qj = quadratic_ ? (*quadratic_)(static_cast<Eigen::Index>(j)) : 0.0;
    values[x_diag_pos_[j]] = qj + static_reg_;
  }
  for (const int pos : y_diag_pos_) values[pos] = -static_reg_;
}

bool KktSolver::Factor(const NtScaling& scaling, double epsilon, double delta) {
  scaling_ = &scaling;
  double* values = ldl_.values();
  std::size_t next = 0;
  auto put = [&](double value) { values[cone_pos_[next++]] = value; };
  const int l = cones_.nonnegative();
  for (int i = 0; i < l; ++i) put(-scaling.w(i) * scaling.w(i) - cone_reg_);
  for (int k = 0; k < cones_.num_soc(); ++k) {
    const int o = cones_.soc_offset(k);
    const int q = cones_.soc_dim(k);
    const double* w = scaling.w.data() + o;
    const double eta2 = scaling.eta(k) * scaling.eta(k);
    if (q <= dense_max_) {
      // Column c holds rows 0..c of -eta^2 (2 w w' - J).
      for (int c = 0; c < q; ++c) {
        for (int r = 0; r < c; ++r) put(-eta2 * 2.0 * w[r] * w[c]);
        const double j = (c == 0) ? 1.0 : -1.0;
        put(-eta2 * (2.0 * w[c] * w[c] - j) - cone_reg_);
      }
    } else {
      const Expansion e = ExpandCone(w[0]);
      put(-eta2 * e.d1 - cone_reg_);
      for (int r = 1; r < q; ++r) put(-eta2 - cone_reg_);
    }
  }
  // Extra columns, in the order they were created.
  for (const int k : expanded_cone_) {
    const int o = cones_.soc_offset(k);
    const int q = cones_.soc_dim(k);
    const double* w = scaling.w.data() + o;
    const double eta = scaling.eta(k);
    const Expansion e = ExpandCone(w[0]);
    put(eta * e.u0);
    for (int r = 1; r < q; ++r) put(eta * e.u1 * w[r]);
    put(1.0);
    for (int r = 1; r < q; ++r) put(eta * e.v1 * w[r]);
    put(-1.0);
  }
  last_regularized_ = ldl_.Factor(sign_, epsilon, delta);
  return last_regularized_ >= 0;
}

void KktSolver::Multiply(const Eigen::Ref<const Eigen::VectorXd>& v,
                         Eigen::Ref<Eigen::VectorXd> out) const {
  const double* in[1] = {v.data()};
  double* result[1] = {out.data()};
  MultiplyColumns<1>(in, result);
}

void KktSolver::MultiplyPair(const Eigen::Ref<const Eigen::VectorXd>& v1,
                             const Eigen::Ref<const Eigen::VectorXd>& v2,
                             Eigen::Ref<Eigen::VectorXd> out1,
                             Eigen::Ref<Eigen::VectorXd> out2) const {
  const double* in[2] = {v1.data(), v2.data()};
  double* result[2] = {out1.data(), out2.data()};
  MultiplyColumns<2>(in, result);
}

template <std::size_t kColumns>
void KktSolver::MultiplyColumns(const double* const* v, double* const* out) const {
  // One pass over A and G for all columns; each column sees the operations
  // of the one-column product in the same order.
  for (std::size_t c = 0; c < kColumns; ++c) {
    for (int i = 0; i < p_ + m_; ++i) out[c][n_ + i] = 0.0;
  }
  const int* ao = A_.outerIndexPtr();
  const int* ai = A_.innerIndexPtr();
  const double* av = A_.valuePtr();
  const int* go = G_.outerIndexPtr();
  const int* gi = G_.innerIndexPtr();
  const double* gv = G_.valuePtr();
  for (int j = 0; j < n_; ++j) {
    double sum[kColumns] = {};
    double xj[kColumns];
    for (std::size_t c = 0; c < kColumns; ++c) xj[c] = v[c][j];
    for (int p = ao[j]; p < ao[j + 1]; ++p) {
      for (std::size_t c = 0; c < kColumns; ++c) {
        sum[c] += av[p] * v[c][n_ + ai[p]];
        out[c][n_ + ai[p]] += av[p] * xj[c];
      }
    }
    for (int p = go[j]; p < go[j + 1]; ++p) {
      for (std::size_t c = 0; c < kColumns; ++c) {
        sum[c] += gv[p] * v[c][n_ + p_ + gi[p]];
        out[c][n_ + p_ + gi[p]] += gv[p] * xj[c];
      }
    }
    for (std::size_t c = 0; c < kColumns; ++c)
      out[c][j] = quadratic_ ? sum[c] + (*quadratic_)(j)*xj[c] : sum[c];
  }
  // wz_ is a workspace; the product is logically const.
  auto& wz = const_cast<Eigen::VectorXd&>(wz_);
  for (std::size_t c = 0; c < kColumns; ++c) {
    const Eigen::Map<const Eigen::VectorXd> zmap(v[c] + n_ + p_, m_);
    cones_.ApplyWSquared(*scaling_, zmap, wz);
    double* oz = out[c] + n_ + p_;
    for (int i = 0; i < m_; ++i) oz[i] -= wz(i);
  }
}

double KktSolver::Solve(const Eigen::Ref<const Eigen::VectorXd>& rhs,
                        Eigen::Ref<Eigen::VectorXd> solution, int refinement_steps,
                        double tolerance) {
  const int nr = reduced_size();
  const double threshold = tolerance * (1.0 + rhs.lpNorm<Eigen::Infinity>());
  work_.head(nr) = rhs;
  work_.tail(work_.size() - nr).setZero();
  ldl_.Solve(work_);
  solution = work_.head(nr);
  Multiply(solution, residual_);
  residual_ = rhs - residual_;
  double error = residual_.lpNorm<Eigen::Infinity>();
  for (int step = 0; step < refinement_steps && error > threshold; ++step) {
    best_ = solution;
    const double best_error = error;
    work_.head(nr) = residual_;
    work_.tail(work_.size() - nr).setZero();
    ldl_.Solve(work_);
    solution += work_.head(nr);
    Multiply(solution, residual_);
    residual_ = rhs - residual_;
    error = residual_.lpNorm<Eigen::Infinity>();
    if (!(error < best_error)) {
      solution = best_;
      error = best_error;
      break;
    }
    // Stop when a step gains less than a factor of 5: more would not pay.
    if (5.0 * error > best_error) break;
  }
  return error;
}

std::array<double, 2> KktSolver::SolvePair(const Eigen::Ref<const Eigen::VectorXd>& rhs1,
                                           Eigen::Ref<Eigen::VectorXd> solution1,
                                           const Eigen::Ref<const Eigen::VectorXd>& rhs2,
                                           Eigen::Ref<Eigen::VectorXd> solution2,
                                           int refinement_steps, double tolerance) {
  // Solve()'s refinement, run for both columns side by side: while both
  // still refine, their triangular solves share one pass over the factor.
  const int nr = reduced_size();
  const Eigen::Ref<const Eigen::VectorXd>* rhs[2] = {&rhs1, &rhs2};
  Eigen::Ref<Eigen::VectorXd>* solution[2] = {&solution1, &solution2};
  Eigen::VectorXd* work[2] = {&work_, &work2_};
  Eigen::VectorXd* residual[2] = {&residual_, &residual2_};
  Eigen::VectorXd* best[2] = {&best_, &best2_};
  double threshold[2], error[2], best_error[2];
  bool refining[2] = {true, true};
  for (int c = 0; c < 2; ++c) {
    threshold[c] = tolerance * (1.0 + rhs[c]->lpNorm<Eigen::Infinity>());
    work[c]->head(nr) = *rhs[c];
    work[c]->tail(work[c]->size() - nr).setZero();
  }
  ldl_.SolvePair(work_, work2_);
  solution1 = work_.head(nr);
  solution2 = work2_.head(nr);
  MultiplyPair(solution1, solution2, residual_, residual2_);
  for (int c = 0; c < 2; ++c) {
    *residual[c] = *rhs[c] - *residual[c];
    error[c] = residual[c]->lpNorm<Eigen::Infinity>();
  }
  for (int step = 0; step < refinement_steps; ++step) {
    for (int c = 0; c < 2; ++c) refining[c] = refining[c] && error[c] > threshold[c];
    if (!refining[0] && !refining[1]) break;
    for (int c = 0; c < 2; ++c) {
      if (!refining[c]) continue;
      *best[c] = *solution[c];
      best_error[c] = error[c];
      work[c]->head(nr) = *residual[c];
      work[c]->tail(work[c]->size() - nr).setZero();
    }
    if (refining[0] && refining[1]) {
      ldl_.SolvePair(work_, work2_);
      solution1 += work_.head(nr);
      solution2 += work2_.head(nr);
      MultiplyPair(solution1, solution2, residual_, residual2_);
    } else {
      const int c = refining[0] ? 0 : 1;
      ldl_.Solve(*work[c]);
      *solution[c] += work[c]->head(nr);
      Multiply(*solution[c], *residual[c]);
    }
    for (int c = 0; c < 2; ++c) {
      if (!refining[c]) continue;
      *residual[c] = *rhs[c] - *residual[c];
      error[c] = residual[c]->lpNorm<Eigen::Infinity>();
      if (!(error[c] < best_error[c])) {
        *solution[c] = *best[c];
        error[c] = best_error[c];
        refining[c] = false;
      } else if (5.0 * error[c] > best_error[c]) {
        refining[c] = false;
      }
    }
  }
  return {error[0], error[1]};
}

}  // namespace corridor::socp
