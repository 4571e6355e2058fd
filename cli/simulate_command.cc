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
#include "core/mission/mission.h"

namespace corridor::cli {
namespace {

struct SimulateArgs {
  std::string mission_path;
  std::string guidance = "open-loop";
  std::optional<double> bank_deg;
  std::string out_path;
  bool json = false;
};

int RunSimulate(const SimulateArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const mission::Mission m = mission::LoadMission(args.mission_path);
  if (args.guidance != "open-loop") {
    throw InputError("command line", 0, "--guidance",
                     fmt::format("'{}' guidance needs the trajectory optimizer; this build flies "
                                 "open-loop only",
                                 args.guidance));
  }
  if (!args.bank_deg) {
    throw InputError("command line", 0, "--bank-deg",
                     "open-loop flight needs --bank-deg X (flying the optimized reference "
                     "open loop needs the trajectory optimizer)");
  }
  if (std::abs(*args.bank_deg) > 180.0) {
    throw InputError("command line", 0, "--bank-deg", "expected a bank angle in [-180, 180] deg");
  }
  OutputFile out(args.out_path);  // validates the path before the flight
  const models::EntryModel model(m.model);
  plant::Trajectory trajectory;
  const plant::FlightSummary flight =
      plant::Fly(model, {}, m.plant, m.entry, plant::BankCommand::Constant(*args.bank_deg),
                 m.flight_time_s, &trajectory);
  const mission::FlightReport report = mission::Evaluate(m, flight);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (out.enabled()) {
    WriteFlightFile(out.temporary_path(), m, "open-loop", trajectory);
    out.Commit();
  }
  if (args.json) {
    nlohmann::json j = FlightJson(m, report);
    j["guidance"] = "open-loop";
    j["bank_deg"] = *args.bank_deg;
    j["timing"] = {{"total_s", total_s}, {"solver_s", 0.0}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << FlightText(m, report);
    if (out.enabled()) std::cout << "trajectory       " << args.out_path << "\n";
  }
  return flight.ok() ? kExitOk : kExitRuntimeFailure;
}

}  // namespace

void RegisterSimulate(CLI::App& app, Action& action) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Fly one entry trajectory through the CVODE plant and summarize it");
  cmd->add_option("mission", args->mission_path, "Mission file (YAML)")->required();
  cmd->add_option("--guidance", args->guidance, "Guidance mode")
      ->check(CLI::IsMember({"open-loop", "offline", "online"}));
  cmd->add_option("--bank-deg", args->bank_deg, "Constant bank angle for open-loop flight (deg)");
  cmd->add_option("--out", args->out_path, "Write the trajectory to this HDF5 file");
  cmd->add_flag("--json", args->json, "Print the flight summary as one JSON object on stdout");
  cmd->callback([args, &action]() { action = [args]() { return RunSimulate(*args); }; });
}

}  // namespace corridor::cli
