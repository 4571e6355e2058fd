// corridor simulate: fly one trajectory through the CVODE plant.
#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "cli/flight_json.h"
#include "cli/output.h"
#include "core/common/error.h"
#include "core/guidance/mission_change.h"
#include "core/guidance/open_loop.h"
#include "core/guidance/registry.h"
#include "core/io/trajectory_io.h"
#include "core/mission/mission.h"
#include "core/setup/mission_file.h"
#include "dispersions/dispersion_set.h"
#include "montecarlo/campaign.h"
#include "montecarlo/record.h"

namespace corridor::cli {
namespace {

struct SimulateArgs {
  std::string mission_path;
  std::string guidance = "open-loop";
  std::optional<double> bank_deg;
  std::string out_path;
  std::string dispersion;
  std::string mission_change;
  std::string seed = "0";
  bool json = false;
};

// A seed is a decimal integer in [0, 2^64 - 1].
std::uint64_t ParseSeed(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 20 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  if (digits) {
    try {
      std::size_t used = 0;
      const unsigned long long v = std::stoull(text, &used, 10);
      if (used == text.size()) return static_cast<std::uint64_t>(v);
    } catch (const std::exception&) {
    }
  }
  throw InputError(
      "command line", 0, "--seed",
      fmt::format("expected an integer in [0, 18446744073709551615], found '{}'", text));
}

nlohmann::json CyclesJson(const std::vector<guidance::CycleRecord>& cycles) {
  nlohmann::json out = nlohmann::json::array();
  for (const guidance::CycleRecord& c : cycles) out.push_back(montecarlo::CycleJson(c));
  return out;
}

int RunSimulate(const SimulateArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  // The law through the registry: --guidance names it, and the mission
  // file's `guidance:` block is parsed for it with the file (relative paths
  // against the mission file's folder): closed-loop and plug-in laws take
  // their settings from it, open loop only its `objective` (the reference it
  // flies without --bank-deg).
  const setup::MissionFile file = setup::LoadMissionFile(args.mission_path, {args.guidance});
  const mission::Mission& m = file.mission;
  if (args.bank_deg && args.guidance != "open-loop") {
    throw InputError("command line", 0, "--bank-deg", "only applies to --guidance open-loop");
  }
  if (args.bank_deg && !(std::abs(*args.bank_deg) <= 180.0)) {
    throw InputError("command line", 0, "--bank-deg", "expected a bank angle in [-180, 180] deg");
  }
  // The dispersed trial: a named set (case1, case2, table6_1, ...) or a file,
  // sampled as trial 0 of --seed.
  dispersions::DispersionSet set;
  if (!args.dispersion.empty()) {
    std::optional<dispersions::DispersionSet> named =
        dispersions::NamedDispersionSet(args.dispersion);
    set = named ? *named : dispersions::LoadDispersionFile(args.dispersion);
    if (!named) {
      montecarlo::BindMissionQuantities(set, m,
                                        ConfigNode::LoadFile(args.dispersion).Child("dispersions"));
    }
  }
  std::optional<guidance::MissionChange> change;
  if (!args.mission_change.empty()) {
    change = guidance::NamedMissionChange(args.mission_change, m.target);
    if (!change) change = guidance::LoadMissionChange(args.mission_change, m);
    if (args.guidance == "open-loop" || args.guidance == "offline") {
      throw InputError("command line", 0, "--mission-change",
                       "a mission change needs --guidance online (offline and open-loop guidance "
                       "cannot retarget)");
    }
  }
  // Open loop flies --bank-deg or, without it, the optimized reference's
  // bank history.
  guidance::GuidanceSpec spec = *file.guidance;
  if (args.guidance == "open-loop") {
    auto open = std::make_shared<guidance::OpenLoopSettings>(
        guidance::SettingsAs<guidance::OpenLoopSettings>(*spec.settings));
    open->bank_deg = args.bank_deg;
    spec.settings = std::move(open);
  }
  // Validates the path before the flight.
  OutputFile out(args.out_path, "--out",
                 {{args.mission_path, "the mission file"},
                  {args.dispersion, "the dispersion file"},
                  {args.mission_change, "the mission-change file"}});
  const dispersions::TrialInputs inputs = set.Sample(ParseSeed(args.seed), 0, 1);
  const guidance::TrialSetup setup = montecarlo::MakeTrialSetup(m, inputs, change);

  // Building a closed-loop law optimizes its nominal reference at the entry
  // interface; that time is reported as reference_optimization_s.
  const auto t = std::chrono::steady_clock::now();
  const std::unique_ptr<guidance::Guidance> law = guidance::MakeGuidance(spec, m);
  const double optimize_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  const guidance::TrialOutcome outcome = law->Fly(setup);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (out.enabled()) {
    WriteFlightFile(out.temporary_path(), m, args.guidance, outcome.trajectory);
    out.Commit();
  }
  if (args.json) {
    mission::Mission flown = m;
    if (change) flown.target = change->target;
    nlohmann::json j = FlightJson(flown, outcome.report);
    j["guidance"] = args.guidance;
    j["trial_status"] = guidance::ToString(outcome.status);
    if (!outcome.failure_reason.empty()) j["failure_reason"] = outcome.failure_reason;
    if (args.bank_deg) j["bank_deg"] = *args.bank_deg;
    if (!args.dispersion.empty()) j["dispersion"] = args.dispersion;
    nlohmann::json applied = nlohmann::json::object();
    for (const auto& [name, value] : inputs.values) applied[name] = value;
    j["inputs"] = applied;
    if (change) {
      j["mission_change"] = {{"name", change->name},
                             {"time_s", change->time_s},
                             {"target",
                              {{"altitude_m", change->target.altitude_m},
                               {"longitude_deg", change->target.longitude_deg},
                               {"latitude_deg", change->target.latitude_deg},
                               {"flight_path_deg", change->target.flight_path_deg},
                               {"heading_deg", change->target.heading_deg}}}};
    }
    j["cycles"] = CyclesJson(outcome.cycles);
    j["lift_up"] = {{"margin_heat_rate", outcome.lift_up.margin_heat_rate},
                    {"range_margin_m", outcome.lift_up.range_margin_m}};
    j["solver"] = {{"calls", outcome.solver_calls},
                   {"failures", outcome.solver_failures},
                   {"time_max_s", outcome.solver_time_max_s},
                   {"time_total_s", outcome.solver_time_total_s}};
    j["timing"] = {{"total_s", total_s},
                   {"solver_s", outcome.solver_time_total_s},
                   {"reference_optimization_s", optimize_s}};
    std::cout << j.dump(2) << "\n";
  } else {
    mission::Mission flown = m;
    if (change) flown.target = change->target;
    std::cout << fmt::format("guidance         {} ({})\n", args.guidance,
                             guidance::ToString(outcome.status));
    if (!outcome.failure_reason.empty())
      std::cout << "                 " << outcome.failure_reason << "\n";
    std::cout << FlightText(flown, outcome.report);
    if (!outcome.cycles.empty()) {
      std::cout << fmt::format(
          "guidance cycles  {}, solver calls {}, failures {}, max solve {:.3f} s\n",
          outcome.cycles.size(), outcome.solver_calls, outcome.solver_failures,
          outcome.solver_time_max_s);
    }
    if (out.enabled()) std::cout << "trajectory       " << args.out_path << "\n";
  }
  return outcome.status == guidance::TrialStatus::kOk ||
                 outcome.status == guidance::TrialStatus::kFallback
             ? kExitOk
             : kExitRuntimeFailure;
}

}  // namespace

void RegisterSimulate(CLI::App& app, Action& action) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Fly one entry trajectory through the CVODE plant and summarize it");
  cmd->add_option("mission", args->mission_path, "Mission file (YAML)")->required();
  cmd->add_option("--guidance", args->guidance, "Guidance mode")
      ->check(CLI::IsMember(guidance::LawNames()));
  cmd->add_option("--bank-deg", args->bank_deg, "Constant bank angle for open-loop flight (deg)");
  cmd->add_option(
      "--dispersion", args->dispersion,
      "Dispersed trial: case1 | case2 | table6_1 | table6_1_online | a dispersions YAML file");
  cmd->add_option(
      "--mission-change", args->mission_change,
      "New target in flight (online guidance): case1..case4 (Table 6.2) or a YAML file");
  cmd->add_option("--seed", args->seed, "Seed of the sampled dispersions (trial 0 of this seed)");
  cmd->add_option("--out", args->out_path, "Write the trajectory to this HDF5 file");
  cmd->add_flag("--json", args->json, "Print the flight summary as one JSON object on stdout");
  cmd->callback([args, &action]() { action = [args]() { return RunSimulate(*args); }; });
}

}  // namespace corridor::cli
