// corridor report: statistics, plots and tables of a campaign store.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <system_error>

#include "cli/commands.h"
#include "cli/output.h"
#include "core/common/error.h"
#include "core/common/files.h"
#include "reports/html.h"
#include "reports/plots.h"
#include "reports/report.h"
#include "reports/store_reader.h"

namespace corridor::cli {
namespace {

namespace fs = std::filesystem;

// The largest --worst: more rows than any report reader wants.
constexpr long long kMaxWorst = 100000;

struct ReportArgs {
  std::string store_path;
  std::string out_dir;
  bool json = false;
  double confidence = 0.95;
  double target = 0.9973;
  long long worst = 10;
};

std::string Pct(double p) { return fmt::format("{:.4f} %", 100.0 * p); }

// The short text summary printed when --json is not given.
void PrintSummary(const reports::Report& r) {
  std::cout << fmt::format("store        {}\ntrials       {} stored of {} planned, {} failed\n",
                           r.store_path, r.trials, r.trials_planned, r.failed);
  std::cout << fmt::format("\n{:<18} {:>8} {:>8} {:>12} {:>26} {:>14} {:>12}\n", "constraint",
                           "held", "trials", "P(held)",
                           fmt::format("{} % interval", 100.0 * r.options.confidence),
                           "demonstrated", "more trials");
  for (const reports::ConstraintResult& c : r.constraints) {
    std::cout << fmt::format("{:<18} {:>8} {:>8} {:>12} {:>26} {:>14} {:>12}\n", c.name, c.held,
                             c.trials, Pct(c.probability),
                             fmt::format("[{}, {}]", Pct(c.interval.lower), Pct(c.interval.upper)),
                             c.demonstrated ? "yes" : "no", c.additional_trials);
  }
  std::cout << fmt::format("\n(demonstrated: one-sided {} % lower bound >= {})\n",
                           100.0 * r.options.confidence, r.options.target_probability);
  if (r.attainability) {
    const reports::Attainability& a = *r.attainability;
    std::cout << fmt::format(
        "\nout of reach at full lift up ({} trials): heat-rate limit in {}, target in {}\n"
        "  heat rate not held in {}, of which {} out of reach; missed by > {:.0f} km in {}, of "
        "which {} out of reach\n",
        a.trials, a.heat_rate_out_of_reach, a.target_out_of_reach, a.heat_rate_not_held,
        a.heat_rate_not_held_out_of_reach, a.miss_threshold_m / 1e3, a.missed,
        a.missed_out_of_reach);
  }
  if (!r.failures.empty()) {
    std::cout << "\nfailures\n";
    for (const reports::FailureGroup& g : r.failures) {
      std::cout << fmt::format("  status {:<3} {:>6}  {}\n", g.status, g.count, g.reason);
    }
  }
  for (const reports::WorstTrials& w : r.worst) {
    if (w.trials.empty()) continue;
    const reports::WorstTrial& t = w.trials.front();
    std::cout << fmt::format("\nworst {:<24} {:.6g} (trial {}): {}", w.margin, t.margin,
                             t.trial_index, t.rerun_command);
  }
  std::cout << "\n";
}

int RunReport(const ReportArgs& args) {
  if (!(args.confidence > 0.0 && args.confidence < 1.0)) {
    throw InputError("command line", 0, "--confidence",
                     "expected a confidence strictly between 0 and 1 (for example 0.95)");
  }
  if (!(args.target > 0.0 && args.target < 1.0)) {
    throw InputError("command line", 0, "--target",
                     "expected a probability strictly between 0 and 1 (for example 0.9973)");
  }
  if (args.worst < 0 || args.worst > kMaxWorst) {
    throw InputError("command line", 0, "--worst",
                     fmt::format("expected a count in [0, {}], got {}", kMaxWorst, args.worst));
  }
  // Check the output directory (or its parent) before any work.
  if (!args.out_dir.empty()) CheckWritableOutputDirectory(args.out_dir, "--out");
  reports::ReadOptions read;
  read.trajectories = !args.out_dir.empty();
  const reports::Store store = reports::read_store(args.store_path, read);
  reports::ReportOptions options;
  options.confidence = args.confidence;
  options.target_probability = args.target;
  options.worst_trials = static_cast<std::size_t>(args.worst);
  const reports::Report report = reports::build_report(store, options);
  const nlohmann::json json = reports::report_json(report);

  if (!args.out_dir.empty()) {
    std::error_code ec;
    fs::create_directory(args.out_dir, ec);
    if (!fs::is_directory(args.out_dir)) {
      throw std::runtime_error(
          fmt::format("cannot create the directory '{}': {}", args.out_dir, ec.message()));
    }
    const fs::path dir(args.out_dir);
    OutputFile html((dir / "report.html").string());
    OutputFile json_file((dir / "report.json").string());
    OutputFile csv((dir / "trials.csv").string());
    const reports::PlotSet plots = reports::render_plots(store, report);
    for (const std::string& note : plots.notes) std::cerr << "corridor report: " << note << "\n";
    auto write = [](const OutputFile& f, auto&& body) {
      std::ofstream out(f.temporary_path(), std::ios::binary);
      body(out);
      out.flush();
      if (!out) throw std::runtime_error("cannot write " + f.temporary_path());
    };
    write(html, [&](std::ostream& o) { o << reports::render_html(report, plots); });
    write(json_file, [&](std::ostream& o) { o << json.dump(2) << "\n"; });
    write(csv, [&](std::ostream& o) { reports::write_trials_csv(store, o); });
    html.Commit();
    json_file.Commit();
    csv.Commit();
    std::cerr << fmt::format(
        "corridor report: wrote {}/report.html, report.json, trials.csv ({} "
        "plots)\n",
        args.out_dir, plots.plots.size());
  }
  if (args.json) {
    std::cout << json.dump(2) << "\n";
  } else {
    PrintSummary(report);
  }
  return kExitOk;
}

}  // namespace

void RegisterReport(CLI::App& app, Action& action) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Statistics, plots and tables of a campaign store (HTML, JSON and CSV)");
  cmd->add_option("campaign", args->store_path, "Campaign store (HDF5)")->required();
  cmd->add_option("--out", args->out_dir,
                  "Write report.html, report.json and trials.csv into this directory");
  cmd->add_flag("--json", args->json, "Print report.json on stdout and nothing else");
  cmd->add_option("--confidence", args->confidence,
                  "Confidence of the Clopper-Pearson bounds and sample sizes (default 0.95)");
  cmd->add_option("--target", args->target,
                  "Probability each constraint should demonstrate (default 0.9973)");
  cmd->add_option("--worst", args->worst, "Worst trials listed per margin (default 10)");
  cmd->callback([args, &action]() { action = [args]() { return RunReport(*args); }; });
}

}  // namespace corridor::cli
