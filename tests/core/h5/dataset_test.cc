// Datasets of core/h5 (dataset.cc): type checks and extendible datasets.

#include "core/h5/h5.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/h5/error.h"
#include "tests/core/h5/test_util.h"

namespace corridor::h5 {
namespace {

using testing::CatchError;
using testing::TempDir;

TEST(H5Dataset, TypeChecksGiveClearErrors) {
  TempDir dir;
  File file = File::Create(dir.File("typecheck.h5"));
  file.WriteDataset("failure_reason", std::vector<std::string>{"ok"});
  file.WriteDataset("status", std::vector<std::int32_t>{0, 3});
  file.WriteDataset("trial_index", std::vector<std::int64_t>{0, 1});
  file.WriteDataset("speed_m_s", std::vector<double>{7.5e3});
  file.WriteDataset("flags", std::vector<std::uint8_t>{1});
  const Error e = CatchError([&] { file.ReadDataset<double>("failure_reason"); });
  EXPECT_EQ(e.object_path(), "/failure_reason");
  EXPECT_NE(std::string(e.what()).find("expected double, found string (variable-length, UTF-8)"),
            std::string::npos)
      << e.what();
  EXPECT_NE(std::string(CatchError([&] { file.ReadDataset<std::int64_t>("speed_m_s"); }).what())
                .find("expected int64, found float64"),
            std::string::npos);
  EXPECT_THROW(file.ReadDataset<std::string>("status"), Error);
  EXPECT_THROW(file.ReadDataset<std::int32_t>("trial_index"), Error);
  EXPECT_THROW(file.ReadDataset<std::uint8_t>("status"), Error);
  EXPECT_EQ(file.ReadDataset<std::int64_t>("status"), (std::vector<std::int64_t>{0, 3}));
  EXPECT_EQ(file.ReadDataset<std::int32_t>("flags"), (std::vector<std::int32_t>{1}));
  EXPECT_EQ(file.OpenDataset("status").ReadAsDouble(), (std::vector<double>{0.0, 3.0}));
  EXPECT_EQ(file.OpenDataset("speed_m_s").ReadAsDouble(), (std::vector<double>{7.5e3}));
  EXPECT_THROW(file.OpenDataset("failure_reason").ReadAsDouble(), Error);
  EXPECT_THROW(file.WriteDataset("bad", std::vector<std::string>{std::string("a\0b", 3)}),
               ApiError);
  EXPECT_FALSE(file.Exists("bad"));
}

TEST(H5Dataset, ExtendibleOneDimensional) {
  TempDir dir;
  const std::string path = dir.File("extend.h5");
  {
    File file = File::Create(path);
    ExtendibleOptions options;
    options.chunk_rows = 4;
    options.fill_value = -1.0;
    Dataset index = file.CreateExtendible<std::int64_t>("trials/trial_index", options);
    Dataset margin = file.CreateExtendible<double>("trials/margin_heat_rate");
    Dataset reason = file.CreateExtendible<std::string>("trials/failure_reason");
    EXPECT_TRUE(index.IsExtendible());
    EXPECT_EQ(index.Rows(), 0u);
    for (std::int64_t batch = 0; batch < 5; ++batch) {
      std::vector<std::int64_t> rows;
      std::vector<double> margins;
      std::vector<std::string> reasons;
      for (std::int64_t k = 0; k < 3; ++k) {
        rows.push_back(batch * 3 + k);
        margins.push_back(0.1 * static_cast<double>(batch * 3 + k));
        reasons.push_back(k == 1 ? "solver failed" : "");
      }
      index.Append(rows);
      margin.Append(margins);
      reason.Append(reasons);
      file.Flush();
    }
    margin.Append(std::vector<double>{});  // appending nothing is allowed
    EXPECT_EQ(index.Rows(), 15u);
    index.Resize(17);  // grown rows hold the fill value
    EXPECT_THROW(index.Append(std::vector<double>{1.0}), Error);
    Dataset fixed = file.WriteDataset("fixed", std::vector<double>{1.0});
    EXPECT_THROW(fixed.Append(std::vector<double>{2.0}), ApiError);
    EXPECT_THROW(fixed.Resize(3), ApiError);
    file.Close();
  }
  File file = File::Open(path, OpenMode::kReadWrite);
  Dataset index = file.OpenDataset("trials/trial_index");
  const std::vector<std::int64_t> all = index.Read<std::int64_t>();
  ASSERT_EQ(all.size(), 17u);
  for (std::int64_t i = 0; i < 15; ++i) EXPECT_EQ(all[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(all[15], -1);
  EXPECT_EQ(all[16], -1);
  EXPECT_EQ(index.ReadRows<std::int64_t>(5, 3), (std::vector<std::int64_t>{5, 6, 7}));
  EXPECT_TRUE(index.ReadRows<std::int64_t>(17, 0).empty());
  EXPECT_THROW(index.ReadRows<std::int64_t>(16, 2), ApiError);
  index.Resize(15);
  index.Append(std::vector<std::int64_t>{15});
  EXPECT_EQ(index.Rows(), 16u);
  EXPECT_EQ(index.ReadRows<std::int64_t>(15, 1), (std::vector<std::int64_t>{15}));
  const std::vector<std::string> reasons = file.ReadDataset<std::string>("trials/failure_reason");
  ASSERT_EQ(reasons.size(), 15u);
  EXPECT_EQ(reasons[4], "solver failed");
  EXPECT_EQ(reasons[5], "");
  const std::vector<double> margins = file.ReadDataset<double>("trials/margin_heat_rate");
  ASSERT_EQ(margins.size(), 15u);
  EXPECT_DOUBLE_EQ(margins[14], 1.4);
  EXPECT_EQ(file.OpenGroup("trials").DatasetNames(),
            (std::vector<std::string>{"failure_reason", "margin_heat_rate", "trial_index"}));
}

TEST(H5Dataset, ExtendibleTwoDimensional) {
  TempDir dir;
  File file = File::Create(dir.File("extend2.h5"));
  ExtendibleOptions options;
  options.columns = 3;
  options.chunk_rows = 2;
  options.deflate_level = 4;
  Dataset cycles = file.CreateExtendible<double>("cycles/times", options);
  cycles.Append(std::vector<double>{1, 2, 3, 4, 5, 6});
  cycles.Append(std::vector<double>{7, 8, 9});
  EXPECT_THROW(cycles.Append(std::vector<double>{1, 2}), ApiError);
  EXPECT_EQ(cycles.Rank(), 2);
  EXPECT_EQ(cycles.Rows(), 3u);
  EXPECT_EQ(cycles.Columns(), 3u);
  EXPECT_EQ(cycles.Dims(), (std::vector<std::uint64_t>{3, 3}));
  EXPECT_EQ(cycles.Read<double>(), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(cycles.ReadRows<double>(1, 2), (std::vector<double>{4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(cycles.Space().MaxDims(), (std::vector<std::uint64_t>{kUnlimited, 3}));
  ExtendibleOptions bad;
  bad.chunk_rows = 0;
  EXPECT_THROW(file.CreateExtendible<double>("bad", bad), ApiError);
  bad.chunk_rows = 1;
  bad.fill_value = 0.0;
  EXPECT_THROW(file.CreateExtendible<std::string>("bad", bad), ApiError);
  bad.fill_value.reset();
  bad.deflate_level = 10;
  EXPECT_THROW(file.CreateExtendible<double>("bad", bad), ApiError);
}

}  // namespace
}  // namespace corridor::h5
