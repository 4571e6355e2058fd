#include "reports/report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "core/common/error.h"
#include "reports/store_reader.h"
#include "tests/reports/reference_data.h"
#include "tests/reports/store_fixture.h"

namespace corridor::reports {
namespace {

using testing::FixtureOptions;
using testing::FixtureTable;
using testing::ReferenceData;
using testing::ScratchDir;
using testing::WriteFixtureStore;

void ExpectClose(double got, double expected, const std::string& what, double rel = 1e-10) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(got)) << what;
    return;
  }
  EXPECT_NEAR(got, expected, rel * std::abs(expected) + 1e-12) << what;
}

class ReportFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    path_ = new std::string(*dir_ / "campaign.h5");
    WriteFixtureStore(*path_);
    ReadOptions read;
    read.trajectories = true;
    store_ = new Store(read_store(*path_, read));
    report_ = new Report(build_report(*store_));
    ref_ = new ReferenceData("report_expected.csv");
  }
  static void TearDownTestSuite() {
    delete ref_;
    delete report_;
    delete store_;
    delete path_;
    delete dir_;
  }
  static ScratchDir* dir_;
  static std::string* path_;
  static Store* store_;
  static Report* report_;
  static ReferenceData* ref_;
};

ScratchDir* ReportFixture::dir_ = nullptr;
std::string* ReportFixture::path_ = nullptr;
Store* ReportFixture::store_ = nullptr;
Report* ReportFixture::report_ = nullptr;
ReferenceData* ReportFixture::ref_ = nullptr;

void ExpectSummary(const MetricSummary& m, const ReferenceData& ref, const std::string& c) {
  EXPECT_EQ(m.summary.count, ref.count(c, "count")) << c;
  EXPECT_EQ(m.summary.nan_count, ref.count(c, "nan_count")) << c;
  ExpectClose(m.summary.mean, ref.scalar(c, "mean"), c + " mean");
  ExpectClose(m.summary.std, ref.scalar(c, "std"), c + " std", 1e-9);
  ExpectClose(m.summary.min, ref.scalar(c, "min"), c + " min");
  ExpectClose(m.summary.max, ref.scalar(c, "max"), c + " max");
  const std::vector<double>& p = ref.values(c, "percentiles");
  ASSERT_EQ(m.summary.percentiles.size(), p.size()) << c;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(m.summary.percentiles[i].percent, kReportPercentiles[i]);
    ExpectClose(m.summary.percentiles[i].value, p[i], c + " percentile");
  }
}

TEST_F(ReportFixture, EveryNumericTrialColumnIsSummarizedAsNumpyDoes) {
  std::size_t checked = 0;
  for (const std::string& c : ref_->cases()) {
    if (c.rfind("metric:", 0) != 0) continue;
    const MetricSummary* m = report_->metric(c.substr(7));
    ASSERT_NE(m, nullptr) << c;
    ExpectSummary(*m, *ref_, c);
    ++checked;
  }
  // Every numeric column of the fixture (all but failure_reason and inputs).
  EXPECT_EQ(checked, report_->metrics.size());
  EXPECT_EQ(checked, 25u);
  EXPECT_EQ(report_->metric("margin_heat_rate")->units, "1");
  EXPECT_EQ(report_->metric("peak_heat_rate_W_m2")->units, "W/m^2");
}

TEST_F(ReportFixture, InputsAndCyclesAreSummarized) {
  ASSERT_EQ(report_->inputs.size(), 4u);
  for (const MetricSummary& m : report_->inputs) ExpectSummary(m, *ref_, "input:" + m.name);
  ASSERT_EQ(report_->cycles.size(), 8u);
  for (const MetricSummary& m : report_->cycles) ExpectSummary(m, *ref_, "cycles:" + m.name);
}

TEST_F(ReportFixture, ConstraintsMatchScipyClopperPearson) {
  ASSERT_EQ(report_->constraints.size(), 4u);
  EXPECT_EQ(report_->trials, 400u);
  EXPECT_EQ(report_->failed, 7u);
  for (const ConstraintResult& k : report_->constraints) {
    const std::string c = "constraint:" + k.name;
    EXPECT_EQ(k.held, ref_->count(c, "held")) << c;
    EXPECT_EQ(k.trials, ref_->count(c, "trials")) << c;
    ExpectClose(k.probability, ref_->scalar(c, "probability"), c);
    ExpectClose(k.interval.lower, ref_->scalar(c, "lower"), c + " lower", 1e-9);
    ExpectClose(k.interval.upper, ref_->scalar(c, "upper"), c + " upper", 1e-9);
    ExpectClose(k.lower_one_sided, ref_->scalar(c, "lower_one_sided"), c + " one-sided", 1e-9);
    EXPECT_EQ(k.demonstrated, ref_->scalar(c, "demonstrated") != 0.0) << c;
    EXPECT_EQ(k.trials_needed_no_failures, ref_->count(c, "trials_needed_no_failures")) << c;
    EXPECT_EQ(k.trials_needed, ref_->count(c, "trials_needed")) << c;
    EXPECT_EQ(k.additional_trials, ref_->count(c, "additional_trials")) << c;
  }
  EXPECT_EQ(report_->constraint("heat_rate")->limit, 1.5e6);
  EXPECT_TRUE(std::isnan(report_->constraint("all")->limit));
}

TEST_F(ReportFixture, FailedTrialsCountAsNotHeldEvenWithPositiveMargins) {
  // Trial 205 failed in guidance (status 2) but its margins were measured and
  // are positive: it must not count as held.
  std::size_t row = 205;
  ASSERT_EQ(store_->trial_index[row], 205);
  ASSERT_EQ(store_->status[row], 2);
  ASSERT_GE(store_->find("margin_normal_load")->values[row], 0.0);
  EXPECT_FALSE(constraint_held(*store_, "normal_load", row));
  EXPECT_FALSE(constraint_held(*store_, "all", row));
}

TEST_F(ReportFixture, FailuresAreGroupedByReason) {
  ASSERT_EQ(report_->failures.size(), 3u);
  for (std::size_t j = 0; j < report_->failures.size(); ++j) {
    const std::string c = "failure:" + std::to_string(j);
    const FailureGroup& g = report_->failures[j];
    EXPECT_EQ(g.status, static_cast<std::int64_t>(ref_->scalar(c, "status")));
    const std::vector<double>& trials = ref_->values(c, "trials");
    ASSERT_EQ(g.trials.size(), trials.size());
    EXPECT_EQ(g.count, trials.size());
    for (std::size_t i = 0; i < trials.size(); ++i) {
      EXPECT_EQ(g.trials[i], static_cast<std::int64_t>(trials[i]));
    }
  }
  EXPECT_EQ(report_->failures[0].reason,
            "integrator failure: CVODE flag -4 (convergence test failed repeatedly)");
}

TEST_F(ReportFixture, WorstTrialsComeWithTheirRerunCommand) {
  ASSERT_EQ(report_->worst.size(), 3u);
  for (const WorstTrials& w : report_->worst) {
    const std::string c = "worst:" + w.margin;
    const std::vector<double>& trials = ref_->values(c, "trials");
    const std::vector<double>& margins = ref_->values(c, "margins");
    ASSERT_EQ(w.trials.size(), trials.size());
    for (std::size_t i = 0; i < trials.size(); ++i) {
      EXPECT_EQ(w.trials[i].trial_index, static_cast<std::int64_t>(trials[i])) << c;
      EXPECT_EQ(w.trials[i].margin, margins[i]) << c;
      EXPECT_EQ(w.trials[i].rerun_command,
                "corridor rerun " + *path_ + " --trial " + std::to_string(w.trials[i].trial_index));
    }
  }
}

TEST_F(ReportFixture, SpearmanOfMarginsWithInputsMatchesScipy) {
  ASSERT_EQ(report_->correlations.size(), 12u);
  for (const Correlation& k : report_->correlations) {
    const std::string c = "spearman:" + k.margin + ":" + k.input;
    ExpectClose(k.value.rho, ref_->scalar(c, "rho"), c, 1e-9);
    ExpectClose(k.value.p_value, ref_->scalar(c, "p_value"), c, 1e-6);
    EXPECT_EQ(k.value.count, ref_->count(c, "count")) << c;
  }
}

TEST_F(ReportFixture, FootprintEllipseMatchesNumpy) {
  ASSERT_TRUE(report_->footprint.has_value());
  const Footprint& f = *report_->footprint;
  EXPECT_TRUE(f.has_target);
  EXPECT_EQ(f.count, ref_->count("footprint", "count"));
  const std::vector<double>& mean = ref_->values("footprint", "mean");
  ExpectClose(f.mean_east_km, mean[0], "mean east", 1e-9);
  ExpectClose(f.mean_north_km, mean[1], "mean north", 1e-9);
  const std::vector<double>& cov = ref_->values("footprint", "cov");
  ExpectClose(f.cov_ee, cov[0], "cov ee", 1e-9);
  ExpectClose(f.cov_en, cov[1], "cov en", 1e-9);
  ExpectClose(f.cov_nn, cov[2], "cov nn", 1e-9);
  const std::vector<double>& axes = ref_->values("footprint", "semi_axes");
  ExpectClose(f.semi_major_km, axes[0], "major", 1e-9);
  ExpectClose(f.semi_minor_km, axes[1], "minor", 1e-9);
  EXPECT_NEAR(f.orientation_deg, ref_->scalar("footprint", "orientation_deg"), 1e-6);
}

TEST_F(ReportFixture, JsonHasTheContractShape) {
  const nlohmann::json j = report_json(*report_);
  EXPECT_EQ(j["trials"], 400);
  EXPECT_EQ(j["failed"], 7);
  EXPECT_EQ(j["confidence"], 0.95);
  const nlohmann::json& m = j["metrics"]["margin_heat_rate"];
  for (const char* key : {"count", "mean", "std", "min", "max", "percentiles"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  for (const char* key : {"1", "5", "50", "95", "99", "99.865"}) {
    EXPECT_TRUE(m["percentiles"].contains(key)) << key;
  }
  EXPECT_EQ(m["percentiles"].size(), 6u);
  for (const char* c : {"heat_rate", "dynamic_pressure", "normal_load", "all"}) {
    const nlohmann::json& k = j["constraints"][c];
    for (const char* key : {"held", "trials", "probability", "lower", "upper"}) {
      EXPECT_TRUE(k.contains(key)) << c << "." << key;
    }
  }
  EXPECT_EQ(j["constraints"]["heat_rate"]["held"], 347);
  EXPECT_EQ(j["metrics"].size(), report_->metrics.size());
  // Extras.
  EXPECT_EQ(j["worst_trials"]["margin_heat_rate"].size(), 10u);
  EXPECT_EQ(j["correlations"]["margin_heat_rate"].size(), 4u);
  EXPECT_TRUE(j["footprint"].is_object());
  EXPECT_EQ(j["failures"].size(), 3u);
  // A metric with NaNs reports them.
  EXPECT_EQ(j["metrics"]["miss_distance_m"]["nan_count"], 7);
}

TEST_F(ReportFixture, CsvRoundTripsEveryValue) {
  std::ostringstream out;
  write_trials_csv(*store_, out);
  std::istringstream in(out.str());
  std::string header;
  std::getline(in, header);
  const std::vector<std::string> names = FixtureTable::Split(header);
  EXPECT_EQ(names[0], "trial_index");
  EXPECT_EQ(names[1], "status");
  EXPECT_EQ(names[2], "failure_reason");
  EXPECT_EQ(names.back(), "inputs/initial_altitude_m");
  std::string line;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = FixtureTable::Split(line);
    ASSERT_EQ(cells.size(), names.size());
    for (std::size_t c = 3; c < names.size(); ++c) {
      const double expected = store_->find(names[c])->values[rows];
      const double got = std::strtod(cells[c].c_str(), nullptr);
      if (std::isnan(expected)) {
        EXPECT_EQ(cells[c], "nan");
      } else {
        EXPECT_EQ(got, expected) << names[c];
      }
    }
    EXPECT_EQ(cells[2], store_->failure_reason[rows]);
    ++rows;
  }
  EXPECT_EQ(rows, 400u);
}

TEST(Report, RerunCommandQuotesPathsForTheShell) {
  EXPECT_EQ(rerun_command("runs/a.h5", 3), "corridor rerun runs/a.h5 --trial 3");
  EXPECT_EQ(rerun_command("my runs/it's.h5", 42),
            "corridor rerun 'my runs/it'\\''s.h5' --trial 42");
}

TEST(Report, RejectsBadConfidence) {
  ScratchDir dir;
  FixtureOptions tables_only;
  tables_only.cycles = false;
  tables_only.trajectories = false;
  WriteFixtureStore(dir / "c.h5", tables_only);
  const Store store = read_store(dir / "c.h5");
  ReportOptions options;
  options.confidence = 1.0;
  EXPECT_THROW(build_report(store, options), InputError);
  options.confidence = 0.9;
  options.target_probability = 0.0;
  EXPECT_THROW(build_report(store, options), InputError);
}

}  // namespace
}  // namespace corridor::reports

namespace corridor::reports {
namespace {

// A store with the required parts and no trial at all (a campaign that has
// just started) still gives a report: counts are 0 and statistics NaN.
TEST(Report, EmptyStoreGivesAReportWithoutNumbers) {
  ScratchDir dir;
  {
    h5::File f = h5::File::Create(dir / "empty.h5");
    testing::WriteMinimalStoreAttributes(f, 10);
    f.WriteDataset<std::int64_t>("/trials/trial_index", std::vector<std::int64_t>{});
    f.WriteDataset<std::int32_t>("/trials/status", std::vector<std::int32_t>{});
    f.WriteDataset<std::string>("/trials/failure_reason", std::vector<std::string>{});
    for (const char* m : {"margin_heat_rate", "margin_dynamic_pressure", "margin_normal_load"}) {
      f.WriteDataset<double>(std::string("/trials/") + m, std::vector<double>{});
    }
    f.Close();
  }
  const Store store = read_store(dir / "empty.h5");
  const Report r = build_report(store);
  EXPECT_EQ(r.trials, 0u);
  EXPECT_EQ(r.constraint("all")->held, 0u);
  EXPECT_TRUE(std::isnan(r.constraint("all")->probability));
  EXPECT_FALSE(r.constraint("all")->demonstrated);
  EXPECT_EQ(r.constraint("all")->additional_trials, r.constraint("all")->trials_needed);
  EXPECT_FALSE(r.footprint.has_value());
  const nlohmann::json j = report_json(r);
  EXPECT_TRUE(j["constraints"]["all"]["probability"].is_null());
  EXPECT_EQ(j["metrics"]["margin_heat_rate"]["count"], 0);
}

}  // namespace
}  // namespace corridor::reports

namespace corridor::reports {
namespace {

// Six trials with hand-set margins, misses and lift-up bounds; the counts
// follow by inspection. The fixture store has no lift-up columns (it mimics
// stores written before them), so its report has no attainability block.
TEST(Report, AttainabilityCountsTrialsOutOfReach) {
  ScratchDir dir;
  {
    h5::File f = h5::File::Create(dir / "reach.h5");
    testing::WriteMinimalStoreAttributes(f, 6);
    f.WriteDataset<std::int64_t>("/trials/trial_index",
                                 std::vector<std::int64_t>{0, 1, 2, 3, 4, 5});
    // Trial 5 failed: it is left out of every count.
    f.WriteDataset<std::int32_t>("/trials/status", std::vector<std::int32_t>{0, 0, 0, 0, 0, 1});
    f.WriteDataset<std::string>("/trials/failure_reason",
                                std::vector<std::string>{"", "", "", "", "", "integrator"});
    f.WriteDataset<double>("/trials/margin_heat_rate",
                           std::vector<double>{0.01, -0.02, -0.05, 0.003, -0.01, -0.5});
    f.WriteDataset<double>("/trials/margin_dynamic_pressure", std::vector<double>(6, 0.1));
    f.WriteDataset<double>("/trials/margin_normal_load", std::vector<double>(6, 0.1));
    f.WriteDataset<double>("/trials/miss_distance_m",
                           std::vector<double>{500.0, 2e3, 300e3, 15e3, 8e3, 900e3});
    f.WriteDataset<double>("/trials/lift_up_margin_heat_rate",
                           std::vector<double>{0.004, 0.001, -0.03, 0.004, -0.002, -0.04});
    f.WriteDataset<double>("/trials/lift_up_range_margin_m",
                           std::vector<double>{300e3, 250e3, -200e3, 50e3, std::nan(""), -1e3});
    f.Close();
  }
  const Report r = build_report(read_store(dir / "reach.h5"));
  ASSERT_TRUE(r.attainability.has_value());
  const Attainability& a = *r.attainability;
  EXPECT_EQ(a.trials, 4u);  // trial 4 has no range value, trial 5 failed
  EXPECT_EQ(a.heat_rate_out_of_reach, 1u);
  EXPECT_EQ(a.target_out_of_reach, 1u);
  EXPECT_EQ(a.heat_rate_not_held, 2u);  // trials 1 and 2
  EXPECT_EQ(a.heat_rate_not_held_out_of_reach, 1u);
  EXPECT_EQ(a.missed, 2u);  // trials 2 and 3
  EXPECT_EQ(a.missed_out_of_reach, 1u);
  const nlohmann::json j = report_json(r);
  EXPECT_EQ(j["attainability"]["missed_out_of_reach"], 1);

  ScratchDir old;
  FixtureOptions tables_only;
  tables_only.cycles = false;
  tables_only.trajectories = false;
  WriteFixtureStore(old / "c.h5", tables_only);
  const Report without = build_report(read_store(old / "c.h5"));
  EXPECT_FALSE(without.attainability.has_value());
  EXPECT_TRUE(report_json(without)["attainability"].is_null());
}

}  // namespace
}  // namespace corridor::reports
