// corridor check: gate a campaign store on criteria (for CI).
#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/output.h"
#include "core/common/error.h"
#include "reports/criteria.h"
#include "reports/store_reader.h"

namespace corridor::cli {
namespace {

struct CheckArgs {
  std::string store_path;
  std::string criteria_path;
  std::string junit_path;
};

int RunCheck(const CheckArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  OutputFile junit(args.junit_path);  // validates the path before any work
  const reports::Criteria criteria = reports::load_criteria(args.criteria_path);
  const reports::Store store = reports::read_store(args.store_path);
  const std::vector<reports::CriterionResult> results = reports::evaluate_criteria(criteria, store);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::size_t failed = 0;
  std::cout << fmt::format("store     {} ({} trials, {} failed)\ncriteria  {}\n\n", store.path,
                           store.trials(), store.failed(), criteria.source);
  for (const reports::CriterionResult& r : results) {
    if (!r.passed) ++failed;
    std::cout << fmt::format("{}  {}\n      {}\n", r.passed ? "PASS" : "FAIL", r.criterion.name,
                             r.message);
  }
  std::cout << fmt::format("\n{} of {} criteria hold\n", results.size() - failed, results.size());
  if (junit.enabled()) {
    {
      std::ofstream out(junit.temporary_path(), std::ios::binary);
      reports::write_junit(out, criteria, store, results, elapsed);
      out.flush();
      if (!out) throw std::runtime_error("cannot write " + junit.temporary_path());
    }
    junit.Commit();
  }
  return failed == 0 ? kExitOk : kExitCheckFailed;
}

}  // namespace

void RegisterCheck(CLI::App& app, Action& action) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd =
      app.add_subcommand("check", "Check a campaign store against criteria (exit 1 if one fails)");
  cmd->add_option("campaign", args->store_path, "Campaign store (HDF5)")->required();
  cmd->add_option("--criteria", args->criteria_path, "Criteria file (YAML)")->required();
  cmd->add_option("--junit", args->junit_path, "Write the results as JUnit XML to this file");
  cmd->callback([args, &action]() { action = [args]() { return RunCheck(*args); }; });
}

}  // namespace corridor::cli
