// corridor compare: is a candidate campaign significantly worse than a baseline?
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "core/common/error.h"
#include "reports/compare.h"
#include "reports/store_reader.h"

namespace corridor::cli {
namespace {

struct CompareArgs {
  std::string baseline_path;
  std::string candidate_path;
  bool json = false;
  double alpha = 0.05;
  bool same_campaign = false;
};

int RunCompare(const CompareArgs& args) {
  if (!(args.alpha > 0.0 && args.alpha < 1.0)) {
    throw InputError("command line", 0, "--alpha",
                     "expected a significance level strictly between 0 and 1 (for example 0.05)");
  }
  const reports::Store baseline = reports::ReadStore(args.baseline_path);
  const reports::Store candidate = reports::ReadStore(args.candidate_path);
  reports::CompareOptions options;
  options.alpha = args.alpha;
  if (args.same_campaign) {
    const std::vector<std::string> d = reports::CampaignDifferences(baseline, candidate);
    if (!d.empty()) {
      throw InputError(
          args.candidate_path, 0, "--same-campaign",
          fmt::format("the baseline's campaign ({}); {}", args.baseline_path, fmt::join(d, "; ")));
    }
  }
  const reports::Comparison c = reports::CompareStores(baseline, candidate, options);
  for (const std::string& d : c.differences) {
    std::cerr << "corridor compare: warning: not the same campaign: " << d << "\n";
  }
  if (args.json) {
    std::cout << reports::ComparisonJson(c).dump(2) << "\n";
  } else {
    std::cout << reports::ComparisonText(c);
  }
  return c.regressions == 0 ? kExitOk : kExitCheckFailed;
}

}  // namespace

void RegisterCompare(CLI::App& app, Action& action) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Compare a candidate campaign with a baseline (exit 1 on a significant regression)");
  cmd->add_option("baseline", args->baseline_path, "Baseline campaign store (HDF5)")->required();
  cmd->add_option("candidate", args->candidate_path, "Candidate campaign store (HDF5)")->required();
  cmd->add_flag("--json", args->json, "Print the comparison as one JSON object on stdout");
  cmd->add_option("--alpha", args->alpha,
                  "Family-wise significance level, Holm-corrected (default 0.05)");
  cmd->add_flag("--same-campaign", args->same_campaign,
                "Refuse (exit 2) when the stores differ in guidance, mission or dispersions "
                "(otherwise a warning)");
  cmd->callback([args, &action]() { action = [args]() { return RunCompare(*args); }; });
}

}  // namespace corridor::cli
