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
  bool allow_incomplete = false;
};

int RunCheck(const CheckArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  // Validates the path before any work.
  OutputFile junit(
      args.junit_path, "--junit",
      {{args.store_path, "the campaign store"}, {args.criteria_path, "the criteria file"}});
  const reports::Criteria criteria = reports::LoadCriteria(args.criteria_path);
  const reports::Store store = reports::ReadStore(args.store_path);
  std::vector<reports::CriterionResult> results = reports::EvaluateCriteria(criteria, store);
  // A campaign that the sequential stopping rule ended with a decision is
  // finished by that rule, not interrupted: it gates like a complete store.
  const bool decided_early = store.stop_decision == "holds" || store.stop_decision == "fails";
  if (store.complete.has_value() && !*store.complete && !decided_early) {
    // A store whose campaign has not finished gates nothing by default.
    reports::CriterionResult r;
    r.criterion.name = "the store is complete";
    r.criterion.kind = reports::Criterion::Kind::kStatistic;
    r.criterion.metric = "complete";
    r.criterion.statistic = "attribute";
    r.measured = 0.0;
    r.bound = "= 1 (/@complete; allow 0 with --allow-incomplete)";
    r.passed = args.allow_incomplete;
    r.message =
        fmt::format("the store holds {} of {} planned trials and its campaign is not complete; {}",
                    store.trials(), store.trials_planned,
                    args.allow_incomplete ? "allowed by --allow-incomplete"
                                          : "finish it with 'corridor run ... --resume' or pass "
                                            "--allow-incomplete");
    results.insert(results.begin(), std::move(r));
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::size_t failed = 0;
  std::cout << fmt::format("store     {} ({} trials, {} failed)\ncriteria  {}\n\n", store.path,
                           store.trials(), store.Failed(), criteria.source);
  for (const reports::CriterionResult& r : results) {
    if (!r.passed) ++failed;
    std::cout << fmt::format("{}  {}\n      {}\n", r.passed ? "PASS" : "FAIL", r.criterion.name,
                             r.message);
  }
  std::cout << fmt::format("\n{} of {} criteria hold\n", results.size() - failed, results.size());
  if (junit.enabled()) {
    {
      std::ofstream out(junit.temporary_path(), std::ios::binary);
      reports::WriteJunit(out, criteria, store, results, elapsed);
      out.flush();
      if (!out) {
        throw std::runtime_error(
            fmt::format("cannot write the JUnit file '{}' (--junit)", junit.temporary_path()));
      }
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
  cmd->add_flag("--allow-incomplete", args->allow_incomplete,
                "Do not fail the gate because the store's campaign is incomplete");
  cmd->callback([args, &action]() { action = [args]() { return RunCheck(*args); }; });
}

}  // namespace corridor::cli
