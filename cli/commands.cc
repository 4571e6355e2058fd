#include "cli/commands.h"

#include <fmt/format.h>

#include <exception>
#include <iostream>

#include "core/common/error.h"
#include "corridor/version.h"

namespace corridor::cli {

int Main(int argc, char** argv) {
  CLI::App app{
      "Corridor: Monte Carlo dispersion and robustness analysis for hypersonic entry "
      "guidance by convex optimization"};
  app.set_version_flag("--version", std::string("corridor ") + kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);

  Action action;
  RegisterOptimize(app, action);
  RegisterSimulate(app, action);
  RegisterSocp(app, action);
  RegisterRun(app, action);
  RegisterRerun(app, action);
  RegisterReport(app, action);
  RegisterCheck(app, action);
  RegisterCompare(app, action);

  // A first word that is neither an option nor a command is a misspelt
  // command; CLI11 would only say that a subcommand is required.
  std::string names;
  bool known = false;
  for (CLI::App* sub : app.get_subcommands({})) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    if (argc > 1 && sub->check_name(argv[1])) known = true;
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::cerr << fmt::format(
        "corridor: command line: unknown command '{}'; expected one of: {}\n"
        "Run 'corridor --help' for usage.\n",
        argv[1], names);
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "corridor: command line: " << e.what() << "\n"
              << "Run 'corridor --help' or 'corridor COMMAND --help' for usage.\n";
    return kExitBadInput;
  }
  try {
    return action ? action() : kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "corridor: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "corridor: run-time failure: " << e.what() << "\n";
    return kExitRuntimeFailure;
  }
}

}  // namespace corridor::cli
