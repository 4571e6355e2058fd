#pragma once
// The dispersions of a campaign: which parameters are dispersed, how, and how
// the unit hypercube is sampled; and the inputs of one trial drawn from them.
//
// A DispersionSet is built once (from YAML with ParseDispersionSet, or from
// the Table 6.1 factories) and then only read: every method is const and
// pure, so one set can be shared by any number of worker threads. The inputs
// of trial k depend only on (seed, k, trials_planned) and the set, never on
// thread count, order of drawing or resumption. The YAML schema is documented
// in dispersions/README.md.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/config_node.h"
#include "dispersions/density_profile.h"
#include "dispersions/distribution.h"
#include "dispersions/saltelli_design.h"
#include "dispersions/sampler.h"

namespace corridor::dispersions {

// How a known parameter is applied.
enum class ParameterKind {
  kStateDelta,       // added to a component of the mission's entry state
  kMultiplier,       // multiplies a model quantity (density, CL, CD); nominal 1
  kNavigation,       // error of the navigated state, drawn afresh each guidance cycle
  kMissionQuantity,  // a numeric mission quantity named by its dotted path (vehicle.mass_kg)
};

// True when `name` has the form of a mission quantity: a dotted path of
// lower-case words (letters, digits, '_'), such as "vehicle.mass_kg", or the
// top-level key "heat_rate_coefficient". Whether the mission has such a
// quantity is checked when the set is bound to it (BindQuantities).
bool IsQuantityPath(const std::string& name);

// What a mission says about one of its dispersible quantities.
struct QuantityNominal {
  double value = 0.0;     // the mission's nominal value
  bool positive = false;  // the dispersed value must stay > 0
};

struct ParameterInfo {
  const char* name;
  ParameterKind kind;
  const char* meaning;  // one line for documentation and messages
};

// Every parameter a dispersions block may name (density_profile apart), in
// alphabetical order.
const std::vector<ParameterInfo>& KnownParameters();
// The kind of a known parameter, or nullopt.
std::optional<ParameterKind> FindParameter(const std::string& name);

// How a spread is expressed. For a multiplier, an absolute value x gives the
// multiplier 1 + x and a percent value x gives 1 + x / 100. State deltas and
// navigation errors are always absolute, in the unit their name carries.
enum class SpreadUnit { kAbsolute, kPercent };

// A component-wise error of the 3-DOF entry state.
struct StateDelta {
  double altitude_m = 0.0;
  double longitude_deg = 0.0;
  double latitude_deg = 0.0;
  double speed_m_s = 0.0;
  double flight_path_deg = 0.0;
  double heading_deg = 0.0;
};

// A scalar parameter and its distribution (in the parameter's spread unit).
struct ScalarDispersion {
  std::string parameter;
  ScalarDistribution distribution;
  SpreadUnit unit = SpreadUnit::kAbsolute;
};

// Parameters drawn jointly from one multivariate normal (spread unit shared).
struct GroupDispersion {
  std::string name;
  std::vector<std::string> parameters;  // in the order of the distribution's components
  MultivariateNormal distribution;
  SpreadUnit unit = SpreadUnit::kAbsolute;
};

// The density profile and the distribution of its bias.
struct DensityProfileDispersion {
  DensityProfileModel model;  // sigma in fractions (percent already converted)
  ScalarDistribution bias;    // in bias_unit
  SpreadUnit bias_unit = SpreadUnit::kAbsolute;
};

// Navigation error distributions per state component; an unconfigured
// component has no error.
class NavigationErrorModel {
 public:
  // ApiError unless `parameter` is one of the navigation_* parameters.
  void Set(const std::string& parameter, const ScalarDistribution& distribution);
  bool empty() const;
  const std::vector<ScalarDispersion>& components() const { return components_; }

  // The error at guidance cycle `cycle` of a trial: component j (in the order
  // altitude, longitude, latitude, speed, flight path, heading) is the
  // quantile of uniform j of the stream (seed, trial,
  // stream_purpose::kNavigation, cycle). Six uniforms are always consumed,
  // so configuring one component never changes another's draws.
  StateDelta At(std::uint64_t seed, std::uint64_t trial, std::uint64_t cycle) const;

 private:
  std::vector<ScalarDispersion> components_;  // sorted by parameter name
};

// The inputs of one trial, as applied to the plant.
struct TrialInputs {
  std::uint64_t seed = 0;
  std::uint64_t trial_index = 0;
  // Every configured parameter (scalars, group members and, with a density
  // profile, density_profile_bias as a fraction), ordered by name, so that
  // they can be stored as columns /trials/inputs/<name>. State deltas are in
  // their named units; multipliers are the multipliers themselves (1.03);
  // mission quantities are the dispersed values themselves (the mass in kg).
  std::map<std::string, double> values;
  // The trial's density profile, when one is configured.
  std::optional<DensityProfile> density_profile;
  // What is needed to draw this trial's navigation errors.
  NavigationErrorModel navigation;

  // values[name], or `default_value` when the parameter is not dispersed.
  double Value(const std::string& name, double default_value) const;
  // The initial_* deltas (zero where not dispersed).
  StateDelta InitialStateDelta() const;
  // The constant multipliers (1 where not dispersed).
  double DensityMultiplier() const { return Value("density", 1.0); }
  double LiftMultiplier() const { return Value("cl", 1.0); }
  double DragMultiplier() const { return Value("cd", 1.0); }
  // The total density multiplier at an altitude: DensityMultiplier() times
  // the profile's interpolated multiplier (1 without a profile).
  double DensityMultiplierAt(double altitude_m) const;
  // The navigation error at guidance cycle `cycle` (zero when none is
  // configured); see NavigationErrorModel::At.
  StateDelta NavigationError(std::uint64_t cycle) const;
};

class DispersionSet {
 public:
  // No dispersion at all: every trial flies the nominal mission.
  DispersionSet() = default;

  // Builders, used by the parser and the factories. Each throws ApiError for
  // an unknown or repeated parameter, a percent spread on anything but a
  // multiplier, or a multiplier distribution that can reach a value <= 0.
  void SetSamplingMethod(SamplingMethod method) { method_ = method; }
  // A scalar parameter: a state delta, a multiplier, a navigation error or a
  // mission quantity (IsQuantityPath). The distribution of a mission quantity
  // is that of its deviation from the nominal value: absolute (in the
  // quantity's unit) or in percent of the nominal value.
  void AddScalar(const std::string& parameter, const ScalarDistribution& distribution,
                 SpreadUnit unit = SpreadUnit::kAbsolute);
  // A correlated group of state deltas and/or multipliers (not navigation
  // errors). The group name must be lower-case letters, digits and '_' and
  // must not be a parameter name.
  void AddGroup(const std::string& name, const std::vector<std::string>& parameters,
                const MultivariateNormal& distribution, SpreadUnit unit = SpreadUnit::kAbsolute);
  // The altitude-correlated density profile and its bias distribution. The
  // bias, converted to a fraction, must stay above -1.
  void SetDensityProfile(const DensityProfileModel& model, const ScalarDistribution& bias,
                         SpreadUnit bias_unit = SpreadUnit::kAbsolute);

  // Binds the mission quantities to a mission's nominal values, one entry
  // per quantity in QuantityNames(). ApiError when one is missing or when a
  // positive quantity's distribution can reach a value <= 0. Sample()
  // requires the set to be bound when it has mission quantities.
  void BindQuantities(const std::map<std::string, QuantityNominal>& nominal);
  // The check BindQuantities makes of one quantity: ApiError when `name` is
  // not dispersed here or is positive and its distribution can reach <= 0.
  void CheckQuantity(const std::string& name, const QuantityNominal& nominal) const;
  // The mission-quantity parameters, sorted.
  std::vector<std::string> QuantityNames() const;

  // Draws the sampler dimensions (SamplerDimensions(), in that order) as a
  // Saltelli design of `base_samples` rows (saltelli_design.h) instead of
  // one point per trial; call it after every parameter is added. ApiError
  // when the set has no random sampler dimension, has a correlated group
  // (Sobol' indices assume independent inputs), or samples with the Latin
  // hypercube (whose points depend on the planned count, so the design
  // could not be extended by rows).
  void SetSaltelliDesign(std::uint64_t base_samples);
  const std::optional<SaltelliDesign>& saltelli_design() const { return design_; }

  SamplingMethod sampling_method() const { return method_; }
  const std::vector<ScalarDispersion>& scalars() const { return scalars_; }  // sorted by name
  const std::vector<GroupDispersion>& groups() const { return groups_; }     // sorted by name
  const NavigationErrorModel& navigation() const { return navigation_; }
  const std::optional<DensityProfileDispersion>& density_profile() const { return profile_; }
  // True when nothing is dispersed.
  bool empty() const;

  // The keys every TrialInputs::values of this set holds, sorted.
  std::vector<std::string> InputNames() const;
  // Sampler dimension d belongs to SamplerDimensions()[d]: the random
  // (non-fixed) scalar parameters and the density profile bias, sorted by
  // name. Groups, the density process and navigation errors draw from their
  // own pseudo-random streams instead (stratifying independent normals does
  // not stratify correlated outputs, and a profile or a per-cycle error has
  // far more dimensions than a low-discrepancy design can usefully cover).
  std::vector<std::string> SamplerDimensions() const;

  // The inputs of trial `trial_index` of a campaign with `trials_planned`
  // trials (used by the Latin hypercube only; ApiError there when
  // trial_index >= trials_planned). With a Saltelli design, the sampler
  // dimensions take the trial's row of its design matrix; everything else
  // (fixed values, the density profile process, navigation errors) is drawn
  // exactly as without one.
  TrialInputs Sample(std::uint64_t seed, std::uint64_t trial_index,
                     std::uint64_t trials_planned) const;
  // The navigation error of a trial at a guidance cycle.
  StateDelta NavigationError(std::uint64_t seed, std::uint64_t trial_index,
                             std::uint64_t cycle) const;

 private:
  void ClaimName(const std::string& parameter);

  SamplingMethod method_ = SamplingMethod::kPseudoRandom;
  std::vector<ScalarDispersion> scalars_;
  std::vector<GroupDispersion> groups_;
  NavigationErrorModel navigation_;
  std::optional<DensityProfileDispersion> profile_;
  std::vector<std::string> claimed_;                // every parameter configured, to reject repeats
  std::map<std::string, QuantityNominal> nominal_;  // bound mission quantities
  std::optional<SaltelliDesign> design_;
};

// Reads a `dispersions:` mapping (the node itself, not its parent). Throws
// InputError naming file, line and field for anything invalid.
DispersionSet ParseDispersionSet(const ConfigNode& dispersions);
// Reads a file whose top level holds only a `dispersions:` mapping.
DispersionSet LoadDispersionFile(const std::string& path);

// The seed's Table 6.1, every parameter uniform: initial altitude +-200 m,
// longitude and latitude +-0.05 deg, speed +-20 m/s, flight-path and heading
// angles +-0.05 deg, density, CL and CD +-5 %.
DispersionSet Table61(SamplingMethod method = SamplingMethod::kPseudoRandom);
// Table 6.1 plus, as in the seed's section 6.5.2, a fresh navigation error in
// every guidance cycle, uniform within the same bounds as the initial state.
DispersionSet Table61Online(SamplingMethod method = SamplingMethod::kPseudoRandom);
// Case 1: every Table 6.1 dispersion fixed at its maximum (+200 m, ..., +5 %).
DispersionSet Table61Case1();
// Case 2: every Table 6.1 dispersion fixed at its minimum (-200 m, ..., -5 %).
DispersionSet Table61Case2();

// Built-in sets by name: "table6_1", "table6_1_online", "case1", "case2".
std::optional<DispersionSet> NamedDispersionSet(const std::string& name);
std::vector<std::string> NamedDispersionSetNames();

}  // namespace corridor::dispersions
