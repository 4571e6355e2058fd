#include "cli/commands.h"

namespace corridor::cli {

void RegisterSimulate(CLI::App& app, Action& action) {
  CLI::App* cmd = app.add_subcommand("simulate", "Fly one entry trajectory through the CVODE plant");
  cmd->callback([&action]() { action = []() { return kExitOk; }; });
}

}  // namespace corridor::cli
