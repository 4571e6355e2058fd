#include "montecarlo/campaign.h"

#include "core/guidance/mission_change.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.h"
#include "core/common/files.h"
#include "core/setup/mission_file.h"

namespace corridor::montecarlo {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path, const std::string& what) {
  CheckInputFile(path, "a " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", fmt::format("cannot open the {} for reading", what));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

RetentionPolicy ParseRetention(const ConfigNode& node) {
  RetentionPolicy p;
  if (node.IsScalar()) {
    const std::string mode = node.AsString();
    if (mode == "all") {
      p.mode = RetentionPolicy::Mode::kAll;
    } else if (mode == "none") {
      p.mode = RetentionPolicy::Mode::kNone;
    } else if (mode == "failures") {
      p.mode = RetentionPolicy::Mode::kFailures;
    } else {
      node.Fail("one of all, none, failures, {every: K} or {worst: N, metric: NAME}");
    }
    return p;
  }
  if (!node.IsMap())
    node.Fail("one of all, none, failures, {every: K} or {worst: N, metric: NAME}");
  if (node.Has("every")) {
    node.ExpectOnly({"every"});
    p.mode = RetentionPolicy::Mode::kEvery;
    p.every = node.GetIntIn("every", 1, 1000000000);
    return p;
  }
  if (node.Has("worst")) {
    node.ExpectOnly({"worst", "metric"});
    p.mode = RetentionPolicy::Mode::kWorst;
    p.worst = node.GetIntIn("worst", 1, 1000000);
    p.metric = node.GetEnum("metric", WorstMetricNames());
    return p;
  }
  node.Fail("a mapping with 'every: K' or 'worst: N' and 'metric: NAME'");
}

// The campaign's trial count: `trials`, or with `sensitivity_design` the
// design's N (d + 2), which `trials` may repeat but not contradict. Sets the
// design on the (already parsed) dispersions.
std::int64_t ParseTrialsAndDesign(const ConfigNode& root, dispersions::DispersionSet& set) {
  if (!root.Has("sensitivity_design")) return root.GetIntIn("trials", 1, kMaxTrials);
  const ConfigNode design = root.Child("sensitivity_design");
  design.ExpectMap();
  design.ExpectOnly({"method", "base_samples"});
  design.GetEnum("method", {dispersions::SaltelliDesign::Name()});
  const std::int64_t n = design.GetIntIn("base_samples", 1, 1000000);
  try {
    set.SetSaltelliDesign(static_cast<std::uint64_t>(n));
  } catch (const ApiError& e) {
    design.Fail(e.what());
  }
  const auto trials = static_cast<std::int64_t>(set.saltelli_design()->trials());
  if (trials > kMaxTrials) {
    design.FailAt("base_samples", fmt::format("a design of at most {} trials (N (d + 2) = {})",
                                              kMaxTrials, trials));
  }
  if (root.Has("trials") && root.GetInt("trials") != trials) {
    root.FailAt("trials",
                fmt::format("{} trials, the Saltelli design's N (d + 2) = {} ({} + 2), or no "
                            "'trials' entry",
                            trials, n, set.saltelli_design()->dimensions()));
  }
  return trials;
}

}  // namespace

bool RetentionPolicy::MayRetain(std::int64_t trial_index, guidance::TrialStatus status) const {
  switch (mode) {
    case Mode::kAll:
      return true;
    case Mode::kNone:
      return false;
    case Mode::kFailures:
      return status != guidance::TrialStatus::kOk;
    case Mode::kEvery:
      return trial_index % every == 0;
    case Mode::kWorst:
      return true;
  }
  return false;
}

std::string RetentionPolicy::Describe() const {
  switch (mode) {
    case Mode::kAll:
      return "all";
    case Mode::kNone:
      return "none";
    case Mode::kFailures:
      return "failures";
    case Mode::kEvery:
      return fmt::format("every {}th trial", every);
    case Mode::kWorst:
      return fmt::format("the {} worst by {}", worst, metric);
  }
  return "none";
}

const std::vector<std::string>& WorstMetricNames() {
  static const std::vector<std::string> names = {
      "miss_distance_m",         "peak_heat_rate_W_m2", "peak_dynamic_pressure_Pa",
      "peak_normal_load_g",      "heat_load_J_m2",      "margin_heat_rate",
      "margin_dynamic_pressure", "margin_normal_load",  "margin_min"};
  return names;
}

bool LargerIsWorse(const std::string& metric) { return metric.rfind("margin_", 0) != 0; }

CampaignConfig LoadCampaign(const std::string& path) {
  const std::string text = ReadText(path, "campaign file");
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  return ParseCampaign(text, path, dir.string());
}

CampaignConfig ParseCampaign(const std::string& text, const std::string& source,
                             const std::string& base_dir,
                             const std::optional<std::string>& mission_text,
                             const std::map<std::string, std::string>& mission_files) {
  const ConfigNode root = ConfigNode::LoadString(text, source);
  root.ExpectOnly({"name", "description", "mission", "guidance", "trials", "seed", "dispersions",
                   "retention", "mission_change", "sensitivity_design"});
  CampaignConfig c;
  c.source = source;
  c.text = text;
  {
    std::error_code ec;
    const fs::path absolute = fs::absolute(base_dir, ec);
    c.base_dir = ec ? base_dir : absolute.lexically_normal().string();
  }

  const std::string mission_entry = root.GetString("mission");
  // The mission file with its optimizer settings (the base of a law that
  // optimizes a reference); its own `guidance:` block is not read, the
  // campaign's applies.
  setup::MissionFile mission_file;
  if (mission_text) {
    setup::MissionFileOptions options;
    options.stored_files = &mission_files;
    mission_file = setup::ParseMissionFile(
        ConfigNode::LoadString(*mission_text, source + ":mission_yaml"), *mission_text, options);
  } else {
    fs::path p(mission_entry);
    if (p.is_relative()) p = fs::path(base_dir) / p;
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      throw InputError(source, root.Child("mission").line(), "mission",
                       fmt::format("a mission file, relative to the campaign file ('{}' is a "
                                   "directory)",
                                   p.string()));
    }
    if (!fs::is_regular_file(p, ec)) {
      throw InputError(source, root.Child("mission").line(), "mission",
                       fmt::format("a mission file, relative to the campaign file ('{}' does not "
                                   "exist)",
                                   p.string()));
    }
    mission_file = setup::LoadMissionFile(p.string());
  }
  c.mission = std::move(mission_file.mission);

  const ConfigNode g = root.Child("guidance");
  g.ExpectMap();
  c.guidance = guidance::ParseGuidance(g, {c.mission, mission_file.optimizer, base_dir});
  c.guidance_mode = c.guidance.mode;

  const long long seed = root.GetInt("seed");
  if (seed < 0) root.FailAt("seed", "a non-negative integer");
  c.seed = static_cast<std::uint64_t>(seed);
  if (root.Has("dispersions")) {
    c.dispersions = dispersions::ParseDispersionSet(root.Child("dispersions"));
    BindMissionQuantities(c.dispersions, c.mission, root.Child("dispersions"));
  }
  c.trials = ParseTrialsAndDesign(root, c.dispersions);
  if (root.Has("retention")) {
    c.retention = ParseRetention(root.Child("retention"));
  } else {
    c.retention.mode = RetentionPolicy::Mode::kFailures;
  }
  if (root.Has("mission_change")) {
    const ConfigNode change = root.Child("mission_change");
    if (change.IsScalar()) {
      c.mission_change = guidance::NamedMissionChange(change.AsString(), c.mission.target);
      if (!c.mission_change) change.Fail("expected case1, case2, case3, case4 or a mapping");
    } else {
      c.mission_change = guidance::ParseMissionChange(change, c.mission);
    }
  }
  return c;
}

std::unique_ptr<guidance::Guidance> MakeGuidance(const CampaignConfig& config,
                                                 const mission::Mission& mission) {
  return guidance::MakeGuidance(config.guidance, mission);
}

void BindMissionQuantities(dispersions::DispersionSet& set, const mission::Mission& mission,
                           const ConfigNode& dispersions) {
  std::map<std::string, dispersions::QuantityNominal> nominal;
  for (const std::string& path : set.QuantityNames()) {
    const std::optional<mission::QuantityInfo> q = mission::FindQuantity(mission, path);
    const ConfigNode entry = dispersions.Child(path);
    if (!q) entry.Fail(mission::WhyNotDispersible(mission, path));
    nominal[path] = {q->nominal, q->positive};
    try {
      set.CheckQuantity(path, nominal[path]);
    } catch (const ApiError& e) {
      entry.Fail(e.what());
    }
  }
  set.BindQuantities(nominal);
}

guidance::TrialSetup MakeTrialSetup(const CampaignConfig& config,
                                    const dispersions::TrialInputs& inputs) {
  return MakeTrialSetup(config.mission, inputs, config.mission_change);
}

guidance::TrialSetup MakeTrialSetup(const mission::Mission& mission,
                                    const dispersions::TrialInputs& inputs,
                                    const std::optional<guidance::MissionChange>& change) {
  guidance::TrialSetup s;
  const dispersions::StateDelta d = inputs.InitialStateDelta();
  // Mission quantities: the true vehicle, expressed as multipliers on the
  // nominal models that guidance plans with.
  mission::TrueVehicle truth;
  truth.entry = mission.entry;
  bool has_quantities = false;
  for (const auto& [name, value] : inputs.values) {
    has_quantities |=
        dispersions::FindParameter(name) == dispersions::ParameterKind::kMissionQuantity;
  }
  if (has_quantities) {
    mission::Mission flown = mission;
    for (const auto& [name, value] : inputs.values) {
      if (dispersions::FindParameter(name) == dispersions::ParameterKind::kMissionQuantity) {
        mission::SetQuantity(flown, name, value);
      }
    }
    truth = mission::CompareToNominal(mission, flown);
  }
  s.initial_state = truth.entry;
  s.initial_state.altitude_m += d.altitude_m;
  s.initial_state.longitude_deg += d.longitude_deg;
  s.initial_state.latitude_deg += d.latitude_deg;
  s.initial_state.speed_m_s += d.speed_m_s;
  s.initial_state.flight_path_deg += d.flight_path_deg;
  s.initial_state.heading_deg += d.heading_deg;
  s.environment.density_multiplier = inputs.DensityMultiplier();
  s.environment.lift_multiplier = inputs.LiftMultiplier() * truth.lift_multiplier;
  s.environment.drag_multiplier = inputs.DragMultiplier() * truth.drag_multiplier;
  s.environment.heat_rate_multiplier = truth.heat_rate_multiplier;
  s.environment.actuator_time_constant_multiplier = truth.actuator_time_constant_multiplier;
  if (inputs.density_profile) {
    s.environment.density_profile_altitude_m = inputs.density_profile->altitude_m;
    s.environment.density_profile_multiplier = inputs.density_profile->multiplier;
  }
  if (!inputs.navigation.empty()) {
    const dispersions::NavigationErrorModel nav = inputs.navigation;
    const std::uint64_t seed = inputs.seed;
    const std::uint64_t trial = inputs.trial_index;
    s.navigation_error = [nav, seed, trial](int cycle) {
      const dispersions::StateDelta e = nav.At(seed, trial, static_cast<std::uint64_t>(cycle));
      return guidance::StateError{e.altitude_m, e.longitude_deg,   e.latitude_deg,
                                  e.speed_m_s,  e.flight_path_deg, e.heading_deg};
    };
  }
  s.mission_change = change;
  return s;
}

}  // namespace corridor::montecarlo
