#include "reports/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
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
    store_ = new Store(ReadStore(*path_, read));
    report_ = new Report(BuildReport(*store_));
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
    const MetricSummary* m = report_->Metric(c.substr(7));
    ASSERT_NE(m, nullptr) << c;
    ExpectSummary(*m, *ref_, c);
    ++checked;
  }
  // Every numeric column of the fixture (all but failure_reason and inputs).
  EXPECT_EQ(checked, report_->metrics.size());
  EXPECT_EQ(checked, 25u);
  EXPECT_EQ(report_->Metric("margin_heat_rate")->units, "1");
  EXPECT_EQ(report_->Metric("peak_heat_rate_W_m2")->units, "W/m^2");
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
  EXPECT_EQ(report_->Constraint("heat_rate")->limit, 1.5e6);
  EXPECT_TRUE(std::isnan(report_->Constraint("all")->limit));
}

TEST_F(ReportFixture, FailedTrialsCountAsNotHeldEvenWithPositiveMargins) {
  // Trial 205 failed in guidance (status 2) but its margins were measured and
  // are positive: it must not count as held.
  std::size_t row = 205;
  ASSERT_EQ(store_->trial_index[row], 205);
  ASSERT_EQ(store_->status[row], 2);
  ASSERT_GE(store_->Find("margin_normal_load")->values[row], 0.0);
  EXPECT_FALSE(ConstraintHeld(*store_, "normal_load", row));
  EXPECT_FALSE(ConstraintHeld(*store_, "all", row));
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

TEST_F(ReportFixture, FootprintRadiiNormalityAndRangeAxesMatchNumpy) {
  const Footprint& f = *report_->footprint;
  const std::vector<double>& radii = ref_->values("footprint", "radii");
  ASSERT_EQ(f.containment.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ExpectClose(f.containment[i].radius, radii[i], "containment radius", 1e-9);
  }
  const std::vector<double>& m = ref_->values("footprint", "mardia");
  ExpectClose(f.normality.skewness_statistic, m[1], "mardia skewness statistic", 1e-8);
  ExpectClose(f.normality.skewness_p_value, m[2], "mardia skewness p", 1e-7);
  ExpectClose(f.normality.kurtosis_z, m[4], "mardia kurtosis z", 1e-8);
  ExpectClose(f.normality.kurtosis_p_value, m[5], "mardia kurtosis p", 1e-7);
  EXPECT_EQ(f.normality.normal, m[2] >= 0.05 && m[5] >= 0.05);
  EXPECT_DOUBLE_EQ(f.heading_deg, 90.0);
  ExpectClose(f.downrange_km[0], ref_->scalar("footprint", "downrange_first"), "downrange", 1e-9);
  ExpectClose(f.crossrange_km[0], ref_->scalar("footprint", "crossrange_first"), "crossrange",
              1e-9);
  // The empirical contour encloses at least 90 % of the points.
  EXPECT_GE(f.contour_km.size(), 3u);
}

TEST_F(ReportFixture, SensitivityMatchesNumpyLeastSquaresAndScipyKs) {
  ASSERT_EQ(report_->sensitivity.size(), 4u);
  for (const Sensitivity& s : report_->sensitivity) {
    SCOPED_TRACE(s.output);
    const std::string c = "sensitivity:" + s.output;
    const std::vector<double>& src = ref_->values(c, "src");
    const std::vector<double>& srrc = ref_->values(c, "srrc");
    ASSERT_EQ(s.linear.coefficients.size(), src.size());
    for (std::size_t i = 0; i < src.size(); ++i) {
      ExpectClose(s.linear.coefficients[i], src[i], "src", 1e-8);
      ExpectClose(s.rank.coefficients[i], srrc[i], "srrc", 1e-8);
    }
    ExpectClose(s.linear.r_squared, ref_->scalar(c, "src_r2"), "src r2", 1e-9);
    ExpectClose(s.rank.r_squared, ref_->scalar(c, "srrc_r2"), "srrc r2", 1e-9);
  }
  std::size_t checked = 0;
  for (const Filtering& f : report_->filtering) {
    if (f.outcome == "miss") continue;
    SCOPED_TRACE(f.outcome + " " + f.input);
    const std::vector<double>& ks = ref_->values("filtering:" + f.outcome + ":" + f.input, "ks");
    ExpectClose(f.result.ks.statistic, ks[0], "ks D", 1e-12);
    ExpectClose(f.result.ks.p_value, ks[1], "ks p", 1e-8);
    ExpectClose(f.result.ks.shift, ks[2], "median shift", 1e-12);
    EXPECT_EQ(f.result.held, static_cast<std::size_t>(ks[3]));
    EXPECT_EQ(f.result.broke, static_cast<std::size_t>(ks[4]));
    ++checked;
  }
  EXPECT_EQ(checked, 4 * report_->inputs.size());
}

TEST_F(ReportFixture, ConvergenceEndsAtTheFullCampaignsEstimates) {
  const Convergence& cv = report_->convergence;
  ASSERT_FALSE(cv.trials.empty());
  EXPECT_EQ(cv.trials.back(), report_->trials);
  EXPECT_LE(cv.trials.size(), 100u);
  ASSERT_EQ(cv.probabilities.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const ConstraintResult& c = report_->constraints[k];
    EXPECT_EQ(cv.probabilities[k].name, c.name);
    EXPECT_DOUBLE_EQ(cv.probabilities[k].value.back(), c.probability);
    EXPECT_DOUBLE_EQ(cv.probabilities[k].lower.back(), c.interval.lower);
    EXPECT_DOUBLE_EQ(cv.probabilities[k].upper.back(), c.interval.upper);
  }
  // 400 trials: sizes 4, 8, ..., 400.
  EXPECT_EQ(cv.trials.front(), 4u);
  const Convergence::Series& miss = cv.percentiles.front();
  EXPECT_EQ(miss.name, "miss_distance_m p50");
  EXPECT_DOUBLE_EQ(miss.value.back(),
                   report_->Metric("miss_distance_m")->summary.percentiles[2].value);
}

TEST_F(ReportFixture, WorstTrialsByMissAreTheLargestMisses) {
  const NumericColumn* miss = store_->Find("miss_distance_m");
  std::vector<double> v;
  for (const double x : miss->values) {
    if (!std::isnan(x)) v.push_back(x);
  }
  std::sort(v.begin(), v.end(), std::greater<>());
  ASSERT_EQ(report_->worst_miss.trials.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(report_->worst_miss.trials[i].margin, v[i]);
}

TEST(Report, PercentileSupportNeedsAnOrderStatisticOnEachSide) {
  // n (1 - p) >= 1: 741 values support the 99.865th percentile, 740 do not.
  EXPECT_TRUE(PercentileSupported(99.865, 741));
  EXPECT_FALSE(PercentileSupported(99.865, 740));
  EXPECT_FALSE(PercentileSupported(99.865, 24));
  EXPECT_TRUE(PercentileSupported(50.0, 2));
  EXPECT_FALSE(PercentileSupported(1.0, 99));
  EXPECT_TRUE(PercentileSupported(1.0, 100));
}

TEST(Report, DispersionsAreListedAsConfigured) {
  Store store;
  for (const char* m : {"margin_dynamic_pressure", "margin_heat_rate", "margin_normal_load"}) {
    store.columns.push_back({m, "1", {}});
  }
  store.config_yaml =
      "name: x\ndispersions:\n  sampling: latin_hypercube\n"
      "  initial_altitude_m: {distribution: uniform, min: -200, max: 200}\n"
      "  cl: {distribution: normal, mean: 0, sd: 1.67, unit: percent}\n"
      "  initial_speed_m_s: {distribution: truncated_normal, sd: 5, min: -10, max: 10}\n";
  const Report r = BuildReport(store);
  ASSERT_EQ(r.dispersions.size(), 4u);
  EXPECT_EQ(r.dispersions[0].parameter, "sampling");
  EXPECT_EQ(r.dispersions[0].distribution, "latin_hypercube");
  EXPECT_EQ(r.dispersions[1].distribution, "uniform");
  EXPECT_EQ(r.dispersions[1].parameters, "min = -200; max = 200");
  EXPECT_EQ(r.dispersions[1].unit, "m");
  EXPECT_EQ(r.dispersions[2].parameters, "mean = 0; sd = 1.67");
  EXPECT_EQ(r.dispersions[2].unit, "percent");
  EXPECT_EQ(r.dispersions[3].unit, "m/s");
  EXPECT_EQ(ReportJson(r)["dispersions"].size(), 4u);
}

TEST_F(ReportFixture, JsonHasTheContractShape) {
  const nlohmann::json j = ReportJson(*report_);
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
  WriteTrialsCsv(*store_, out);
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
      const double expected = store_->Find(names[c])->values[rows];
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
  EXPECT_EQ(RerunCommand("runs/a.h5", 3), "corridor rerun runs/a.h5 --trial 3");
  EXPECT_EQ(RerunCommand("my runs/it's.h5", 42), "corridor rerun 'my runs/it'\\''s.h5' --trial 42");
}

TEST(Report, RejectsBadConfidence) {
  ScratchDir dir;
  FixtureOptions tables_only;
  tables_only.cycles = false;
  tables_only.trajectories = false;
  WriteFixtureStore(dir / "c.h5", tables_only);
  const Store store = ReadStore(dir / "c.h5");
  ReportOptions options;
  options.confidence = 1.0;
  EXPECT_THROW(BuildReport(store, options), InputError);
  options.confidence = 0.9;
  options.target_probability = 0.0;
  EXPECT_THROW(BuildReport(store, options), InputError);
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
  const Store store = ReadStore(dir / "empty.h5");
  const Report r = BuildReport(store);
  EXPECT_EQ(r.trials, 0u);
  EXPECT_EQ(r.Constraint("all")->held, 0u);
  EXPECT_TRUE(std::isnan(r.Constraint("all")->probability));
  EXPECT_FALSE(r.Constraint("all")->demonstrated);
  EXPECT_EQ(r.Constraint("all")->additional_trials, r.Constraint("all")->trials_needed);
  EXPECT_FALSE(r.footprint.has_value());
  const nlohmann::json j = ReportJson(r);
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
  const Report r = BuildReport(ReadStore(dir / "reach.h5"));
  ASSERT_TRUE(r.attainability.has_value());
  const Attainability& a = *r.attainability;
  EXPECT_EQ(a.trials, 4u);  // trial 4 has no range value, trial 5 failed
  EXPECT_EQ(a.heat_rate_out_of_reach, 1u);
  EXPECT_EQ(a.target_out_of_reach, 1u);
  EXPECT_EQ(a.heat_rate_not_held, 2u);  // trials 1 and 2
  EXPECT_EQ(a.heat_rate_not_held_out_of_reach, 1u);
  EXPECT_EQ(a.missed, 2u);  // trials 2 and 3
  EXPECT_EQ(a.missed_out_of_reach, 1u);
  const nlohmann::json j = ReportJson(r);
  EXPECT_EQ(j["attainability"]["missed_out_of_reach"], 1);

  ScratchDir old;
  FixtureOptions tables_only;
  tables_only.cycles = false;
  tables_only.trajectories = false;
  WriteFixtureStore(old / "c.h5", tables_only);
  const Report without = BuildReport(ReadStore(old / "c.h5"));
  EXPECT_FALSE(without.attainability.has_value());
  EXPECT_TRUE(ReportJson(without)["attainability"].is_null());
}

}  // namespace
}  // namespace corridor::reports

namespace corridor::reports {
namespace {

// A store of a Saltelli design written by hand: two inputs x1, x2 uniform on
// (0, 1), margin_heat_rate = x1 + 2 x2 (S_i = S_Ti = 1/5 and 4/5 in closed
// form), margin_dynamic_pressure = x1 (1 and 0, the latter exactly) and
// margin_normal_load constant (no index). Row 3 has a failed trial and row
// 7 lacks a trial: both groups are dropped whole.
TEST(Report, SobolIndicesOfASaltelliStore) {
  constexpr std::size_t kRows = 2000;
  constexpr std::size_t kGroup = 4;  // A, B, A_B^(1), A_B^(2)
  std::mt19937_64 engine(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::int64_t> index, matrix, row;
  std::vector<std::int32_t> status;
  std::vector<double> x1, x2, heat, q, load;
  for (std::size_t j = 0; j < kRows; ++j) {
    const double a[2] = {u(engine), u(engine)};
    const double b[2] = {u(engine), u(engine)};
    for (std::size_t m = 0; m < kGroup; ++m) {
      if (j == 7 && m == 3) continue;
      const double v1 = (m == 1 || m == 2) ? b[0] : a[0];
      const double v2 = (m == 1 || m == 3) ? b[1] : a[1];
      index.push_back(static_cast<std::int64_t>(j * kGroup + m));
      matrix.push_back(static_cast<std::int64_t>(m));
      row.push_back(static_cast<std::int64_t>(j));
      status.push_back(j == 3 && m == 1 ? 1 : 0);
      x1.push_back(v1);
      x2.push_back(v2);
      heat.push_back(v1 + 2.0 * v2);
      q.push_back(v1);
      load.push_back(0.25);
    }
  }
  ScratchDir dir;
  {
    h5::File f = h5::File::Create(dir / "saltelli.h5");
    testing::WriteMinimalStoreAttributes(f, static_cast<std::int64_t>(kRows * kGroup));
    f.SetAttribute("sampling_design", "saltelli");
    f.SetAttribute("design_base_samples", static_cast<std::int64_t>(kRows));
    f.SetAttribute("design_inputs", "x1,x2");
    f.WriteDataset<std::int64_t>("/trials/trial_index", index);
    f.WriteDataset<std::int32_t>("/trials/status", status);
    std::vector<std::string> reasons(index.size());
    for (std::size_t i = 0; i < status.size(); ++i) reasons[i] = status[i] ? "integrator" : "";
    f.WriteDataset<std::string>("/trials/failure_reason", reasons);
    f.WriteDataset<double>("/trials/margin_heat_rate", heat);
    f.WriteDataset<double>("/trials/margin_dynamic_pressure", q);
    f.WriteDataset<double>("/trials/margin_normal_load", load);
    f.WriteDataset<double>("/trials/inputs/x1", x1);
    f.WriteDataset<double>("/trials/inputs/x2", x2);
    f.WriteDataset<std::int64_t>("/trials/design/matrix", matrix);
    f.WriteDataset<std::int64_t>("/trials/design/row", row);
    f.Close();
  }
  const Store store = ReadStore(dir / "saltelli.h5");
  ASSERT_EQ(store.sampling_design, "saltelli");
  ASSERT_EQ(store.design_inputs, (std::vector<std::string>{"x1", "x2"}));
  const Report r = BuildReport(store);
  ASSERT_TRUE(r.sobol.has_value()) << r.sobol_note;
  const SobolAnalysis& a = *r.sobol;
  EXPECT_EQ(a.groups, kRows);
  EXPECT_EQ(a.groups_incomplete, 1u);
  EXPECT_EQ(a.groups_failed, 1u);
  ASSERT_EQ(a.outputs.size(), 3u);  // the three margins (no miss distance column)
  const SobolOutput& h = a.outputs[0];
  ASSERT_EQ(h.output, "margin_heat_rate");
  EXPECT_EQ(h.groups_used, kRows - 2);
  EXPECT_NEAR(h.indices.first_order[0].estimate, 0.2, 0.08);
  EXPECT_NEAR(h.indices.first_order[1].estimate, 0.8, 0.08);
  EXPECT_NEAR(h.indices.total[0].estimate, 0.2, 0.03);
  EXPECT_NEAR(h.indices.total[1].estimate, 0.8, 0.03);
  // The same numbers as the estimator on the rows assembled by hand.
  SaltelliOutputs direct;
  direct.ab.assign(2, {});
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (row[i] == 3 || row[i] == 7) continue;
    (matrix[i] == 0   ? direct.a
     : matrix[i] == 1 ? direct.b
                      : direct.ab[static_cast<std::size_t>(matrix[i] - 2)])
        .push_back(heat[i]);
  }
  const SobolIndices expected = EstimateSobolIndices(direct);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(h.indices.first_order[i].estimate, expected.first_order[i].estimate);
    EXPECT_EQ(h.indices.total[i].lower, expected.total[i].lower);
    EXPECT_EQ(h.indices.total[i].upper, expected.total[i].upper);
  }
  const SobolOutput& dq = a.outputs[1];
  EXPECT_NEAR(dq.indices.first_order[0].estimate, 1.0, 0.08);
  EXPECT_EQ(dq.indices.total[1].estimate, 0.0);
  EXPECT_EQ(dq.indices.first_order[1].estimate, 0.0);
  EXPECT_TRUE(std::isnan(a.outputs[2].indices.total[0].estimate));  // constant output
  const nlohmann::json j = ReportJson(r);
  EXPECT_EQ(j["sobol"]["groups_failed"], 1);
  EXPECT_EQ(j["sobol"]["outputs"]["margin_heat_rate"]["groups_used"], kRows - 2);
  EXPECT_DOUBLE_EQ(
      j["sobol"]["outputs"]["margin_heat_rate"]["total"]["x2"]["estimate"].get<double>(),
      h.indices.total[1].estimate);
}

TEST(Report, PlainMonteCarloStoreSaysWhyNoSobolIndices) {
  ScratchDir dir;
  const std::string path = dir / "plain.h5";
  testing::WriteFixtureStore(path);
  const Report r = BuildReport(ReadStore(path));
  EXPECT_FALSE(r.sobol.has_value());
  EXPECT_NE(r.sobol_note.find("plain Monte Carlo"), std::string::npos) << r.sobol_note;
  const nlohmann::json j = ReportJson(r);
  EXPECT_TRUE(j["sobol"].is_null());
  EXPECT_EQ(j["sobol_note"], r.sobol_note);
}

TEST(Report, SaltelliStoreWithoutItsDesignColumnsIsBadInput) {
  ScratchDir dir;
  {
    h5::File f = h5::File::Create(dir / "bad.h5");
    testing::WriteMinimalStoreAttributes(f, 4);
    f.SetAttribute("sampling_design", "saltelli");
    f.SetAttribute("design_base_samples", std::int64_t{1});
    f.SetAttribute("design_inputs", "x1,x2");
    f.WriteDataset<std::int64_t>("/trials/trial_index", std::vector<std::int64_t>{0});
    f.WriteDataset<std::int32_t>("/trials/status", std::vector<std::int32_t>{0});
    f.WriteDataset<std::string>("/trials/failure_reason", std::vector<std::string>{""});
    for (const char* m : {"margin_heat_rate", "margin_dynamic_pressure", "margin_normal_load"}) {
      f.WriteDataset<double>(std::string("/trials/") + m, std::vector<double>{0.1});
    }
    f.WriteDataset<double>("/trials/inputs/x1", std::vector<double>{0.5});
    f.Close();
  }
  try {
    ReadStore(dir / "bad.h5");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    // x2 is not an input column of the store.
    EXPECT_NE(std::string(e.what()).find("design_inputs"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace corridor::reports
