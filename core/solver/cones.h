#pragma once
// Operations on the cone K = R^l_+ x Q^{q_1} x ... x Q^{q_m} used by the
// interior-point method: the identity element, interior tests, step lengths
// to the boundary, Nesterov-Todd scaling and the Jordan algebra products.
//
// All functions work on whole vectors laid out as in corridor::socp::Cones
// (orthant entries first, then each second-order cone) and never allocate.

#include <Eigen/Core>

#include <vector>

#include "core/solver/socp.h"

namespace corridor::socp {

// Nesterov-Todd scaling W of a pair (s, z) in int K x int K: the symmetric
// positive definite block-diagonal matrix with W z = W^{-1} s = lambda.
// For the orthant W = diag(w); for a second-order cone W = eta * Wbar with
// Wbar = [w0 w1'; w1 I + w1 w1'/(1 + w0)], w0^2 - ||w1||^2 = 1.
struct NtScaling {
  Eigen::VectorXd w;       // orthant: sqrt(s_i / z_i); cones: the vector wbar
  Eigen::VectorXd eta;     // one per second-order cone
  Eigen::VectorXd lambda;  // the scaled point W z
};

class ConeSet {
 public:
  // Throws corridor::ApiError if a dimension is negative (orthant) or < 1 (cone).
  explicit ConeSet(const Cones& cones);

  int dimension() const { return dimension_; }
  // Degree nu of the barrier: l + m.
  int degree() const { return nonnegative_ + static_cast<int>(soc_dim_.size()); }
  int nonnegative() const { return nonnegative_; }
  int num_soc() const { return static_cast<int>(soc_dim_.size()); }
  int soc_offset(int k) const { return soc_offset_[static_cast<std::size_t>(k)]; }
  int soc_dim(int k) const { return soc_dim_[static_cast<std::size_t>(k)]; }

  // Allocates the members of `scaling` for this cone.
  void Allocate(NtScaling& scaling) const;

  // v = e, the identity element (ones on the orthant, (1, 0, ..., 0) per cone).
  void SetIdentity(Eigen::Ref<Eigen::VectorXd> v) const;
  // The scaling of (e, e): W = I, lambda = e.
  void SetIdentityScaling(NtScaling& scaling) const;

  // The smallest alpha with v + alpha e in K (negative when v is interior).
  double MinIdentityShift(const Eigen::Ref<const Eigen::VectorXd>& v) const;

  // The largest alpha >= 0 (capped at alpha_cap) with x + alpha d in K; x
  // must be in the interior of K.
  double MaxStep(const Eigen::Ref<const Eigen::VectorXd>& x,
                 const Eigen::Ref<const Eigen::VectorXd>& d, double alpha_cap) const;

  // Computes the NT scaling of (s, z). Returns false if s or z is not in the
  // interior of K (the scaling is then unusable).
  bool ComputeScaling(const Eigen::Ref<const Eigen::VectorXd>& s,
                      const Eigen::Ref<const Eigen::VectorXd>& z, NtScaling& scaling) const;

  // out = W v, out = W^{-1} v, out = W^2 v. `out` must not alias `v`.
  void ApplyW(const NtScaling& scaling, const Eigen::Ref<const Eigen::VectorXd>& v,
              Eigen::Ref<Eigen::VectorXd> out) const;
  void ApplyWInverse(const NtScaling& scaling, const Eigen::Ref<const Eigen::VectorXd>& v,
                     Eigen::Ref<Eigen::VectorXd> out) const;
  void ApplyWSquared(const NtScaling& scaling, const Eigen::Ref<const Eigen::VectorXd>& v,
                     Eigen::Ref<Eigen::VectorXd> out) const;

  // Jordan product out = u o v (orthant: elementwise; cone: (u'v, u0 v1 + v0 u1)).
  void JordanProduct(const Eigen::Ref<const Eigen::VectorXd>& u,
                     const Eigen::Ref<const Eigen::VectorXd>& v,
                     Eigen::Ref<Eigen::VectorXd> out) const;
  // Solves lambda o out = v for out; lambda must be in the interior of K.
  void JordanDivide(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                    const Eigen::Ref<const Eigen::VectorXd>& v,
                    Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  int nonnegative_ = 0;
  int dimension_ = 0;
  std::vector<int> soc_offset_;
  std::vector<int> soc_dim_;
};

}  // namespace corridor::socp
