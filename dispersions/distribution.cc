#include "dispersions/distribution.h"

#include <boost/math/distributions/normal.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/common/error.h"
#include "dispersions/random_stream.h"

namespace corridor::dispersions {
namespace {

const boost::math::normal_distribution<double>& StandardNormal() {
  static const boost::math::normal_distribution<double> kNormal(0.0, 1.0);
  return kNormal;
}

double NormalCdf(double z) { return boost::math::cdf(StandardNormal(), z); }
double NormalUpperTail(double z) {
  return boost::math::cdf(boost::math::complement(StandardNormal(), z));
}
double NormalDensity(double z) { return boost::math::pdf(StandardNormal(), z); }
// The z whose upper-tail probability is q, for q in (0, 1).
double NormalUpperTailQuantile(double q) {
  return boost::math::quantile(boost::math::complement(StandardNormal(), q));
}

void CheckUnit(double u) {
  if (!(u > 0.0 && u < 1.0)) {
    throw ApiError(fmt::format("distribution quantile: u must lie in (0, 1), got {}", u));
  }
}

void CheckFinite(double value, const char* what) {
  if (!std::isfinite(value)) {
    throw ApiError(fmt::format("distribution parameter {} must be finite, got {}", what, value));
  }
}

// Probability that a standard normal lies in [a, b], computed from whichever
// tail keeps full relative accuracy.
double StandardNormalMass(double a, double b) {
  if (a >= 0.0) return NormalUpperTail(a) - NormalUpperTail(b);
  if (b <= 0.0) return NormalCdf(b) - NormalCdf(a);
  return 1.0 - NormalCdf(a) - NormalUpperTail(b);
}

// Smallest interval probability accepted for a truncated normal: below this
// the tail probabilities approach the subnormal range and their quantiles
// lose accuracy.
constexpr double kMinTruncatedMass = 1e-280;

double TruncatedStandardQuantile(double a, double b, double u) {
  // Target CDF value measured from below (lower form) or above (upper form);
  // the smaller of the two is the accurate one.
  const double lower_a = NormalCdf(a);
  const double lower_b = NormalCdf(b);
  const double p = lower_a + u * (lower_b - lower_a);
  double z = 0.0;
  if (p <= 0.5) {
    z = boost::math::quantile(StandardNormal(), std::max(p, std::numeric_limits<double>::min()));
  } else {
    const double upper_a = NormalUpperTail(a);
    const double upper_b = NormalUpperTail(b);
    const double q = upper_b + (1.0 - u) * (upper_a - upper_b);
    z = NormalUpperTailQuantile(std::max(q, std::numeric_limits<double>::min()));
  }
  return std::clamp(z, a, b);
}

struct Validator {
  void operator()(const FixedDistribution& d) const { CheckFinite(d.value, "value"); }
  void operator()(const UniformDistribution& d) const {
    CheckFinite(d.min, "min");
    CheckFinite(d.max, "max");
    if (!(d.min < d.max)) {
      throw ApiError(
          fmt::format("uniform distribution needs min < max, got [{}, {}]", d.min, d.max));
    }
  }
  void operator()(const NormalDistribution& d) const {
    CheckFinite(d.mean, "mean");
    CheckFinite(d.sd, "sd");
    if (!(d.sd > 0.0))
      throw ApiError(fmt::format("normal distribution needs sd > 0, got {}", d.sd));
  }
  void operator()(const TruncatedNormalDistribution& d) const {
    CheckFinite(d.mean, "mean");
    CheckFinite(d.sd, "sd");
    CheckFinite(d.min, "min");
    CheckFinite(d.max, "max");
    if (!(d.sd > 0.0)) {
      throw ApiError(fmt::format("truncated normal distribution needs sd > 0, got {}", d.sd));
    }
    if (!(d.min < d.max)) {
      throw ApiError(
          fmt::format("truncated normal distribution needs min < max, got [{}, {}]", d.min, d.max));
    }
    const double mass = StandardNormalMass((d.min - d.mean) / d.sd, (d.max - d.mean) / d.sd);
    if (!(mass > kMinTruncatedMass)) {
      throw ApiError(fmt::format(
          "truncated normal distribution: [{}, {}] lies too far in the tail of N({}, {}^2) "
          "(probability {:g})",
          d.min, d.max, d.mean, d.sd, mass));
    }
  }
};

}  // namespace

ScalarDistribution::ScalarDistribution(Variant v) : v_(std::move(v)) {
  std::visit(Validator{}, v_);
}

ScalarDistribution ScalarDistribution::Fixed(double value) {
  return ScalarDistribution(FixedDistribution{value});
}
ScalarDistribution ScalarDistribution::Uniform(double min, double max) {
  return ScalarDistribution(UniformDistribution{min, max});
}
ScalarDistribution ScalarDistribution::Normal(double mean, double sd) {
  return ScalarDistribution(NormalDistribution{mean, sd});
}
ScalarDistribution ScalarDistribution::TruncatedNormal(double mean, double sd, double min,
                                                       double max) {
  return ScalarDistribution(TruncatedNormalDistribution{mean, sd, min, max});
}

std::string ScalarDistribution::KindName() const {
  switch (v_.index()) {
    case 0:
      return "fixed";
    case 1:
      return "uniform";
    case 2:
      return "normal";
    default:
      return "truncated_normal";
  }
}

bool ScalarDistribution::IsRandom() const { return !std::holds_alternative<FixedDistribution>(v_); }

double ScalarDistribution::Quantile(double u) const {
  CheckUnit(u);
  if (const auto* f = std::get_if<FixedDistribution>(&v_)) return f->value;
  if (const auto* uni = std::get_if<UniformDistribution>(&v_)) {
    return std::clamp(uni->min + u * (uni->max - uni->min), uni->min, uni->max);
  }
  if (const auto* n = std::get_if<NormalDistribution>(&v_)) {
    return n->mean + n->sd * StandardNormalQuantile(u);
  }
  const auto& t = std::get<TruncatedNormalDistribution>(v_);
  const double z = TruncatedStandardQuantile((t.min - t.mean) / t.sd, (t.max - t.mean) / t.sd, u);
  return std::clamp(t.mean + t.sd * z, t.min, t.max);
}

double ScalarDistribution::Mean() const {
  if (const auto* f = std::get_if<FixedDistribution>(&v_)) return f->value;
  if (const auto* uni = std::get_if<UniformDistribution>(&v_)) return 0.5 * (uni->min + uni->max);
  if (const auto* n = std::get_if<NormalDistribution>(&v_)) return n->mean;
  const auto& t = std::get<TruncatedNormalDistribution>(v_);
  const double a = (t.min - t.mean) / t.sd;
  const double b = (t.max - t.mean) / t.sd;
  return t.mean + t.sd * (NormalDensity(a) - NormalDensity(b)) / StandardNormalMass(a, b);
}

double ScalarDistribution::Variance() const {
  if (std::holds_alternative<FixedDistribution>(v_)) return 0.0;
  if (const auto* uni = std::get_if<UniformDistribution>(&v_)) {
    const double width = uni->max - uni->min;
    return width * width / 12.0;
  }
  if (const auto* n = std::get_if<NormalDistribution>(&v_)) return n->sd * n->sd;
  const auto& t = std::get<TruncatedNormalDistribution>(v_);
  const double a = (t.min - t.mean) / t.sd;
  const double b = (t.max - t.mean) / t.sd;
  const double mass = StandardNormalMass(a, b);
  const double shift = (NormalDensity(a) - NormalDensity(b)) / mass;
  const double spread = (a * NormalDensity(a) - b * NormalDensity(b)) / mass;
  return t.sd * t.sd * (1.0 + spread - shift * shift);
}

double ScalarDistribution::LowestValue() const { return Quantile(kMinOpenUnit); }
double ScalarDistribution::HighestValue() const { return Quantile(kMaxOpenUnit); }

// ---------------------------------------------------------------------------

MultivariateNormal::MultivariateNormal(Eigen::VectorXd mean, Eigen::MatrixXd covariance)
    : mean_(std::move(mean)), covariance_(std::move(covariance)) {
  const Eigen::Index n = mean_.size();
  if (n < 1) throw ApiError("multivariate normal needs at least one dimension");
  if (covariance_.rows() != n || covariance_.cols() != n) {
    throw ApiError(fmt::format("multivariate normal: covariance is {}x{}, expected {}x{}",
                               covariance_.rows(), covariance_.cols(), n, n));
  }
  if (!mean_.allFinite() || !covariance_.allFinite()) {
    throw ApiError("multivariate normal: mean and covariance entries must be finite");
  }
  const double scale = covariance_.diagonal().cwiseAbs().maxCoeff();
  const double tolerance = 1e-10 * scale;
  const double asymmetry = (covariance_ - covariance_.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > tolerance) {
    throw ApiError(fmt::format(
        "multivariate normal: covariance is not symmetric (largest |C_ij - C_ji| = {:g})",
        asymmetry));
  }
  if ((covariance_.diagonal().array() < 0.0).any()) {
    throw ApiError("multivariate normal: covariance has a negative variance on its diagonal");
  }
  const Eigen::MatrixXd symmetric = 0.5 * (covariance_ + covariance_.transpose());
  const Eigen::LLT<Eigen::MatrixXd> llt(symmetric);
  if (llt.info() == Eigen::Success) {
    factor_ = llt.matrixL();
    return;
  }
  // Not positive definite: accept it if it is positive semi-definite within
  // the tolerance, and factor it as V sqrt(max(lambda, 0)).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(symmetric);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (smallest < -tolerance) {
    throw ApiError(fmt::format(
        "multivariate normal: covariance is not positive semi-definite (smallest eigenvalue "
        "{:g})",
        smallest));
  }
  factor_ = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

MultivariateNormal MultivariateNormal::FromCorrelation(const Eigen::VectorXd& mean,
                                                       const Eigen::VectorXd& sd,
                                                       const Eigen::MatrixXd& correlation) {
  const Eigen::Index n = mean.size();
  if (sd.size() != n || correlation.rows() != n || correlation.cols() != n) {
    throw ApiError(
        fmt::format("multivariate normal: mean has {} entries, sd {} and correlation is {}x{}", n,
                    sd.size(), correlation.rows(), correlation.cols()));
  }
  if (!sd.allFinite() || (sd.array() < 0.0).any()) {
    throw ApiError("multivariate normal: standard deviations must be finite and >= 0");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::abs(correlation(i, i) - 1.0) > 1e-12) {
      throw ApiError(fmt::format("multivariate normal: correlation({0},{0}) must be 1, got {1}", i,
                                 correlation(i, i)));
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!(std::abs(correlation(i, j)) <= 1.0)) {
        throw ApiError(
            fmt::format("multivariate normal: correlation({},{}) must lie in [-1, 1], got {}", i, j,
                        correlation(i, j)));
      }
    }
  }
  const Eigen::MatrixXd covariance = sd.asDiagonal() * correlation * sd.asDiagonal();
  if ((correlation - correlation.transpose()).cwiseAbs().maxCoeff() > 1e-10) {
    throw ApiError("multivariate normal: correlation matrix is not symmetric");
  }
  // Judge definiteness on the correlation itself: a zero sd would hide an
  // invalid correlation behind a zero row of the covariance.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(correlation, Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (smallest < -1e-10) {
    throw ApiError(fmt::format(
        "multivariate normal: correlation matrix is not positive semi-definite (smallest "
        "eigenvalue {:g})",
        smallest));
  }
  return MultivariateNormal(mean, covariance);
}

Eigen::VectorXd MultivariateNormal::FromUniforms(const std::vector<double>& u) const {
  if (static_cast<Eigen::Index>(u.size()) != mean_.size()) {
    throw ApiError(
        fmt::format("multivariate normal: got {} uniforms, expected {}", u.size(), mean_.size()));
  }
  Eigen::VectorXd z(mean_.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    z(i) = StandardNormalQuantile(u[static_cast<std::size_t>(i)]);
  }
  return FromStandardNormals(z);
}

Eigen::VectorXd MultivariateNormal::FromStandardNormals(const Eigen::VectorXd& z) const {
  if (z.size() != mean_.size()) {
    throw ApiError(
        fmt::format("multivariate normal: got {} normals, expected {}", z.size(), mean_.size()));
  }
  return mean_ + factor_ * z;
}

}  // namespace corridor::dispersions
