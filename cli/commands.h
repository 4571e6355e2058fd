#pragma once
// Command-line front end. Each subcommand registers itself on the CLI11 app
// and returns an exit code following the contract: 0 success, 1 a check or
// comparison failed, 2 bad usage or bad input (nothing written), 3 a
// run-time failure.

#include <CLI/CLI.hpp>

#include <functional>

namespace corridor::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitRuntimeFailure = 3;

// A subcommand's action, run after parsing. It returns the exit code; it may
// throw InputError (exit 2) or any other exception (exit 3).
using Action = std::function<int()>;

// Each Register* adds one subcommand to `app` and stores its action in `action`
// (called only when that subcommand was chosen).
void RegisterSimulate(CLI::App& app, Action& action);
void RegisterOptimize(CLI::App& app, Action& action);
void RegisterSocp(CLI::App& app, Action& action);
void RegisterRun(CLI::App& app, Action& action);
void RegisterRerun(CLI::App& app, Action& action);
void RegisterReport(CLI::App& app, Action& action);
void RegisterCheck(CLI::App& app, Action& action);
void RegisterCompare(CLI::App& app, Action& action);

int Main(int argc, char** argv);

}  // namespace corridor::cli
