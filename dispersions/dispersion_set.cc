#include "dispersions/dispersion_set.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/error.h"
#include "dispersions/random_stream.h"

namespace corridor::dispersions {
namespace {

// The six state components, in StateDelta order, with the suffix their
// parameter names share ("initial_" + suffix, "navigation_" + suffix).
constexpr std::array<const char*, 6> kStateSuffixes = {
    "altitude_m", "longitude_deg", "latitude_deg", "speed_m_s", "flight_path_deg", "heading_deg"};

double& Component(StateDelta& delta, std::size_t index) {
  switch (index) {
    case 0:
      return delta.altitude_m;
    case 1:
      return delta.longitude_deg;
    case 2:
      return delta.latitude_deg;
    case 3:
      return delta.speed_m_s;
    case 4:
      return delta.flight_path_deg;
    default:
      return delta.heading_deg;
  }
}

// Index in kStateSuffixes of a parameter named prefix + suffix, or 6.
std::size_t StateIndex(const std::string& parameter, const std::string& prefix) {
  for (std::size_t i = 0; i < kStateSuffixes.size(); ++i) {
    if (parameter == prefix + kStateSuffixes[i]) return i;
  }
  return kStateSuffixes.size();
}

double SpreadScale(SpreadUnit unit) { return unit == SpreadUnit::kPercent ? 0.01 : 1.0; }

// A mission quantity's dispersed value for a drawn deviation x.
double QuantityValue(double nominal, SpreadUnit unit, double x) {
  return unit == SpreadUnit::kPercent ? nominal * (1.0 + 0.01 * x) : nominal + x;
}

// The value applied to the plant for a drawn spread x.
double Applied(ParameterKind kind, SpreadUnit unit, double x) {
  return kind == ParameterKind::kMultiplier ? 1.0 + SpreadScale(unit) * x : x;
}

const char* const kProfileBiasName = "density_profile_bias";
const char* const kProfileName = "density_profile";
const char* const kSamplingKey = "sampling";

bool ValidGroupName(const std::string& name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

template <typename T>
void SortByName(std::vector<T>* items, std::string T::*key) {
  std::sort(items->begin(), items->end(),
            [key](const T& a, const T& b) { return a.*key < b.*key; });
}

}  // namespace

const std::vector<ParameterInfo>& KnownParameters() {
  static const std::vector<ParameterInfo> kParameters = [] {
    std::vector<ParameterInfo> p = {
        {"initial_altitude_m", ParameterKind::kStateDelta, "entry altitude delta, m"},
        {"initial_longitude_deg", ParameterKind::kStateDelta, "entry longitude delta, deg"},
        {"initial_latitude_deg", ParameterKind::kStateDelta, "entry latitude delta, deg"},
        {"initial_speed_m_s", ParameterKind::kStateDelta, "entry speed delta, m/s"},
        {"initial_flight_path_deg", ParameterKind::kStateDelta,
         "entry flight-path angle delta, deg"},
        {"initial_heading_deg", ParameterKind::kStateDelta, "entry heading delta, deg"},
        {"density", ParameterKind::kMultiplier, "atmospheric density multiplier"},
        {"cl", ParameterKind::kMultiplier, "lift coefficient multiplier"},
        {"cd", ParameterKind::kMultiplier, "drag coefficient multiplier"},
        {"navigation_altitude_m", ParameterKind::kNavigation, "navigated altitude error, m"},
        {"navigation_longitude_deg", ParameterKind::kNavigation, "navigated longitude error, deg"},
        {"navigation_latitude_deg", ParameterKind::kNavigation, "navigated latitude error, deg"},
        {"navigation_speed_m_s", ParameterKind::kNavigation, "navigated speed error, m/s"},
        {"navigation_flight_path_deg", ParameterKind::kNavigation,
         "navigated flight-path angle error, deg"},
        {"navigation_heading_deg", ParameterKind::kNavigation, "navigated heading error, deg"},
    };
    std::sort(p.begin(), p.end(), [](const ParameterInfo& a, const ParameterInfo& b) {
      return std::string(a.name) < std::string(b.name);
    });
    return p;
  }();
  return kParameters;
}

std::optional<ParameterKind> FindParameter(const std::string& name) {
  for (const auto& p : KnownParameters()) {
    if (name == p.name) return p.kind;
  }
  if (IsQuantityPath(name)) return ParameterKind::kMissionQuantity;
  return std::nullopt;
}

bool IsQuantityPath(const std::string& name) {
  if (name == "heat_rate_coefficient") return true;
  if (name.find('.') == std::string::npos) return false;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = name.find('.', start);
    const std::string word =
        name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!ValidGroupName(word)) return false;
    if (dot == std::string::npos) return true;
    start = dot + 1;
  }
}

// ---------------------------------------------------------------------------
// NavigationErrorModel

void NavigationErrorModel::Set(const std::string& parameter,
                               const ScalarDistribution& distribution) {
  if (StateIndex(parameter, "navigation_") == kStateSuffixes.size()) {
    throw ApiError(fmt::format("'{}' is not a navigation error parameter", parameter));
  }
  for (auto& c : components_) {
    if (c.parameter == parameter) {
      c.distribution = distribution;
      return;
    }
  }
  components_.push_back({parameter, distribution, SpreadUnit::kAbsolute});
  SortByName(&components_, &ScalarDispersion::parameter);
}

bool NavigationErrorModel::empty() const { return components_.empty(); }

StateDelta NavigationErrorModel::At(std::uint64_t seed, std::uint64_t trial,
                                    std::uint64_t cycle) const {
  StateDelta delta;
  if (components_.empty()) return delta;
  const RandomStream stream(seed, trial, stream_purpose::kNavigation, cycle);
  for (const auto& c : components_) {
    const std::size_t index = StateIndex(c.parameter, "navigation_");
    Component(delta, index) = c.distribution.Quantile(stream.UniformAt(index));
  }
  return delta;
}

// ---------------------------------------------------------------------------
// TrialInputs

double TrialInputs::Value(const std::string& name, double default_value) const {
  const auto it = values.find(name);
  return it == values.end() ? default_value : it->second;
}

StateDelta TrialInputs::InitialStateDelta() const {
  StateDelta delta;
  for (std::size_t i = 0; i < kStateSuffixes.size(); ++i) {
    Component(delta, i) = Value(std::string("initial_") + kStateSuffixes[i], 0.0);
  }
  return delta;
}

double TrialInputs::DensityMultiplierAt(double altitude_m) const {
  const double profile = density_profile ? density_profile->MultiplierAt(altitude_m) : 1.0;
  return DensityMultiplier() * profile;
}

StateDelta TrialInputs::NavigationError(std::uint64_t cycle) const {
  return navigation.At(seed, trial_index, cycle);
}

// ---------------------------------------------------------------------------
// DispersionSet

void DispersionSet::ClaimName(const std::string& parameter) {
  if (std::find(claimed_.begin(), claimed_.end(), parameter) != claimed_.end()) {
    throw ApiError(fmt::format("parameter '{}' is dispersed more than once", parameter));
  }
  claimed_.push_back(parameter);
}

void DispersionSet::AddScalar(const std::string& parameter, const ScalarDistribution& distribution,
                              SpreadUnit unit) {
  const std::optional<ParameterKind> kind = FindParameter(parameter);
  if (!kind) throw ApiError(fmt::format("unknown parameter '{}'", parameter));
  if (*kind == ParameterKind::kMissionQuantity) {
    ClaimName(parameter);
    scalars_.push_back({parameter, distribution, unit});
    SortByName(&scalars_, &ScalarDispersion::parameter);
    return;
  }
  if (unit == SpreadUnit::kPercent && *kind != ParameterKind::kMultiplier) {
    throw ApiError(fmt::format(
        "'{}' is a state {}: give it in its own unit (unit: absolute); percent spreads apply to "
        "the multipliers density, cl and cd and to mission quantities only",
        parameter, *kind == ParameterKind::kNavigation ? "error" : "delta"));
  }
  if (*kind == ParameterKind::kMultiplier) {
    const double lowest = Applied(*kind, unit, distribution.LowestValue());
    if (!(lowest > 0.0)) {
      throw ApiError(fmt::format(
          "the {} multiplier can reach {:g} (<= 0){}; narrow or truncate the distribution",
          parameter, lowest,
          unit == SpreadUnit::kAbsolute
              ? " (absolute spreads are fractions: was unit: percent meant?)"
              : ""));
    }
  }
  ClaimName(parameter);
  if (*kind == ParameterKind::kNavigation) {
    navigation_.Set(parameter, distribution);
    return;
  }
  scalars_.push_back({parameter, distribution, unit});
  SortByName(&scalars_, &ScalarDispersion::parameter);
}

void DispersionSet::AddGroup(const std::string& name, const std::vector<std::string>& parameters,
                             const MultivariateNormal& distribution, SpreadUnit unit) {
  if (!ValidGroupName(name) || FindParameter(name) || name == kProfileName ||
      name == kSamplingKey || name == kProfileBiasName) {
    throw ApiError(fmt::format(
        "group name '{}' must be lower-case letters, digits and '_' and not a parameter name",
        name));
  }
  for (const auto& g : groups_) {
    if (g.name == name) throw ApiError(fmt::format("group '{}' is defined twice", name));
  }
  if (static_cast<int>(parameters.size()) != distribution.dimension()) {
    throw ApiError(fmt::format("group '{}' names {} parameters but its distribution has {}", name,
                               parameters.size(), distribution.dimension()));
  }
  // Largest |z| a standard normal quantile of a sampler uniform can reach.
  const double z_max = -StandardNormalQuantile(kMinOpenUnit);
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const std::string& p = parameters[i];
    const std::optional<ParameterKind> kind = FindParameter(p);
    if (!kind) throw ApiError(fmt::format("unknown parameter '{}' in group '{}'", p, name));
    if (*kind == ParameterKind::kMissionQuantity) {
      throw ApiError(fmt::format(
          "mission quantity '{}' cannot join group '{}': disperse it as a scalar", p, name));
    }
    if (*kind == ParameterKind::kNavigation) {
      throw ApiError(fmt::format(
          "navigation errors are drawn per guidance cycle and cannot join group '{}' ('{}')", name,
          p));
    }
    if (unit == SpreadUnit::kPercent && *kind != ParameterKind::kMultiplier) {
      throw ApiError(
          fmt::format("group '{}' uses unit: percent but '{}' is a state delta; percent applies to "
                      "multipliers only",
                      name, p));
    }
    if (*kind == ParameterKind::kMultiplier) {
      const Eigen::Index row = static_cast<Eigen::Index>(i);
      const double lowest_x =
          distribution.mean()(row) - z_max * distribution.factor().row(row).cwiseAbs().sum();
      const double lowest = Applied(*kind, unit, lowest_x);
      if (!(lowest > 0.0)) {
        throw ApiError(fmt::format(
            "the {} multiplier of group '{}' can reach {:g} (<= 0) at the sampler's extreme "
            "normals; reduce its spread",
            p, name, lowest));
      }
    }
  }
  for (const auto& p : parameters) ClaimName(p);
  groups_.push_back({name, parameters, distribution, unit});
  SortByName(&groups_, &GroupDispersion::name);
}

void DispersionSet::SetDensityProfile(const DensityProfileModel& model,
                                      const ScalarDistribution& bias, SpreadUnit bias_unit) {
  const double scale = SpreadScale(bias_unit);
  if (!(scale * bias.LowestValue() > -1.0)) {
    throw ApiError(fmt::format("density profile bias can reach {:g} (a multiplier <= 0)",
                               scale * bias.LowestValue()));
  }
  ClaimName(kProfileName);
  profile_ = DensityProfileDispersion{model, bias, bias_unit};
}

void DispersionSet::BindQuantities(const std::map<std::string, QuantityNominal>& nominal) {
  std::map<std::string, QuantityNominal> bound;
  for (const std::string& name : QuantityNames()) {
    const auto it = nominal.find(name);
    if (it == nominal.end()) {
      throw ApiError(fmt::format("no nominal value for mission quantity '{}'", name));
    }
    CheckQuantity(name, it->second);
    bound[name] = it->second;
  }
  nominal_ = std::move(bound);
}

void DispersionSet::CheckQuantity(const std::string& name, const QuantityNominal& nominal) const {
  const auto s = std::find_if(scalars_.begin(), scalars_.end(),
                              [&](const ScalarDispersion& d) { return d.parameter == name; });
  if (s == scalars_.end()) throw ApiError(fmt::format("'{}' is not dispersed in this set", name));
  if (!nominal.positive) return;
  const double lowest = QuantityValue(nominal.value, s->unit, s->distribution.LowestValue());
  if (!(lowest > 0.0)) {
    throw ApiError(fmt::format(
        "{} must stay positive but can reach {:g} (nominal {:g}); narrow or truncate the "
        "distribution of its deviation",
        name, lowest, nominal.value));
  }
}

std::vector<std::string> DispersionSet::QuantityNames() const {
  std::vector<std::string> names;
  for (const auto& s : scalars_) {
    if (FindParameter(s.parameter) == ParameterKind::kMissionQuantity) names.push_back(s.parameter);
  }
  return names;  // scalars_ is sorted by name
}

bool DispersionSet::empty() const {
  return scalars_.empty() && groups_.empty() && navigation_.empty() && !profile_;
}

std::vector<std::string> DispersionSet::InputNames() const {
  std::vector<std::string> names;
  for (const auto& s : scalars_) names.push_back(s.parameter);
  for (const auto& g : groups_) names.insert(names.end(), g.parameters.begin(), g.parameters.end());
  if (profile_) names.push_back(kProfileBiasName);
  std::sort(names.begin(), names.end());
  return names;
}

void DispersionSet::SetSaltelliDesign(std::uint64_t base_samples) {
  if (method_ == SamplingMethod::kLatinHypercube) {
    throw ApiError(
        "a Saltelli design needs sampling pseudo_random or sobol: the Latin hypercube's points "
        "depend on the planned count, so the design could not be extended by rows");
  }
  if (!groups_.empty()) {
    throw ApiError(fmt::format(
        "a Saltelli design needs independent inputs (Sobol' indices assume them), and group '{}' "
        "is correlated",
        groups_.front().name));
  }
  const std::size_t d = SamplerDimensions().size();
  if (d == 0) throw ApiError("a Saltelli design needs at least one random dispersion");
  design_.emplace(base_samples, d);
}

std::vector<std::string> DispersionSet::SamplerDimensions() const {
  std::vector<std::string> names;
  for (const auto& s : scalars_) {
    if (s.distribution.IsRandom()) names.push_back(s.parameter);
  }
  if (profile_ && profile_->bias.IsRandom()) names.push_back(kProfileBiasName);
  std::sort(names.begin(), names.end());
  return names;
}

TrialInputs DispersionSet::Sample(std::uint64_t seed, std::uint64_t trial_index,
                                  std::uint64_t trials_planned) const {
  TrialInputs inputs;
  inputs.seed = seed;
  inputs.trial_index = trial_index;
  inputs.navigation = navigation_;

  const std::vector<std::string> dimensions = SamplerDimensions();
  std::unique_ptr<UnitSampler> sampler;
  if (!dimensions.empty()) sampler = MakeSampler(method_, seed, trials_planned);
  if (design_ && design_->dimensions() != dimensions.size()) {
    throw ApiError("DispersionSet: parameters were added after the Saltelli design was set");
  }
  // The uniform of a named dimension; a fixed distribution (which has no
  // dimension) gets 1/2, which it ignores.
  const auto uniform_of = [&](const std::string& name) -> double {
    const auto it = std::find(dimensions.begin(), dimensions.end(), name);
    if (it == dimensions.end()) return 0.5;  // a fixed distribution ignores it
    const auto d = static_cast<std::size_t>(it - dimensions.begin());
    if (design_) return design_->Uniform(*sampler, trial_index, d);
    return sampler->Uniform(trial_index, d);
  };

  for (const auto& s : scalars_) {
    const double x = s.distribution.Quantile(uniform_of(s.parameter));
    const ParameterKind kind = *FindParameter(s.parameter);
    if (kind == ParameterKind::kMissionQuantity) {
      const auto it = nominal_.find(s.parameter);
      if (it == nominal_.end()) {
        throw ApiError(fmt::format("DispersionSet: mission quantity '{}' is not bound to a mission",
                                   s.parameter));
      }
      inputs.values[s.parameter] = QuantityValue(it->second.value, s.unit, x);
      continue;
    }
    inputs.values[s.parameter] = Applied(kind, s.unit, x);
  }
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const GroupDispersion& group = groups_[g];
    const RandomStream stream(seed, trial_index, stream_purpose::kGroup, g);
    std::vector<double> u(group.parameters.size());
    for (std::size_t i = 0; i < u.size(); ++i) u[i] = stream.UniformAt(i);
    const Eigen::VectorXd x = group.distribution.FromUniforms(u);
    for (std::size_t i = 0; i < u.size(); ++i) {
      const std::string& p = group.parameters[i];
      inputs.values[p] = Applied(*FindParameter(p), group.unit, x(static_cast<Eigen::Index>(i)));
    }
  }
  if (profile_) {
    const double bias =
        SpreadScale(profile_->bias_unit) * profile_->bias.Quantile(uniform_of(kProfileBiasName));
    inputs.values[kProfileBiasName] = bias;
    inputs.density_profile = profile_->model.Sample(bias, seed, trial_index);
  }
  return inputs;
}

StateDelta DispersionSet::NavigationError(std::uint64_t seed, std::uint64_t trial_index,
                                          std::uint64_t cycle) const {
  return navigation_.At(seed, trial_index, cycle);
}

// ---------------------------------------------------------------------------
// Parsing

namespace {

SpreadUnit ParseUnit(const ConfigNode& entry) {
  const std::string unit = entry.GetEnum("unit", {"absolute", "percent"}, "absolute");
  return unit == "percent" ? SpreadUnit::kPercent : SpreadUnit::kAbsolute;
}

// A scalar distribution: a bare number (fixed) or a mapping with
// `distribution`. `extra_keys` are further keys the caller reads itself.
ScalarDistribution ParseScalarDistribution(const ConfigNode& entry,
                                           const std::vector<std::string>& extra_keys) {
  if (entry.IsScalar()) return ScalarDistribution::Fixed(entry.AsDouble());
  entry.ExpectMap();
  const std::string kind = entry.GetEnum(
      "distribution", {"fixed", "uniform", "normal", "truncated_normal", "multivariate_normal"});
  std::vector<std::string> allowed = {"distribution"};
  allowed.insert(allowed.end(), extra_keys.begin(), extra_keys.end());
  const auto expect = [&](std::initializer_list<const char*> keys) {
    std::vector<std::string> all = allowed;
    all.insert(all.end(), keys.begin(), keys.end());
    entry.ExpectOnly(all);
  };
  try {
    if (kind == "fixed") {
      expect({"value"});
      return ScalarDistribution::Fixed(entry.GetDouble("value"));
    }
    if (kind == "uniform") {
      expect({"min", "max"});
      const double min = entry.GetDouble("min");
      const double max = entry.GetDouble("max");
      if (!(min < max)) entry.FailAt("max", fmt::format("expected max > min ({:g})", min));
      return ScalarDistribution::Uniform(min, max);
    }
    if (kind == "normal") {
      expect({"mean", "sd"});
      const double sd = entry.GetDouble("sd");
      if (!(sd > 0.0)) entry.FailAt("sd", "expected a standard deviation > 0");
      return ScalarDistribution::Normal(entry.GetDouble("mean", 0.0), sd);
    }
    if (kind == "truncated_normal") {
      expect({"mean", "sd", "min", "max"});
      const double sd = entry.GetDouble("sd");
      if (!(sd > 0.0)) entry.FailAt("sd", "expected a standard deviation > 0");
      const double min = entry.GetDouble("min");
      const double max = entry.GetDouble("max");
      if (!(min < max)) entry.FailAt("max", fmt::format("expected max > min ({:g})", min));
      return ScalarDistribution::TruncatedNormal(entry.GetDouble("mean", 0.0), sd, min, max);
    }
  } catch (const ApiError& e) {
    entry.Fail(e.what());
  }
  entry.FailAt("distribution",
               "expected a scalar distribution (fixed, uniform, normal, truncated_normal); a "
               "multivariate_normal group cannot be used here");
}

Eigen::MatrixXd ParseMatrix(const ConfigNode& entry, const std::string& key, std::size_t n) {
  const ConfigNode node = entry.Child(key);
  const std::vector<ConfigNode> rows = node.Elements();
  if (rows.size() != n) node.Fail(fmt::format("expected a {0}x{0} matrix ({0} rows)", n));
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<double> row = rows[i].AsDoubleList();
    if (row.size() != n) rows[i].Fail(fmt::format("expected a row of {} numbers", n));
    for (std::size_t j = 0; j < n; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = row[j];
    }
  }
  return m;
}

Eigen::VectorXd ParseVector(const ConfigNode& entry, const std::string& key, std::size_t n) {
  const ConfigNode node = entry.Child(key);
  const std::vector<double> values = node.AsDoubleList();
  if (values.size() != n) node.Fail(fmt::format("expected a list of {} numbers", n));
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(n));
}

void ParseGroup(const ConfigNode& entry, const std::string& name, DispersionSet* set) {
  entry.ExpectOnly(
      {"distribution", "parameters", "mean", "covariance", "sd", "correlation", "unit"});
  if (!ValidGroupName(name)) {
    entry.Fail("expected a group name of lower-case letters, digits and '_'");
  }
  if (FindParameter(name) || name == kProfileName) {
    entry.Fail("a multivariate_normal group needs its own name, not a parameter's");
  }
  const ConfigNode parameters_node = entry.Child("parameters");
  std::vector<std::string> parameters;
  for (const ConfigNode& p : parameters_node.Elements()) {
    const std::string parameter = p.AsString();
    const std::optional<ParameterKind> kind = FindParameter(parameter);
    if (!kind) p.Fail(fmt::format("unknown parameter '{}'", parameter));
    if (*kind == ParameterKind::kNavigation) {
      p.Fail("navigation errors are drawn per guidance cycle and cannot be grouped");
    }
    if (std::find(parameters.begin(), parameters.end(), parameter) != parameters.end()) {
      p.Fail(fmt::format("parameter '{}' appears twice in the group", parameter));
    }
    parameters.push_back(parameter);
  }
  if (parameters.empty()) parameters_node.Fail("expected at least one parameter");
  const std::size_t n = parameters.size();
  const Eigen::VectorXd mean = entry.Has("mean")
                                   ? ParseVector(entry, "mean", n)
                                   : Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n)).eval();
  const bool has_covariance = entry.Has("covariance");
  const bool has_sd = entry.Has("sd");
  if (has_covariance == has_sd) {
    entry.Fail("expected exactly one of 'covariance' or 'sd' (with an optional 'correlation')");
  }
  if (has_covariance && entry.Has("correlation")) {
    entry.FailAt("correlation", "give either 'covariance' or 'sd' + 'correlation', not both");
  }
  std::optional<MultivariateNormal> distribution;
  try {
    if (has_covariance) {
      const Eigen::MatrixXd covariance = ParseMatrix(entry, "covariance", n);
      try {
        distribution.emplace(mean, covariance);
      } catch (const ApiError& e) {
        entry.Child("covariance").Fail(e.what());
      }
    } else {
      const Eigen::VectorXd sd = ParseVector(entry, "sd", n);
      const Eigen::MatrixXd correlation =
          entry.Has("correlation") ? ParseMatrix(entry, "correlation", n)
                                   : Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n),
                                                               static_cast<Eigen::Index>(n))
                                         .eval();
      try {
        distribution = MultivariateNormal::FromCorrelation(mean, sd, correlation);
      } catch (const ApiError& e) {
        entry.Child(entry.Has("correlation") ? "correlation" : "sd").Fail(e.what());
      }
    }
    set->AddGroup(name, parameters, *distribution, ParseUnit(entry));
  } catch (const ApiError& e) {
    entry.Fail(e.what());
  }
}

void ParseDensityProfile(const ConfigNode& entry, DispersionSet* set) {
  entry.ExpectOnly({"model", "min_altitude_km", "max_altitude_km", "step_km",
                    "correlation_length_km", "sigma", "sigma_bottom", "sigma_top", "bias", "unit",
                    "floor"});
  entry.GetEnum("model", {"gauss_markov"}, "gauss_markov");
  const SpreadUnit unit = ParseUnit(entry);
  const double scale = SpreadScale(unit);
  DensityProfileSettings s;
  s.min_altitude_m = 1000.0 * entry.GetDouble("min_altitude_km", 0.0);
  s.max_altitude_m = 1000.0 * entry.GetDouble("max_altitude_km", 130.0);
  if (!(s.max_altitude_m > s.min_altitude_m)) {
    entry.FailAt("max_altitude_km", "expected max_altitude_km > min_altitude_km");
  }
  s.step_m = 1000.0 * entry.GetDouble("step_km", 1.0);
  if (!(s.step_m > 0.0)) entry.FailAt("step_km", "expected a step > 0");
  const double correlation_km = entry.GetDouble("correlation_length_km");
  if (!(correlation_km > 0.0)) entry.FailAt("correlation_length_km", "expected a length > 0");
  s.correlation_length_m = 1000.0 * correlation_km;
  const bool has_sigma = entry.Has("sigma");
  const bool has_linear = entry.Has("sigma_bottom") || entry.Has("sigma_top");
  if (has_sigma == has_linear) {
    entry.Fail("expected either 'sigma' or both 'sigma_bottom' and 'sigma_top'");
  }
  const char* const unit_hint = unit == SpreadUnit::kPercent
                                    ? "expected a standard deviation in [0, 100] percent"
                                    : "expected a standard deviation in [0, 1] (a fraction; "
                                      "use unit: percent for percent)";
  const auto sigma_field = [&](const char* key) {
    const double value = entry.GetDouble(key);
    if (!(value >= 0.0 && scale * value <= 1.0)) entry.FailAt(key, unit_hint);
    return scale * value;
  };
  if (has_sigma) {
    s.sigma_bottom = s.sigma_top = sigma_field("sigma");
  } else {
    s.sigma_bottom = sigma_field("sigma_bottom");
    s.sigma_top = sigma_field("sigma_top");
  }
  s.floor = entry.GetDouble("floor", 0.05);
  if (!(s.floor > 0.0 && s.floor < 1.0)) entry.FailAt("floor", "expected a multiplier in (0, 1)");
  ScalarDistribution bias = ScalarDistribution::Fixed(0.0);
  if (entry.Has("bias")) bias = ParseScalarDistribution(entry.Child("bias"), {});
  std::optional<DensityProfileModel> model;
  try {
    model.emplace(s);
  } catch (const ApiError& e) {
    entry.Fail(e.what());
  }
  try {
    set->SetDensityProfile(*model, bias, unit);
  } catch (const ApiError& e) {
    entry.FailAt("bias", e.what());
  }
}

std::string KnownNamesList() {
  std::vector<std::string> names;
  for (const auto& p : KnownParameters()) names.emplace_back(p.name);
  names.emplace_back(kProfileName);
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

DispersionSet ParseDispersionSet(const ConfigNode& dispersions) {
  dispersions.ExpectMap();
  DispersionSet set;
  for (const std::string& key : dispersions.Keys()) {
    const ConfigNode entry = dispersions.Child(key);
    if (key == kSamplingKey) {
      const std::string name =
          dispersions.GetEnum(kSamplingKey, {"pseudo_random", "latin_hypercube", "sobol"});
      set.SetSamplingMethod(*SamplingMethodFromName(name));
      continue;
    }
    if (key == kProfileName) {
      ParseDensityProfile(entry, &set);
      continue;
    }
    const bool is_group = entry.IsMap() && entry.Has("distribution") &&
                          entry.Child("distribution").IsScalar() &&
                          entry.GetString("distribution") == "multivariate_normal";
    if (is_group) {
      ParseGroup(entry, key, &set);
      continue;
    }
    const std::optional<ParameterKind> kind = FindParameter(key);
    if (!kind) {
      entry.Fail(
          fmt::format("unknown parameter; expected one of: {}, a mission quantity by its dotted "
                      "path (vehicle.mass_kg) or a group with distribution: multivariate_normal",
                      KnownNamesList()));
    }
    const ScalarDistribution distribution = ParseScalarDistribution(entry, {"unit"});
    const SpreadUnit unit = entry.IsMap() ? ParseUnit(entry) : SpreadUnit::kAbsolute;
    try {
      set.AddScalar(key, distribution, unit);
    } catch (const ApiError& e) {
      entry.Fail(e.what());
    }
  }
  return set;
}

DispersionSet LoadDispersionFile(const std::string& path) {
  const ConfigNode root = ConfigNode::LoadFile(path);
  root.ExpectOnly({"dispersions"});
  return ParseDispersionSet(root.Child("dispersions"));
}

// ---------------------------------------------------------------------------
// Table 6.1

namespace {

struct Table61Row {
  const char* parameter;
  double bound;  // the range is [-bound, +bound]
  SpreadUnit unit;
};

constexpr std::array<Table61Row, 9> kTable61 = {{
    {"initial_altitude_m", 200.0, SpreadUnit::kAbsolute},
    {"initial_longitude_deg", 0.05, SpreadUnit::kAbsolute},
    {"initial_latitude_deg", 0.05, SpreadUnit::kAbsolute},
    {"initial_speed_m_s", 20.0, SpreadUnit::kAbsolute},
    {"initial_flight_path_deg", 0.05, SpreadUnit::kAbsolute},
    {"initial_heading_deg", 0.05, SpreadUnit::kAbsolute},
    {"density", 5.0, SpreadUnit::kPercent},
    {"cl", 5.0, SpreadUnit::kPercent},
    {"cd", 5.0, SpreadUnit::kPercent},
}};

DispersionSet Table61Fixed(double sign) {
  DispersionSet set;
  for (const auto& row : kTable61) {
    set.AddScalar(row.parameter, ScalarDistribution::Fixed(sign * row.bound), row.unit);
  }
  return set;
}

}  // namespace

DispersionSet Table61(SamplingMethod method) {
  DispersionSet set;
  set.SetSamplingMethod(method);
  for (const auto& row : kTable61) {
    set.AddScalar(row.parameter, ScalarDistribution::Uniform(-row.bound, row.bound), row.unit);
  }
  return set;
}

DispersionSet Table61Online(SamplingMethod method) {
  DispersionSet set = Table61(method);
  for (const auto& row : kTable61) {
    const std::string name = row.parameter;
    if (name.rfind("initial_", 0) != 0) continue;
    set.AddScalar("navigation_" + name.substr(8),
                  ScalarDistribution::Uniform(-row.bound, row.bound));
  }
  return set;
}

DispersionSet Table61Case1() { return Table61Fixed(1.0); }
DispersionSet Table61Case2() { return Table61Fixed(-1.0); }

std::optional<DispersionSet> NamedDispersionSet(const std::string& name) {
  if (name == "table6_1") return Table61();
  if (name == "table6_1_online") return Table61Online();
  if (name == "case1") return Table61Case1();
  if (name == "case2") return Table61Case2();
  return std::nullopt;
}

std::vector<std::string> NamedDispersionSetNames() {
  return {"table6_1", "table6_1_online", "case1", "case2"};
}

}  // namespace corridor::dispersions
