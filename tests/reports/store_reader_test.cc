#include "reports/store_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/common/error.h"
#include "core/h5/h5.h"
#include "reports/plots.h"
#include "reports/report.h"
#include "tests/reports/store_fixture.h"

namespace corridor::reports {
namespace {

using testing::FixtureOptions;
using testing::ScratchDir;
using testing::WriteFixtureStore;

// The InputError that reading the store throws, or a failure.
InputError ReadError(const std::string& path) {
  try {
    ReadStore(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "reading " << path << " did not throw InputError";
  return InputError("", 0, "", "");
}

TEST(StoreReader, LoadsEverySchemaPart) {
  ScratchDir dir;
  WriteFixtureStore(dir / "c.h5");
  ReadOptions options;
  options.trajectories = true;
  const Store s = ReadStore(dir / "c.h5", options);
  EXPECT_EQ(s.trials(), 400u);
  EXPECT_EQ(s.Failed(), 7u);
  EXPECT_EQ(s.corridor_version, "0.1.0-fixture");
  EXPECT_EQ(s.seed, 20261212);
  EXPECT_EQ(s.trials_planned, 400);
  EXPECT_EQ(s.guidance, "online");
  ASSERT_TRUE(s.complete.has_value());
  EXPECT_TRUE(*s.complete);
  EXPECT_EQ(s.Limit("heat_rate"), 1.5e6);
  EXPECT_EQ(s.Limit("dynamic_pressure"), 18000.0);
  EXPECT_EQ(s.Limit("normal_load"), 2.5);
  EXPECT_EQ(s.target_latitude_deg, 35.0);
  EXPECT_EQ(s.target_longitude_deg, 100.0);
  EXPECT_EQ(s.inputs.size(), 4u);
  ASSERT_NE(s.Find("inputs/density"), nullptr);
  EXPECT_EQ(s.Find("inputs/density")->values.size(), 400u);
  ASSERT_NE(s.Find("solver_calls"), nullptr);  // int32 read as double
  EXPECT_EQ(s.Find("solver_calls")->units, "");
  EXPECT_EQ(s.Find("miss_distance_m")->units, "m");
  ASSERT_TRUE(s.cycles.has_value());
  EXPECT_EQ(s.cycles->rows, 360u);
  ASSERT_NE(s.cycles->Find("tracking_solve_s"), nullptr);
  EXPECT_EQ(s.cycles->text.size(), 2u);
  EXPECT_EQ(s.trajectory_trials.size(), 20u);
  ASSERT_EQ(s.trajectories.size(), 20u);
  EXPECT_EQ(s.trajectories[0].time_s.size(), 61u);
  EXPECT_EQ(s.trajectories[0].heat_rate_W_m2.size(), 61u);
  EXPECT_EQ(s.failure_reason[13].substr(0, 18), "integrator failure");
}

TEST(StoreReader, TrajectoriesAreListedButNotLoadedByDefault) {
  ScratchDir dir;
  WriteFixtureStore(dir / "c.h5");
  const Store s = ReadStore(dir / "c.h5");
  EXPECT_EQ(s.trajectory_trials.size(), 20u);
  EXPECT_TRUE(s.trajectories.empty());
  ReadOptions few;
  few.trajectories = true;
  few.max_trajectories = 5;
  EXPECT_EQ(ReadStore(dir / "c.h5", few).trajectories.size(), 5u);
}

// /nominal (the campaign's reference or nominal flight) is read with the
// trajectories, as written, and drawn in the corridor plots.
TEST(StoreReader, ReadsTheNominalTrajectoryAndTheCorridorPlotDrawsIt) {
  ScratchDir dir;
  WriteFixtureStore(dir / "c.h5");
  const std::vector<double> time{0.0, 800.0, 1600.0};
  const std::vector<double> altitude{100000.0, 50000.0, 25000.0};
  const std::vector<double> speed{7450.0, 4000.0, 700.0};
  {
    h5::File f = h5::File::Open(dir / "c.h5", h5::OpenMode::kReadWrite);
    h5::Group g = f.CreateGroup("/nominal");
    g.SetAttribute("source", "reference");
    g.WriteDataset<double>("time_s", time);
    g.WriteDataset<double>("altitude_m", altitude);
    g.WriteDataset<double>("speed_m_s", speed);
    f.Close();
  }
  EXPECT_FALSE(ReadStore(dir / "c.h5").nominal.has_value());
  ReadOptions with;
  with.trajectories = true;
  const Store s = ReadStore(dir / "c.h5", with);
  ASSERT_TRUE(s.nominal.has_value());
  EXPECT_EQ(s.nominal_source, "reference");
  EXPECT_EQ(s.nominal->trial_index, -1);
  EXPECT_EQ(s.nominal->time_s, time);
  EXPECT_EQ(s.nominal->altitude_m, altitude);
  EXPECT_EQ(s.nominal->speed_m_s, speed);
  EXPECT_EQ(s.trajectories.size(), 20u);
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot is not installed: plots not drawn";
  }
  const PlotSet plots = RenderPlots(s, BuildReport(s));
  int drawn = 0;
  for (const Plot& p : plots.plots) {
    if (p.id == "altitude_speed" || p.id == "altitude_time") {
      EXPECT_NE(p.svg.find("nominal reference (planned)"), std::string::npos) << p.id;
      ++drawn;
    }
  }
  EXPECT_EQ(drawn, 2);
}

TEST(StoreReader, OptionalPartsMayBeAbsent) {
  ScratchDir dir;
  FixtureOptions o;
  o.cycles = false;
  o.trajectories = false;
  o.drop_columns = {"miss_distance_m", "inputs/cd"};
  o.drop_attributes = {"limit_heat_rate_W_m2", "target_latitude_deg", "complete", "guidance"};
  WriteFixtureStore(dir / "c.h5", o);
  const Store s = ReadStore(dir / "c.h5");
  EXPECT_FALSE(s.cycles.has_value());
  EXPECT_TRUE(s.trajectory_trials.empty());
  EXPECT_EQ(s.Find("miss_distance_m"), nullptr);
  EXPECT_EQ(s.inputs.size(), 3u);
  EXPECT_TRUE(std::isnan(s.Limit("heat_rate")));
  EXPECT_TRUE(std::isnan(s.target_latitude_deg));
  EXPECT_FALSE(s.complete.has_value());
}

TEST(StoreReader, MissingOrNonHdf5FilesAreInputErrors) {
  ScratchDir dir;
  EXPECT_THROW(ReadStore(dir / "absent.h5"), InputError);
  { std::ofstream(dir / "text.h5") << "not an HDF5 file\n"; }
  EXPECT_THROW(ReadStore(dir / "text.h5"), InputError);
}

TEST(StoreReader, MissingRequiredColumnNamesIt) {
  for (const char* column : kRequiredTrialColumns) {
    ScratchDir dir;
    FixtureOptions o;
    o.cycles = o.trajectories = false;
    o.drop_columns = {column};
    WriteFixtureStore(dir / "c.h5", o);
    const InputError e = ReadError(dir / "c.h5");
    EXPECT_EQ(e.field(), std::string("/trials/") + column);
    EXPECT_EQ(e.source(), dir / "c.h5");
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
  }
}

TEST(StoreReader, MissingRequiredAttributeNamesIt) {
  for (const char* attribute : kRequiredRootAttributes) {
    ScratchDir dir;
    FixtureOptions o;
    o.cycles = o.trajectories = false;
    o.drop_attributes = {attribute};
    WriteFixtureStore(dir / "c.h5", o);
    EXPECT_EQ(ReadError(dir / "c.h5").field(), std::string("/@") + attribute);
  }
}

TEST(StoreReader, ColumnsOfUnequalLengthAreInputErrors) {
  ScratchDir dir;
  FixtureOptions o;
  o.cycles = o.trajectories = false;
  o.short_column = "peak_heat_rate_W_m2";
  WriteFixtureStore(dir / "c.h5", o);
  const InputError e = ReadError(dir / "c.h5");
  EXPECT_EQ(e.field(), "/trials/peak_heat_rate_W_m2");
  EXPECT_NE(std::string(e.what()).find("400 rows"), std::string::npos) << e.what();
}

TEST(StoreReader, WrongTypeOfRequiredColumnIsAnInputError) {
  ScratchDir dir;
  {
    h5::File f = h5::File::Create(dir / "c.h5");
    testing::WriteMinimalStoreAttributes(f, 1);
    f.WriteDataset<std::int64_t>("/trials/trial_index", std::vector<std::int64_t>{0});
    f.WriteDataset<std::int32_t>("/trials/status", std::vector<std::int32_t>{0});
    f.WriteDataset<std::string>("/trials/failure_reason", std::vector<std::string>{""});
    f.WriteDataset<std::string>("/trials/margin_heat_rate", std::vector<std::string>{"big"});
    f.WriteDataset<double>("/trials/margin_dynamic_pressure", std::vector<double>{0.1});
    f.WriteDataset<double>("/trials/margin_normal_load", std::vector<double>{0.1});
    f.Close();
  }
  EXPECT_EQ(ReadError(dir / "c.h5").field(), "/trials/margin_heat_rate");
}

}  // namespace
}  // namespace corridor::reports
