// `corridor socp FILE.cbf [--json] [--repeat R]`: solves a conic problem stored
// in the Conic Benchmark Format and prints the outcome.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.h"
#include "core/common/error.h"
#include "core/solver/cbf.h"
#include "core/solver/socp.h"

namespace corridor::cli {
namespace {

// The largest --repeat.
constexpr int kMaxRepeat = 1000000;

struct SocpOptions {
  std::string file;
  bool json = false;
  int repeat = 1;
};

int RunSocp(const SocpOptions& options) {
  if (options.repeat < 1 || options.repeat > kMaxRepeat) {
    throw InputError(
        "command line", 0, "--repeat",
        fmt::format("expected an integer in [1, {}], got {}", kMaxRepeat, options.repeat));
  }
  const socp::CbfModel model = socp::ReadCbfFile(options.file);
  const socp::StandardFormProgram program = socp::ToStandardForm(model);
  socp::Result result;
  double best_time_s = std::numeric_limits<double>::infinity();
  for (int run = 0; run < options.repeat; ++run) {
    // Timed: solver setup (equilibration, ordering, symbolic analysis) and solve.
    const auto start = std::chrono::steady_clock::now();
    socp::Solver solver(program.problem);
    result = solver.Solve();
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best_time_s = std::min(best_time_s, elapsed);
  }
  const double objective = program.objective_sign * result.objective;
  const int variables = static_cast<int>(program.problem.c.size());
  const int constraints = static_cast<int>(program.problem.A.rows() + program.problem.G.rows());
  if (options.json) {
    nlohmann::ordered_json out;  // keys in the documented order
    out["status"] = socp::ToString(result.status);
    // JSON has no infinity: infeasible problems report a null objective.
    if (std::isfinite(objective)) {
      out["objective"] = objective;
    } else {
      out["objective"] = nullptr;
    }
    out["iterations"] = result.iterations;
    out["primal_residual"] = result.primal_residual;
    out["dual_residual"] = result.dual_residual;
    out["gap"] = result.gap;
    out["solve_time_s"] = best_time_s;
    out["variables"] = variables;
    out["constraints"] = constraints;
    fmt::print("{}\n", out.dump());
  } else {
    fmt::print("file:            {}\n", options.file);
    fmt::print("size:            {} variables, {} equality rows, {} cone rows\n", variables,
               program.problem.A.rows(), program.problem.G.rows());
    fmt::print("status:          {}\n", socp::ToString(result.status));
    fmt::print("objective:       {:.10g} ({})\n", objective, model.maximize ? "MAX" : "MIN");
    fmt::print("iterations:      {}\n", result.iterations);
    fmt::print("primal residual: {:.3e}\n", result.primal_residual);
    fmt::print("dual residual:   {:.3e}\n", result.dual_residual);
    fmt::print("gap:             {:.3e}\n", result.gap);
    fmt::print("solve time:      {:.6f} s (setup included, best of {})\n", best_time_s,
               options.repeat);
  }
  return kExitOk;
}

}  // namespace

void RegisterSocp(CLI::App& app, Action& action) {
  auto options = std::make_shared<SocpOptions>();
  CLI::App* cmd = app.add_subcommand("socp", "Solve a conic problem stored in a CBF file");
  cmd->add_option("file", options->file, "Problem in the Conic Benchmark Format (.cbf)")
      ->required();
  cmd->add_flag("--json", options->json, "Print exactly one JSON object on stdout");
  cmd->add_option("--repeat", options->repeat,
                  "Solve R times and report the minimum time (setup included)");
  cmd->callback([&action, options]() { action = [options]() { return RunSocp(*options); }; });
}

}  // namespace corridor::cli
