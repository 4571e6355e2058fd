#pragma once
// The interior-point KKT system
//
//   [ Q  A'  G'   ] [dx]   [rx]
//   [ A  0   0    ] [dy] = [ry]
//   [ G  0  -W'W  ] [dz]   [rz]
//
// (Q the objective's quadratic diagonal, or 0) assembled once as a sparse
// quasi-definite matrix (with static
// regularization +delta on the x block and -delta on the y and z blocks),
// ordered and analyzed once, refactored numerically for each new NT scaling,
// and solved with iterative refinement against the unregularized matrix.
//
// Orthant rows contribute a diagonal. A second-order cone of dimension q <=
// dense_cone_max_dimension contributes its dense q x q block -W^2. A larger
// cone uses the sparse expansion W^2 = eta^2 (D + u u' - v v') (D diagonal
// with entries of order one) with two extra rows [eta u' 1] and [eta v' -1],
// so that it costs O(q) nonzeros; eliminating the extra rows gives back -W^2
// exactly. The extra rows are ordered after all x, y, z rows (u rows before v
// rows), which fixes the signs of their pivots (+ for u, - for v) and avoids
// element growth when the scaling becomes ill-conditioned near the cone
// boundary; the x, y, z block itself is quasi-definite and any fill-reducing
// order is safe for it.

#include <Eigen/Core>

#include <array>
#include <vector>

#include "core/solver/cones.h"
#include "core/solver/ldl.h"
#include "core/solver/socp.h"

namespace corridor::socp {

class KktSolver {
 public:
  // Builds and analyzes the pattern for A (p x n) and G (m x n, m =
  // cones.dimension()), both compressed. Keeps references to A, G and cones,
  // which must outlive this object and keep their patterns.
  // `quadratic`, when not null, is the diagonal Q of the x block (n entries,
  // kept by reference like A and G): the matrix's x block is then Q + delta.
  KktSolver(const SparseMatrix& A, const SparseMatrix& G, const ConeSet& cones,
            int dense_cone_max_dimension, double static_regularization, double cone_regularization,
            const Eigen::VectorXd* quadratic = nullptr);

  // Copies the current values of A and G into the factorization matrix.
  void UpdateMatrices();
  // Writes the cone blocks for `scaling` (which it keeps a pointer to for the
  // refinement residuals) and refactors. Returns false on a non-finite pivot.
  bool Factor(const NtScaling& scaling, double epsilon, double delta);
  int last_regularized_pivots() const { return last_regularized_; }

  // Solves K [x; y; z] = rhs (both of size n + p + m) with at most
  // `refinement_steps` refinement steps, stopping at residual <= tolerance *
  // (1 + ||rhs||_inf) or when a step reduces the residual by less than a
  // factor of 5 (a step that does not reduce it is undone). Returns the final
  // residual infinity norm.
  double Solve(const Eigen::Ref<const Eigen::VectorXd>& rhs, Eigen::Ref<Eigen::VectorXd> solution,
               int refinement_steps, double tolerance);

  // Solve() for two right-hand sides at once, the triangular solves of both
  // sharing one pass over the factor while both refine. Each solution is
  // bit-identical to Solve() on its right-hand side alone. Returns the two
  // final residual infinity norms.
  std::array<double, 2> SolvePair(const Eigen::Ref<const Eigen::VectorXd>& rhs1,
                                  Eigen::Ref<Eigen::VectorXd> solution1,
                                  const Eigen::Ref<const Eigen::VectorXd>& rhs2,
                                  Eigen::Ref<Eigen::VectorXd> solution2, int refinement_steps,
                                  double tolerance);

  // out = K v for the unregularized reduced matrix (sizes n + p + m).
  void Multiply(const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) const;
  // Multiply() of two vectors in one pass over A and G, each product
  // bit-identical to Multiply() alone.
  void MultiplyPair(const Eigen::Ref<const Eigen::VectorXd>& v1,
                    const Eigen::Ref<const Eigen::VectorXd>& v2, Eigen::Ref<Eigen::VectorXd> out1,
                    Eigen::Ref<Eigen::VectorXd> out2) const;

  int reduced_size() const { return n_ + p_ + m_; }
  int expanded_size() const { return ldl_.size(); }
  long long factor_nonzeros() const { return ldl_.factor_nonzeros(); }

 private:
  // The products of Multiply() for kColumns vectors v[c] into out[c].
  template <std::size_t kColumns>
  void MultiplyColumns(const double* const* v, double* const* out) const;

  const SparseMatrix& A_;
  const SparseMatrix& G_;
  const ConeSet& cones_;
  const Eigen::VectorXd* quadratic_ = nullptr;
  const NtScaling* scaling_ = nullptr;
  int n_, p_, m_;
  int dense_max_;
  double static_reg_;
  double cone_reg_;
  QuasiDefiniteLdl ldl_;
  std::vector<signed char> sign_;
  // Positions in ldl_.values() of: A entries (A's storage order), G entries,
  // the x and y diagonals, and the cone entries in the order written by
  // Factor().
  std::vector<int> a_pos_, g_pos_, x_diag_pos_, y_diag_pos_, cone_pos_;
  // Indices (in the expanded system) of the two extra rows of each expanded cone.
  std::vector<int> expanded_cone_, extra_u_;
  // Workspaces.
  // Workspaces of the two columns of SolvePair (Solve uses the first).
  Eigen::VectorXd work_, residual_, best_;
  Eigen::VectorXd work2_, residual2_, best2_;
  Eigen::VectorXd wz_;
  int last_regularized_ = 0;
};

}  // namespace corridor::socp
