#pragma once
// A Monte Carlo campaign file (configs/campaigns/*.yaml): the mission, the
// guidance mode and its settings, the number of trials, the seed, the
// dispersions, the retention policy and an optional mission change. The
// schema is documented in docs/file-formats.md ("Campaign files") and
// montecarlo/README.md.
//
// Everything here is validated before a campaign creates any file: a bad
// campaign throws InputError naming the file, the line and the field.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "core/common/config_node.h"
#include "core/guidance/guidance.h"
#include "core/guidance/registry.h"
#include "core/mission/mission.h"
#include "dispersions/dispersion_set.h"

namespace corridor::montecarlo {

// The largest number of trials a campaign may plan (campaign file `trials`
// and `run --trials`).
inline constexpr std::int64_t kMaxTrials = 1000000000;

// Which trials keep their full trajectory under /trajectories. The summary
// row of every trial is always kept.
struct RetentionPolicy {
  enum class Mode { kAll, kNone, kFailures, kEvery, kWorst };
  // kNone for a policy made in code; a campaign file without `retention`
  // gets kFailures (ParseCampaign).
  Mode mode = Mode::kNone;
  std::int64_t every = 1;  // kEvery: trials whose index is a multiple of `every`
  std::int64_t worst = 0;  // kWorst: how many trials to keep
  std::string metric;      // kWorst: the metric ranking them (see WorstMetricNames)

  // True when the trial may be kept given only its index and status. For
  // kWorst this is always true: whether it is among the worst is known only
  // once the trials before it are committed.
  bool MayRetain(std::int64_t trial_index, guidance::TrialStatus status) const;
  // A one-line description ("every 10th trial", "the 5 worst by miss_distance_m").
  std::string Describe() const;
};

// The metrics `retention: {worst: N, metric: NAME}` accepts, and whether a
// larger value is worse (true for distances, peaks and heat load; false for
// margins). `margin_min` is the smallest of the three margins.
const std::vector<std::string>& WorstMetricNames();
bool LargerIsWorse(const std::string& metric);

struct CampaignConfig {
  std::string source;  // the campaign file (or "<store>:config_yaml" for a rerun)
  std::string text;    // the campaign file's text, verbatim
  // The absolute folder that relative paths in the campaign (`mission:`, a
  // plug-in's `library`) were resolved against: the campaign file's folder
  // at `run`, the store's `campaign_dir` at `rerun`.
  std::string base_dir;
  mission::Mission mission;
  // The registered law's name (guidance::LawNames()) and its typed settings,
  // parsed once from the `guidance:` block.
  std::string guidance_mode;
  guidance::GuidanceSpec guidance;
  std::int64_t trials = 0;
  std::uint64_t seed = 0;
  dispersions::DispersionSet dispersions;
  RetentionPolicy retention;
  std::optional<guidance::MissionChange> mission_change;
};

// Reads and validates a campaign file. `mission:` is resolved relative to
// the campaign file's directory.
CampaignConfig LoadCampaign(const std::string& path);
// Parses campaign text. When `mission_text` is given, the `mission:` entry is
// not read from disk: that text is parsed as the mission instead (this is how
// a rerun rebuilds a campaign from its store alone). Otherwise `mission:` is
// resolved relative to `base_dir`, as are the other relative paths (a
// plug-in's `library`).
// `mission_files` are then the copies of the data files it names
// (mission::ParseMission's stored_files).
CampaignConfig ParseCampaign(const std::string& text, const std::string& source,
                             const std::string& base_dir,
                             const std::optional<std::string>& mission_text = std::nullopt,
                             const std::map<std::string, std::string>& mission_files = {});

// The guidance law of a campaign, built once and shared by every worker,
// through the registry's factory (guidance::MakeGuidance) from the settings
// parsed with the campaign: open-loop flies the constant `bank_deg`; offline
// and online first optimize the reference with the nominal models (the
// mission's optimizer settings as the guidance block amends them), which is
// why building one takes seconds; a plug-in is loaded. Throws InputError for
// a bad file the settings name (a plug-in library), std::runtime_error when
// the reference cannot be optimized. The returned object refers to
// `mission`, which must outlive it.
std::unique_ptr<guidance::Guidance> MakeGuidance(const CampaignConfig& config,
                                                 const mission::Mission& mission);

// Binds the mission quantities a dispersion set names (dotted paths such as
// vehicle.mass_kg) to the mission's nominal values. Throws InputError naming
// the file, line and field `dispersions.<path>` when the mission has no such
// dispersible quantity or a positive one can reach a value <= 0.
void BindMissionQuantities(dispersions::DispersionSet& set, const mission::Mission& mission,
                           const ConfigNode& dispersions);

// The setup of trial `trial_index` from its sampled inputs alone: the entry
// state plus the sampled deltas, the environment from the multipliers and
// density profile, the navigation error function and the mission change.
guidance::TrialSetup MakeTrialSetup(const CampaignConfig& config,
                                    const dispersions::TrialInputs& inputs);
// The same for a mission outside a campaign (corridor simulate).
guidance::TrialSetup MakeTrialSetup(const mission::Mission& mission,
                                    const dispersions::TrialInputs& inputs,
                                    const std::optional<guidance::MissionChange>& change);

}  // namespace corridor::montecarlo
