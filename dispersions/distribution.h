#pragma once
// Distributions of dispersed parameters, as small immutable value types.
//
// Every distribution maps uniforms in (0, 1) to values through its inverse
// CDF (or, for the multivariate normal, through standard normal quantiles and
// a Cholesky factor), so pseudo-random, Latin hypercube and Sobol samplers all
// drive the same code. Constructors validate their parameters and throw
// ApiError on misuse; parsing from YAML (which reports InputError with file,
// line and field) lives in dispersion_set.h.

#include <Eigen/Dense>

#include <string>
#include <variant>
#include <vector>

namespace corridor::dispersions {

// Always the same value; uses no randomness.
struct FixedDistribution {
  double value = 0.0;
};

// Uniform on [min, max] with min < max.
struct UniformDistribution {
  double min = 0.0;
  double max = 1.0;
};

// Normal with mean and standard deviation sd > 0.
struct NormalDistribution {
  double mean = 0.0;
  double sd = 1.0;
};

// Normal(mean, sd) conditioned on [min, max], min < max, sampled exactly by
// its inverse CDF. The interval must carry a representable probability under
// the parent normal (the constructor of ScalarDistribution checks it).
struct TruncatedNormalDistribution {
  double mean = 0.0;
  double sd = 1.0;
  double min = -1.0;
  double max = 1.0;
};

// One of the scalar distributions above.
class ScalarDistribution {
 public:
  using Variant = std::variant<FixedDistribution, UniformDistribution, NormalDistribution,
                               TruncatedNormalDistribution>;

  // Fixed at 0.
  ScalarDistribution() = default;
  // Throws ApiError when the parameters are not finite or out of range
  // (min >= max, sd <= 0, a truncation interval of no probability).
  ScalarDistribution(Variant v);  // NOLINT(google-explicit-constructor): a value conversion

  static ScalarDistribution Fixed(double value);
  static ScalarDistribution Uniform(double min, double max);
  static ScalarDistribution Normal(double mean, double sd);
  static ScalarDistribution TruncatedNormal(double mean, double sd, double min, double max);

  const Variant& parameters() const { return v_; }
  // "fixed", "uniform", "normal" or "truncated_normal" (the YAML names).
  std::string KindName() const;
  // True unless the distribution is fixed; only random ones consume a uniform.
  bool IsRandom() const;

  // The value whose CDF is u, for u in (0, 1); throws ApiError otherwise.
  // Monotone non-decreasing in u. A fixed distribution ignores u (but still
  // checks it).
  double Quantile(double u) const;
  double Mean() const;
  double Variance() const;
  // The smallest and largest values Quantile can return for the uniforms
  // samplers produce (kMinOpenUnit .. kMaxOpenUnit); for bounded
  // distributions these are within rounding of the bounds.
  double LowestValue() const;
  double HighestValue() const;

 private:
  Variant v_ = FixedDistribution{};
};

// A multivariate normal N(mean, covariance) of dimension n >= 1. The
// covariance must be symmetric positive semi-definite; a factor F with
// F F^T = covariance is computed once (Cholesky, or a pivoted LDL^T when the
// matrix is singular) and values are mean + F z with z_i the standard normal
// quantiles of the given uniforms.
class MultivariateNormal {
 public:
  // Throws ApiError on mismatched sizes, non-finite entries, an asymmetric
  // matrix or one that is not positive semi-definite (the message names the
  // most negative eigenvalue). Symmetry and definiteness are judged with a
  // relative tolerance of 1e-10 of the largest diagonal entry.
  MultivariateNormal(Eigen::VectorXd mean, Eigen::MatrixXd covariance);
  // From standard deviations (>= 0) and a correlation matrix (symmetric, unit
  // diagonal, entries in [-1, 1], positive semi-definite).
  static MultivariateNormal FromCorrelation(const Eigen::VectorXd& mean, const Eigen::VectorXd& sd,
                                            const Eigen::MatrixXd& correlation);

  int dimension() const { return static_cast<int>(mean_.size()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  // The factor F (lower triangular when the plain Cholesky succeeded).
  const Eigen::MatrixXd& factor() const { return factor_; }

  // mean + F z, z_i = StandardNormalQuantile(u[i]); u must have dimension()
  // entries in (0, 1) (ApiError otherwise).
  Eigen::VectorXd FromUniforms(const std::vector<double>& u) const;
  // mean + F z for given standard normals z.
  Eigen::VectorXd FromStandardNormals(const Eigen::VectorXd& z) const;

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd covariance_;
  Eigen::MatrixXd factor_;
};

}  // namespace corridor::dispersions
