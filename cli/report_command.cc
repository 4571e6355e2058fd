// corridor report: statistics, plots and tables of a campaign store.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <system_error>

#include "cli/commands.h"
#include "cli/output.h"
#include "core/common/config_node.h"
#include "core/common/error.h"
#include "core/common/files.h"
#include "core/mission/mission.h"
#include "core/models/entry_dynamics.h"
#include "reports/compare.h"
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
  bool pdf = false;
  std::string baseline_path;  // --baseline: warn when its campaign differs
};

extern "C" char** environ;

// The heat-rate, dynamic-pressure and normal-load boundaries in the
// altitude-speed plane on the store's nominal mission models: at each speed,
// the altitude (found by bisection between 0 and 200 km, where each value
// decreases with altitude) at which the constraint reaches its limit. Empty,
// with a note on stderr, when the store has no mission text or it does not
// parse.
std::vector<reports::CorridorBoundary> Boundaries(const reports::Store& store) {
  std::vector<reports::CorridorBoundary> out;
  if (store.mission_yaml.empty()) return out;
  try {
    const ConfigNode root =
        ConfigNode::LoadString(store.mission_yaml, store.path + ":/@mission_yaml");
    const mission::Mission m =
        store.mission_files.empty()
            ? mission::ParseMission(root, store.mission_yaml)
            : mission::ParseMission(root, store.mission_yaml, &store.mission_files);
    const models::EntryModel model(m.model);
    const models::Scaling& scaling = model.scaling();
    double v_max = m.entry.speed_m_s;
    for (const reports::TrajectorySeries& t : store.trajectories) {
      for (const double v : t.speed_m_s) v_max = std::max(v_max, v);
    }
    struct Limit {
      const char* label;
      const char* unit;
      double limit;
      double models::PathValues::*value;
    };
    const Limit limits[] = {
        {"heat rate", "W/m^2", m.limits.heat_rate_W_m2, &models::PathValues::heat_rate_W_m2},
        {"dynamic pressure", "Pa", m.limits.dynamic_pressure_Pa,
         &models::PathValues::dynamic_pressure_Pa},
        {"normal load", "g", m.limits.normal_load_g, &models::PathValues::normal_load_g}};
    for (const Limit& l : limits) {
      reports::CorridorBoundary b;
      b.name = fmt::format("{} limit {:.4g} {}", l.label, l.limit, l.unit);
      auto value = [&](double altitude_m, double speed_m_s) {
        models::Vector7 x = models::Vector7::Zero();
        x(models::kR) = scaling.RadiusFromAltitude(altitude_m);
        x(models::kV) = scaling.SpeedToScaled(speed_m_s);
        return model.Path(x).*l.value;
      };
      for (int k = 0; k <= 300; ++k) {
        const double v = 300.0 + (1.02 * v_max - 300.0) * k / 300.0;
        double lo = 0.0;
        double hi = 200e3;
        double h = std::nan("");
        if (value(lo, v) >= l.limit && value(hi, v) <= l.limit) {
          for (int i = 0; i < 60; ++i) {
            const double mid = 0.5 * (lo + hi);
            (value(mid, v) >= l.limit ? lo : hi) = mid;
          }
          h = 0.5 * (lo + hi);
        }
        b.speed_m_s.push_back(v);
        b.altitude_m.push_back(h);
      }
      out.push_back(std::move(b));
    }
  } catch (const std::exception& e) {
    std::cerr << "corridor report: corridor boundaries not drawn (the store's mission does not "
                 "load here: "
              << e.what() << ")\n";
    out.clear();
  }
  return out;
}

// The headless browser that prints the PDF: CORRIDOR_CHROMIUM, or the first
// of chromium, chromium-browser, google-chrome on PATH.
std::string FindChromium() {
  if (const char* env = std::getenv("CORRIDOR_CHROMIUM"); env && *env) return env;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    std::size_t start = 0;
    while (start <= dirs.size()) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      start = end + 1;
    }
  }
  return {};
}

// Prints report.html to pdf_path with headless Chromium, in a fresh profile
// directory that is removed afterwards. Throws std::runtime_error when the
// browser is missing or fails.
void PrintPdf(const fs::path& html, const std::string& pdf_path) {
  const std::string browser = FindChromium();
  if (browser.empty()) {
    throw std::runtime_error(
        "--pdf needs headless Chromium (Debian: chromium) on PATH or in CORRIDOR_CHROMIUM");
  }
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base && *base ? base : "/tmp") + "/corridor-chromium-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (::mkdtemp(buffer.data()) == nullptr) {
    throw std::runtime_error("--pdf: cannot create a temporary browser profile directory");
  }
  const std::string profile = buffer.data();
  std::vector<std::string> args = {browser,
                                   "--headless",
                                   "--no-sandbox",
                                   "--disable-gpu",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--disable-sync",
                                   "--no-first-run",
                                   "--disable-extensions",
                                   "--no-pdf-header-footer",
                                   "--user-data-dir=" + profile,
                                   "--print-to-pdf=" + pdf_path,
                                   "file://" + fs::absolute(html).string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, browser.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int wstatus = 0;
  if (rc == 0) {
    while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
    }
  }
  std::error_code ec;
  fs::remove_all(profile, ec);
  if (rc != 0) {
    throw std::runtime_error(fmt::format("--pdf: cannot run {}: {}", browser, std::strerror(rc)));
  }
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0 || !fs::exists(pdf_path) ||
      fs::file_size(pdf_path, ec) == 0) {
    throw std::runtime_error(fmt::format("--pdf: {} did not print {}", browser, pdf_path));
  }
}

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
  if (!r.worst_miss.trials.empty()) {
    const reports::WorstTrial& t = r.worst_miss.trials.front();
    std::cout << fmt::format("\nworst {:<24} {:.4g} km (trial {}): {}", "miss_distance_m",
                             t.margin / 1e3, t.trial_index, t.rerun_command);
  }
  if (r.sobol) {
    // Per output, the input with the largest total index.
    const reports::SobolAnalysis& a = *r.sobol;
    std::cout << fmt::format("\n\nSobol' indices (Saltelli design, {} of {} rows used)",
                             a.outputs.front().groups_used, a.groups);
    for (const reports::SobolOutput& o : a.outputs) {
      std::size_t top = 0;
      for (std::size_t i = 1; i < a.inputs.size(); ++i) {
        if (o.indices.total[i].estimate > o.indices.total[top].estimate) top = i;
      }
      std::cout << fmt::format("\n  {:<24} largest total index {} S_T = {:.3f}, S_1 = {:.3f}",
                               o.output, a.inputs[top], o.indices.total[top].estimate,
                               o.indices.first_order[top].estimate);
    }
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
  if (args.pdf && args.out_dir.empty()) {
    throw InputError("command line", 0, "--pdf",
                     "--out DIR: the PDF is printed from DIR/report.html");
  }
  reports::ReadOptions read;
  read.trajectories = !args.out_dir.empty();
  const reports::Store store = reports::ReadStore(args.store_path, read);
  reports::ReportOptions options;
  options.confidence = args.confidence;
  options.target_probability = args.target;
  options.worst_trials = static_cast<std::size_t>(args.worst);
  if (!args.baseline_path.empty()) {
    const reports::Store baseline = reports::ReadStore(args.baseline_path);
    for (const std::string& d : reports::CampaignDifferences(baseline, store)) {
      std::cerr << "corridor report: warning: " << args.store_path << " and " << args.baseline_path
                << " are not the same campaign: " << d << "\n";
    }
  }
  const reports::Report report = reports::BuildReport(store, options);
  const nlohmann::json json = reports::ReportJson(report);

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
    const reports::PlotSet plots = reports::RenderPlots(store, report, Boundaries(store));
    for (const std::string& note : plots.notes) std::cerr << "corridor report: " << note << "\n";
    auto write = [](const OutputFile& f, auto&& body) {
      std::ofstream out(f.temporary_path(), std::ios::binary);
      body(out);
      out.flush();
      if (!out) throw std::runtime_error("cannot write " + f.temporary_path());
    };
    write(html, [&](std::ostream& o) { o << reports::RenderHtml(report, plots); });
    write(json_file, [&](std::ostream& o) { o << json.dump(2) << "\n"; });
    write(csv, [&](std::ostream& o) { reports::WriteTrialsCsv(store, o); });
    html.Commit();
    json_file.Commit();
    csv.Commit();
    std::cerr << fmt::format(
        "corridor report: wrote {}/report.html, report.json, trials.csv ({} "
        "plots)\n",
        args.out_dir, plots.plots.size());
    if (args.pdf) {
      OutputFile pdf((dir / "report.pdf").string());
      PrintPdf(dir / "report.html", pdf.temporary_path());
      pdf.Commit();
      std::cerr << fmt::format("corridor report: wrote {}/report.pdf\n", args.out_dir);
    }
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
  cmd->add_option("--baseline", args->baseline_path,
                  "Warn on stderr when this store's campaign differs (guidance, mission, "
                  "dispersions)");
  cmd->add_flag("--pdf", args->pdf,
                "Also print report.pdf from report.html with headless Chromium (needs --out)");
  cmd->callback([args, &action]() { action = [args]() { return RunReport(*args); }; });
}

}  // namespace corridor::cli
