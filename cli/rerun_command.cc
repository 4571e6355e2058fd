// corridor rerun: reproduce one trial of a stored campaign from the store alone.
#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/flight_json.h"
#include "cli/output.h"
#include "core/common/error.h"
#include "montecarlo/rerun.h"
#include "montecarlo/store.h"

namespace corridor::cli {
namespace {

struct RerunArgs {
  std::string store_path;
  long long trial = -1;
  std::string out_path;
  bool json = false;
};

int RunRerun(const RerunArgs& args) {
  // Validates the path before the flight.
  OutputFile out(args.out_path, "--out",
                 {{args.store_path, "the campaign store"},
                  {montecarlo::JournalPath(args.store_path), "the store's journal"}});
  const montecarlo::RerunResult r = montecarlo::RerunTrial(args.store_path, args.trial);
  const guidance::TrialOutcome& o = r.flown.outcome;
  if (out.enabled()) {
    WriteFlightFile(out.temporary_path(), r.config.mission, r.config.guidance_mode, o.trajectory);
    out.Commit();
  }
  if (args.json) {
    nlohmann::json j = FlightJson(r.config.mission, o.report);
    j["converged"] = o.status == guidance::TrialStatus::kOk;
    j["iterations"] = o.solver_calls;
    j["trial_index"] = args.trial;
    j["seed"] = r.seed;
    j["guidance"] = r.config.guidance_mode;
    j["trial_status"] = guidance::ToString(o.status);
    j["failure_reason"] = o.failure_reason;
    j["reproduced"] = r.reproduced;
    if (!r.reproduced) j["mismatch"] = r.mismatch;
    const std::vector<std::string> names = r.config.dispersions.InputNames();
    nlohmann::json inputs = nlohmann::json::object();
    for (std::size_t i = 0; i < names.size(); ++i) inputs[names[i]] = r.flown.inputs[i];
    j["inputs"] = inputs;
    j["timing"] = {{"total_s", o.wall_time_s}, {"solver_s", o.solver_time_total_s}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("trial            {} of {} (seed {})\n", args.trial, r.trials_planned,
                             r.seed);
    std::cout << fmt::format("status           {}{}\n", guidance::ToString(o.status),
                             o.failure_reason.empty() ? "" : ": " + o.failure_reason);
    std::cout << FlightText(r.config.mission, o.report);
    std::cout << fmt::format("reproduced       {}\n",
                             r.reproduced ? "yes, bit for bit" : "NO: " + r.mismatch);
    if (out.enabled()) std::cout << "trajectory       " << args.out_path << "\n";
  }
  return r.reproduced ? kExitOk : kExitRuntimeFailure;
}

}  // namespace

void RegisterRerun(CLI::App& app, Action& action) {
  auto args = std::make_shared<RerunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "rerun", "Reproduce one trial of a campaign store bit for bit, from the store alone");
  cmd->add_option("store", args->store_path, "Campaign store (HDF5)")->required();
  cmd->add_option("--trial", args->trial, "Trial index")->required();
  cmd->add_option("--out", args->out_path, "Write the trial's full trajectory to this HDF5 file");
  cmd->add_flag("--json", args->json, "Print the flight summary as one JSON object on stdout");
  cmd->callback([args, &action]() { action = [args]() { return RunRerun(*args); }; });
}

}  // namespace corridor::cli
