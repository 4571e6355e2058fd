// corridor optimize: entry trajectory optimization by sequential convex
// programming, verified by flying the optimal bank history through the plant.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "cli/flight_json.h"
#include "cli/output.h"
#include "core/common/error.h"
#include "core/common/files.h"
#include "core/h5/h5.h"
#include "core/io/mission_files.h"
#include "core/io/trajectory_io.h"
#include "core/scp/free_time.h"
#include "core/scp/scp.h"
#include "core/scp/verification.h"
#include "core/setup/mission_file.h"
#include "corridor/version.h"

namespace corridor::cli {
namespace {

struct OptimizeArgs {
  std::string mission_path;
  std::string objective;
  std::string algorithm;
  std::optional<int> nodes;
  std::string out_path;
  std::string export_dir;
  bool json = false;
};

int RunOptimize(const OptimizeArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const setup::MissionFile mission_file = setup::LoadMissionFile(args.mission_path);
  const mission::Mission& m = mission_file.mission;
  scp::ScpSettings settings = mission_file.optimizer;
  if (!args.objective.empty()) {
    settings.objective = scp::ParseObjective(args.objective, "command line", "--objective");
  }
  if (!args.algorithm.empty()) {
    settings.algorithm = scp::ParseAlgorithm(args.algorithm, "command line", "--algorithm");
  }
  if (args.nodes) {
    if (*args.nodes < 4 || *args.nodes > 5000) {
      throw InputError("command line", 0, "--nodes", "expected an integer in [4, 5000]");
    }
    settings.intervals = *args.nodes;
  }
  if (!args.export_dir.empty()) CheckWritableOutputDirectory(args.export_dir, "--export-socp");
  settings.export_directory = args.export_dir;
  OutputFile out(args.out_path, "--out", {{args.mission_path, "the mission file"}});
  const models::EntryModel model(m.model);
  // The mission file's own optimizer block was checked against a free final
  // time when it was read (setup::MissionFile); the command line may still
  // ask for another algorithm.
  if (m.free_final_time() && settings.algorithm != scp::Algorithm::kBasic) {
    throw InputError("command line", 0, "--algorithm",
                     "basic: a free final time (flight_time_s: {min, max}) supports no other");
  }
  const scp::ScpResult result = scp::OptimizeMission(m, model, settings);
  const scp::Verification v = scp::Verify(m, model, result);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (out.enabled()) {
    h5::File file = h5::File::Create(out.temporary_path());
    file.SetAttribute("corridor_version", kVersion);
    file.SetAttribute("created_utc", UtcNow());
    file.SetAttribute("mission_yaml", m.text);
    io::WriteMissionFiles(file, m.data_files);
    file.SetAttribute("objective", scp::ToString(settings.objective));
    file.SetAttribute("algorithm", scp::ToString(settings.algorithm));
    file.SetAttribute("status", scp::ToString(result.status));
    io::WriteTrajectory(file, "/trajectory", scp::ToTrajectory(model, result.trajectory));
    file.OpenGroup("/trajectory").SetAttribute("source", "optimizer (transcription nodes)");
    io::WriteTrajectory(file, "/propagated", v.propagated_trajectory);
    file.OpenGroup("/propagated")
        .SetAttribute("source", "CVODE plant flying the optimal bank history");
    file.Close();
    out.Commit();
  }

  nlohmann::json j = FlightJson(m, v.propagated);
  j["converged"] = result.converged();
  j["iterations"] = result.iterations;
  j["status"] = scp::ToString(result.status);
  if (!result.message.empty()) j["message"] = result.message;
  j["algorithm"] = scp::ToString(settings.algorithm);
  j["method"] = scp::ToString(settings.method);
  j["nodes"] = settings.intervals;
  j["discretization"] = scp::ToString(settings.discretization);
  j["free_final_time"] = m.free_final_time();
  j["optimized_final_time_s"] =
      result.trajectory.time_s.empty() ? 0.0 : result.trajectory.time_s.back();
  j["objective"] = {{"name", scp::ToString(settings.objective)},
                    {"value", result.objective_value},
                    {"unit", settings.objective == scp::Objective::kMinHeatLoad ? "J/m^2" : "m/s"},
                    {"heat_load_seed_units", result.heat_load_seed_units}};
  j["flight_status"] = plant::ToString(v.propagated.flight.termination);
  j["optimizer"] = {{"final", StateJson(v.optimized.flight.final_state)},
                    {"peaks",
                     {{"heat_rate_W_m2", v.optimized.flight.heat_rate_W_m2.value},
                      {"dynamic_pressure_Pa", v.optimized.flight.dynamic_pressure_Pa.value},
                      {"normal_load_g", v.optimized.flight.normal_load_g.value}}},
                    {"heat_load_J_m2", v.optimized.flight.heat_load_J_m2},
                    {"miss_distance_m", v.optimized.miss_distance_m}};
  // The largest excess of each limit (fraction of the limit, 0 = held) at the
  // optimizer's nodes and on the plant's flown samples between them.
  auto excess_json = [](const scp::PathExcess& e) {
    return nlohmann::json{{"heat_rate", e.heat_rate},
                          {"dynamic_pressure", e.dynamic_pressure},
                          {"normal_load", e.normal_load}};
  };
  j["limit_excess"] = {{"nodes", excess_json(v.node_excess)},
                       {"flown", excess_json(v.flown_excess)}};
  nlohmann::json history = nlohmann::json::array();
  for (const scp::IterationRecord& h : result.history) {
    history.push_back({{"iteration", h.iteration},
                       {"objective", h.objective},
                       {"merit", h.merit},
                       {"step_length", h.step_length},
                       {"trust_radius_scale", h.trust_radius_scale},
                       {"accepted", h.accepted},
                       {"max_change",
                        {{"altitude_m", h.max_change[0]},
                         {"longitude_deg", h.max_change[1]},
                         {"latitude_deg", h.max_change[2]},
                         {"speed_m_s", h.max_change[3]},
                         {"flight_path_deg", h.max_change[4]},
                         {"heading_deg", h.max_change[5]},
                         {"bank_deg", h.max_change[6]}}},
                       {"defect_max", h.defect_norm},
                       {"solver_status", h.solver_status},
                       {"solver_iterations", h.solver_iterations},
                       {"solver_time_s", h.solver_time_s}});
  }
  j["history"] = history;
  j["timing"] = {{"total_s", total_s},
                 {"optimization_s", result.total_time_s},
                 {"solver_s", result.solver_time_s},
                 {"socp_solves", result.socp_solves}};
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "optimization     {} ({}, {} intervals) after {} iterations, {:.2f} s\n",
        scp::ToString(result.status), scp::ToString(settings.algorithm), settings.intervals,
        result.iterations, result.total_time_s);
    if (!result.message.empty()) std::cout << "                 " << result.message << "\n";
    std::cout << fmt::format("objective        {} = {:.6g} {}\n", scp::ToString(settings.objective),
                             result.objective_value,
                             settings.objective == scp::Objective::kMinHeatLoad ? "J/m^2" : "m/s");
    std::cout << fmt::format(
        "optimizer final  t {:.2f} s ({}), h {:.1f} m, V {:.2f} m/s\n",
        v.optimized.flight.final_state.time_s, m.free_final_time() ? "free" : "fixed",
        v.optimized.flight.final_state.altitude_m, v.optimized.flight.final_state.speed_m_s);
    std::cout << fmt::format(
        "limit excess     nodes: heat {:.3f} %, q {:.3f} %, n {:.3f} %; flown (plant samples): "
        "heat {:.3f} %, q {:.3f} %, n {:.3f} %\n",
        100.0 * v.node_excess.heat_rate, 100.0 * v.node_excess.dynamic_pressure,
        100.0 * v.node_excess.normal_load, 100.0 * v.flown_excess.heat_rate,
        100.0 * v.flown_excess.dynamic_pressure, 100.0 * v.flown_excess.normal_load);
    std::cout << "--- the optimal bank history flown through the CVODE plant ---\n";
    std::cout << FlightText(m, v.propagated);
  }
  if (result.status == scp::ScpStatus::kSolverFailure) return kExitRuntimeFailure;
  // An optimum whose flight check did not fly is not verified: the figures
  // above end where the integrator stopped.
  if (!v.propagated.flight.ok()) {
    std::cerr << fmt::format(
        "corridor: optimize: the flight check failed: the CVODE plant stopped at t = {:.1f} s "
        "flying the optimal bank history ({}); the optimum is not verified\n",
        v.propagated.flight.final_state.time_s, v.propagated.flight.message);
    return kExitRuntimeFailure;
  }
  return kExitOk;
}

}  // namespace

void RegisterOptimize(CLI::App& app, Action& action) {
  auto args = std::make_shared<OptimizeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "optimize", "Optimize an entry trajectory by sequential convex programming and verify it");
  cmd->add_option("mission", args->mission_path, "Mission file (YAML)")->required();
  cmd->add_option("--objective", args->objective,
                  "min-final-speed | max-final-speed | min-heat-load")
      ->check(CLI::IsMember({"min-final-speed", "max-final-speed", "min-heat-load"}));
  cmd->add_option("--algorithm", args->algorithm, "basic | line-search | trust-region")
      ->check(CLI::IsMember({"basic", "line-search", "trust-region"}));
  cmd->add_option("--nodes", args->nodes, "Number of transcription intervals N (default 200)");
  cmd->add_option("--out", args->out_path, "Write /trajectory (optimized) and /propagated to HDF5");
  cmd->add_option("--export-socp", args->export_dir, "Write every SOCP subproblem as CBF here");
  cmd->add_flag("--json", args->json, "Print one JSON object on stdout");
  cmd->callback([args, &action]() { action = [args]() { return RunOptimize(*args); }; });
}

}  // namespace corridor::cli
