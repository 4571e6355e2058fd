// Round trips and error reporting of core/h5, plus an independent check with
// h5py (skipped when /usr/bin/python3 or h5py is missing).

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

using testing::TempDir;

// Runs `body` and returns the h5::Error it throws; fails the test when it
// throws nothing or something else.
template <class Body>
Error CatchError(Body body) {
  try {
    body();
  } catch (const Error& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected h5::Error, got: " << e.what();
    return Error("", "", "", "", "");
  }
  ADD_FAILURE() << "expected h5::Error, nothing thrown";
  return Error("", "", "", "", "");
}

TEST(H5File, RoundTripsEveryElementType) {
  TempDir dir;
  const std::string path = dir.File("types.h5");
  const std::vector<double> d = {0.0, -1.5, 3.25e300, std::numeric_limits<double>::denorm_min()};
  const std::vector<std::int64_t> i64 = {std::numeric_limits<std::int64_t>::min(), -1, 0,
                                         std::numeric_limits<std::int64_t>::max()};
  const std::vector<std::int32_t> i32 = {std::numeric_limits<std::int32_t>::min(), 7, 42};
  const std::vector<std::uint8_t> u8 = {0, 1, 255};
  const std::vector<std::string> s = {"ok", "", "heat rate exceeded at 61.2 km",
                                      "\xc2\xb0 and \xce\xbc (UTF-8)"};
  {
    File file = File::Create(path);
    file.WriteDataset("d", d);
    file.WriteDataset("nested/deeper/i64", i64);
    file.WriteDataset("i32", i32);
    file.WriteDataset("u8", u8);
    file.WriteDataset("s", s);
    file.Close();
  }
  const File file = File::Open(path);
  EXPECT_EQ(file.ReadDataset<double>("d"), d);
  EXPECT_EQ(file.ReadDataset<std::int64_t>("/nested/deeper/i64"), i64);
  EXPECT_EQ(file.ReadDataset<std::int32_t>("i32"), i32);
  EXPECT_EQ(file.ReadDataset<std::uint8_t>("u8"), u8);
  EXPECT_EQ(file.ReadDataset<std::string>("s"), s);
  EXPECT_EQ(file.OpenDataset("d").Type(), ElementType::kDouble);
  EXPECT_EQ(file.OpenDataset("nested/deeper/i64").Type(), ElementType::kInt64);
  EXPECT_EQ(file.OpenDataset("i32").Type(), ElementType::kInt32);
  EXPECT_EQ(file.OpenDataset("u8").Type(), ElementType::kUInt8);
  EXPECT_EQ(file.OpenDataset("s").Type(), ElementType::kString);
  const Dataset ds = file.OpenDataset("s");
  EXPECT_EQ(ds.Rows(), s.size());
  EXPECT_EQ(ds.Columns(), 1u);
  EXPECT_EQ(ds.Rank(), 1);
  EXPECT_EQ(ds.path(), "/s");
  EXPECT_EQ(ds.file_name(), path);
  EXPECT_FALSE(ds.IsExtendible());
  EXPECT_FALSE(file.writable());
}

TEST(H5File, EmptyDatasetsRoundTrip) {
  TempDir dir;
  File file = File::Create(dir.File("empty.h5"));
  file.WriteDataset("d", std::vector<double>{});
  file.WriteDataset("s", std::vector<std::string>{});
  EXPECT_TRUE(file.ReadDataset<double>("d").empty());
  EXPECT_TRUE(file.ReadDataset<std::string>("s").empty());
  EXPECT_EQ(file.OpenDataset("d").Rows(), 0u);
}

TEST(H5File, LargeDatasetsAreCompressedSmallOnesAreNot) {
  TempDir dir;
  std::vector<double> ramp(200000);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<double>(i % 1000) * 0.5;
  const std::string packed = dir.File("packed.h5");
  const std::string plain = dir.File("plain.h5");
  {
    File file = File::Create(packed);
    file.WriteDataset("ramp", ramp);
    file.Close();
  }
  {
    File file = File::Create(plain);
    WriteOptions options;
    options.deflate_level = 0;
    file.WriteDataset("ramp", ramp, options);
    file.Close();
  }
  EXPECT_EQ(File::Open(packed).ReadDataset<double>("ramp"), ramp);
  EXPECT_EQ(File::Open(plain).ReadDataset<double>("ramp"), ramp);
  const auto raw_bytes = ramp.size() * sizeof(double);
  EXPECT_GT(std::filesystem::file_size(plain), raw_bytes);
  EXPECT_LT(std::filesystem::file_size(packed), raw_bytes / 4);
}

TEST(H5File, CreateModes) {
  TempDir dir;
  const std::string path = dir.File("modes.h5");
  File::Create(path).WriteDataset("first", std::vector<double>{1.0});
  EXPECT_THROW(File::Create(path, CreateMode::kFailIfExists), InputError);
  {
    // kTruncate replaces the file.
    File file = File::Create(path, CreateMode::kTruncate);
    EXPECT_FALSE(file.Exists("first"));
  }
  EXPECT_THROW(File::Create(dir.File("no/such/dir/x.h5")), Error);
  // kSwmrRead also opens files that were never written in SWMR mode.
  File::Create(path).WriteDataset("x", std::vector<double>{2.0});
  const File reader = File::Open(path, OpenMode::kSwmrRead);
  EXPECT_EQ(reader.ReadDataset<double>("x"), (std::vector<double>{2.0}));
}

TEST(H5File, OpeningWhatIsNotAnHdf5FileIsAnInputError) {
  TempDir dir;
  const std::string missing = dir.File("missing.h5");
  const std::string text = dir.File("text.h5");
  std::ofstream(text) << "trial_index,status\n0,0\n";
  for (const std::string& path : {missing, text, dir.File("")}) {
    try {
      File::Open(path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), path);
      EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(File::Open(text, OpenMode::kReadWrite), InputError);
}

TEST(H5File, ErrorsNameOperationPathAndHdf5Stack) {
  TempDir dir;
  const std::string path = dir.File("errors.h5");
  File file = File::Create(path);
  file.CreateGroup("trials");
  const Error e = CatchError([&] { file.OpenDataset("trials/nope"); });
  EXPECT_EQ(e.object_path(), "/trials/nope");
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.operation(), "opening dataset");
  EXPECT_FALSE(e.hdf5_stack().empty());
  const std::string what = e.what();
  EXPECT_NE(what.find("opening dataset"), std::string::npos) << what;
  EXPECT_NE(what.find("/trials/nope"), std::string::npos) << what;
  EXPECT_NE(what.find(path), std::string::npos) << what;
  EXPECT_NE(what.find("H5Dopen2"), std::string::npos) << what;
  EXPECT_NE(what.find("doesn't exist"), std::string::npos) << what;
  // The error stack is consumed: a later failure reports only its own stack.
  const Error again = CatchError([&] { file.OpenGroup("elsewhere"); });
  EXPECT_EQ(again.hdf5_stack().find("H5Dopen2"), std::string::npos) << again.hdf5_stack();
  EXPECT_THROW(file.CreateGroup("trials"), Error);
  EXPECT_THROW(file.WriteDataset("trials", std::vector<double>{1.0}), Error);
}

TEST(H5Group, CreateOpenExistsListDelete) {
  TempDir dir;
  File file = File::Create(dir.File("groups.h5"));
  Group deep = file.CreateGroup("trajectories/000042/extra");
  EXPECT_EQ(deep.path(), "/trajectories/000042/extra");
  EXPECT_TRUE(file.Exists("trajectories"));
  EXPECT_TRUE(file.Exists("/trajectories/000042"));
  EXPECT_TRUE(file.Exists("/"));
  EXPECT_FALSE(file.Exists("trajectories/000043"));
  EXPECT_FALSE(file.Exists("no/such/intermediate/path"));
  EXPECT_FALSE(file.Exists(""));
  Group trajectories = file.OpenGroup("trajectories");
  Group trial = trajectories.OpenGroup("000042");
  EXPECT_EQ(trial.path(), "/trajectories/000042");
  trial.WriteDataset("time_s", std::vector<double>{0.0, 0.5});
  trial.WriteDataset("altitude_m", std::vector<double>{1.2e5, 1.19e5});
  trial.CreateGroup("Zeta");
  EXPECT_TRUE(file.IsDataset("trajectories/000042/time_s"));
  EXPECT_FALSE(file.IsGroup("trajectories/000042/time_s"));
  EXPECT_TRUE(trajectories.IsGroup("000042"));
  EXPECT_FALSE(file.Exists("trajectories/000042/time_s/below_a_dataset"));
  EXPECT_EQ(trial.MemberNames(),
            (std::vector<std::string>{"Zeta", "altitude_m", "extra", "time_s"}));
  EXPECT_EQ(trial.DatasetNames(), (std::vector<std::string>{"altitude_m", "time_s"}));
  EXPECT_EQ(trial.GroupNames(), (std::vector<std::string>{"Zeta", "extra"}));
  trial.DeleteLink("time_s");
  EXPECT_FALSE(trial.Exists("time_s"));
  EXPECT_THROW(trial.DeleteLink("time_s"), Error);
  Group again = file.RequireGroup("trajectories/000042");
  EXPECT_EQ(again.DatasetNames(), (std::vector<std::string>{"altitude_m"}));
  Group fresh = file.RequireGroup("cycles/inner");
  EXPECT_TRUE(file.IsGroup("cycles/inner"));
  EXPECT_THROW(file.OpenGroup("trajectories/000042/altitude_m"), Error);
}

TEST(H5Attribute, ScalarAttributesOnFilesGroupsAndDatasets) {
  TempDir dir;
  const std::string path = dir.File("attributes.h5");
  std::string yaml;
  for (int i = 0; i < 5000; ++i) yaml += "key_" + std::to_string(i) + ": value # comment\n";
  {
    File file = File::Create(path);
    file.SetAttribute("corridor_version", "0.1.0");
    file.SetAttribute("created_utc", std::string("2026-12-12T05:00:00Z"));
    file.SetAttribute("seed", std::int64_t{1234567890123});
    file.SetAttribute("trials_planned", std::int32_t{1000});
    file.SetAttribute("config_yaml", yaml);
    Group group = file.CreateGroup("trials");
    group.SetAttribute("confidence", 0.95);
    group.SetAttribute("flag", std::uint8_t{1});
    Dataset ds = group.WriteDataset("miss_distance_m", std::vector<double>{1.0, 2.0});
    ds.SetUnits("m");
    // Replacing an attribute may change its type.
    ds.SetAttribute("note", 3.0);
    ds.SetAttribute("note", "replaced");
    file.Close();
  }
  const File file = File::Open(path);
  EXPECT_EQ(file.GetAttribute<std::string>("corridor_version"), "0.1.0");
  EXPECT_EQ(file.GetAttribute<std::string>("created_utc"), "2026-12-12T05:00:00Z");
  EXPECT_EQ(file.GetAttribute<std::int64_t>("seed"), 1234567890123);
  EXPECT_EQ(file.GetAttribute<std::int32_t>("trials_planned"), 1000);
  EXPECT_EQ(file.GetAttribute<std::int64_t>("trials_planned"), 1000);  // widening is allowed
  EXPECT_EQ(file.GetAttribute<std::string>("config_yaml"), yaml);
  EXPECT_TRUE(file.HasAttribute("seed"));
  EXPECT_FALSE(file.HasAttribute("absent"));
  EXPECT_EQ(file.AttributeNames(),
            (std::vector<std::string>{"config_yaml", "corridor_version", "created_utc", "seed",
                                      "trials_planned"}));
  const Group group = file.OpenGroup("trials");
  EXPECT_DOUBLE_EQ(group.GetAttribute<double>("confidence"), 0.95);
  EXPECT_EQ(group.GetAttribute<std::uint8_t>("flag"), 1);
  const Dataset ds = group.OpenDataset("miss_distance_m");
  EXPECT_EQ(ds.Units(), "m");
  EXPECT_EQ(ds.GetAttribute<std::string>("note"), "replaced");
  const Error missing = CatchError([&] { ds.GetAttribute<double>("absent"); });
  EXPECT_NE(std::string(missing.what()).find("absent"), std::string::npos) << missing.what();
  const Error mismatch = CatchError([&] { file.GetAttribute<double>("corridor_version"); });
  EXPECT_NE(mismatch.detail().find("expected double, found string"), std::string::npos)
      << mismatch.what();
  EXPECT_THROW(file.GetAttribute<std::int32_t>("seed"), Error);  // would narrow
  File other = File::Create(dir.File("other.h5"));
  EXPECT_THROW(other.SetAttribute("bad", std::string("a\0b", 3)), ApiError);
  EXPECT_FALSE(other.HasAttribute("bad"));
}

TEST(H5Attribute, DeleteAndOpen) {
  TempDir dir;
  File file = File::Create(dir.File("attr2.h5"));
  file.SetAttribute("x", 1.0);
  const Attribute attr = file.OpenAttribute("x");
  EXPECT_EQ(attr.name(), "x");
  EXPECT_TRUE(attr.Space().IsScalar());
  EXPECT_EQ(attr.StoredType().AsElementType(), ElementType::kDouble);
  EXPECT_DOUBLE_EQ(attr.Read<double>(), 1.0);
  file.DeleteAttribute("x");
  EXPECT_FALSE(file.HasAttribute("x"));
  EXPECT_THROW(file.DeleteAttribute("x"), Error);
}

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

TEST(H5Handle, MoveOnlyAndClose) {
  TempDir dir;
  const std::string path = dir.File("handles.h5");
  File file = File::Create(path);
  Dataset ds = file.WriteDataset("x", std::vector<double>{1.0, 2.0});
  const Hid raw = ds.id();
  Dataset moved = std::move(ds);
  EXPECT_FALSE(ds.valid());  // NOLINT(bugprone-use-after-move): checking the moved-from state
  EXPECT_EQ(moved.id(), raw);
  EXPECT_THROW(ds.Read<double>(), ApiError);  // NOLINT(bugprone-use-after-move)
  // A dataset stays usable after its file handle is closed.
  file.Close();
  EXPECT_FALSE(file.valid());
  file.Close();  // closing twice does nothing
  EXPECT_EQ(moved.Read<double>(), (std::vector<double>{1.0, 2.0}));
  moved.Close();
  EXPECT_THROW(moved.Rows(), ApiError);
  Dataspace space = Dataspace::Simple(std::vector<std::uint64_t>{2, 5});
  EXPECT_EQ(space.ElementCount(), 10u);
  EXPECT_EQ(space.Rank(), 2);
  EXPECT_TRUE(Dataspace::Scalar().IsScalar());
  EXPECT_THROW(Dataspace::Simple(std::vector<std::uint64_t>{1}, std::vector<std::uint64_t>{1, 2}),
               ApiError);
  EXPECT_EQ(Datatype::Stored(ElementType::kInt32).Describe(), "int32");
  EXPECT_EQ(Datatype::Memory(ElementType::kString).Describe(), "string (variable-length, UTF-8)");
  // Reopening after everything closed works.
  EXPECT_EQ(File::Open(path).ReadDataset<double>("x").size(), 2u);
}

TEST(H5File, SyncWritesToStableStorage) {
  // A power loss cannot be simulated here; what can be checked is that
  // Sync() leaves on disk a complete file holding everything written so far
  // (it flushes before the fsync): a writer that dies right after Sync(),
  // without closing or destroying anything, leaves its rows readable.
  TempDir dir;
  const std::string path = dir.File("sync.h5");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    int code = 0;
    try {
      File file = File::Create(path);
      file.CreateExtendible<double>("x").Append(std::vector<double>{1.0, 2.5});
      file.SetAttribute("rows", std::int64_t{2});
      file.Sync();
    } catch (...) {
      code = 3;
    }
    ::_exit(code);  // no destructor runs: nothing is flushed or closed after Sync()
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  ASSERT_EQ(WEXITSTATUS(status), 0) << "Sync() threw in the writer";
  const File file = File::Open(path);
  EXPECT_EQ(file.ReadDataset<double>("x"), (std::vector<double>{1.0, 2.5}));
  EXPECT_EQ(file.GetAttribute<std::int64_t>("rows"), 2);
  // Sync on a closed file is a programming error.
  File closed = File::Create(dir.File("closed.h5"));
  closed.Close();
  EXPECT_THROW(closed.Sync(), ApiError);
}

// ---------------------------------------------------------------------------
// Independent reader and writer: h5py.
// ---------------------------------------------------------------------------

TEST(H5Interop, H5pyReadsWhatCorridorWrites) {
  if (!testing::HaveH5py()) GTEST_SKIP() << "/usr/bin/python3 with h5py is not available";
  TempDir dir;
  const std::string path = dir.File("for_h5py.h5");
  {
    File file = File::Create(path);
    file.SetAttribute("corridor_version", "0.1.0");
    file.SetAttribute("seed", std::int64_t{42});
    Group trajectory = file.CreateGroup("trajectory");
    trajectory.WriteDataset("time_s", std::vector<double>{0.0, 0.5, 1.0}).SetUnits("s");
    trajectory.WriteDataset("altitude_m", std::vector<double>{1.2e5, 1.1e5, 1.0e5}).SetUnits("m");
    std::vector<double> big(10000, 2.5);
    file.WriteDataset("big", big);
    Dataset index = file.CreateExtendible<std::int64_t>("trials/trial_index");
    index.Append(std::vector<std::int64_t>{0, 1, 2});
    Dataset reason = file.CreateExtendible<std::string>("trials/failure_reason");
    reason.Append(std::vector<std::string>{"", "max iterations", "\xc2\xb0"});
    ExtendibleOptions two;
    two.columns = 2;
    file.CreateExtendible<std::int32_t>("cycles/pairs", two)
        .Append(std::vector<std::int32_t>{1, 2, 3, 4});
    file.WriteDataset("u8", std::vector<std::uint8_t>{7});
    file.Close();
  }
  const std::string script = R"PY(
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
assert f.attrs['corridor_version'] == '0.1.0', f.attrs['corridor_version']
assert int(f.attrs['seed']) == 42
t = f['trajectory/time_s']
assert t.dtype == np.float64 and list(t[:]) == [0.0, 0.5, 1.0]
assert t.attrs['units'] == 's'
assert f['trajectory/altitude_m'].attrs['units'] == 'm'
assert f['big'].compression == 'gzip' and float(f['big'][:].sum()) == 25000.0
idx = f['trials/trial_index']
assert idx.dtype == np.int64 and idx.maxshape == (None,) and list(idx[:]) == [0, 1, 2]
r = [x.decode('utf-8') for x in f['trials/failure_reason'][:]]
assert r == ['', 'max iterations', '\u00b0'], r
p = f['cycles/pairs']
assert p.dtype == np.int32 and p.shape == (2, 2) and p.maxshape == (None, 2)
assert p[1, 0] == 3
assert f['u8'].dtype == np.uint8
print('h5py check passed')
)PY";
  EXPECT_EQ(testing::RunPython(dir, script, path), 0);
}

TEST(H5Interop, CorridorReadsWhatH5pyWrites) {
  if (!testing::HaveH5py()) GTEST_SKIP() << "/usr/bin/python3 with h5py is not available";
  TempDir dir;
  const std::string path = dir.File("from_h5py.h5");
  const std::string script = R"PY(
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], 'w') as f:
    f['f32'] = np.array([1.5, 2.5], dtype=np.float32)
    f['i16'] = np.array([-3, 4], dtype=np.int16)
    f['u64'] = np.array([1], dtype=np.uint64)
    f['fixed'] = np.array([b'abc', b'de'], dtype='S4')
    f['vlen'] = np.array(['x', 'yz'], dtype=h5py.string_dtype())
    f['compound'] = np.zeros(2, dtype=[('a', 'f8'), ('b', 'i4')])
    f.attrs['fixed_attr'] = np.bytes_(b'MATLAB-like')
    f.attrs['one_element'] = np.array([3.5])
    f.attrs['two_elements'] = np.array([1.0, 2.0])
    f.attrs['text'] = 'h5py str'
)PY";
  ASSERT_EQ(testing::RunPython(dir, script, path), 0);
  const File file = File::Open(path);
  EXPECT_EQ(file.ReadDataset<double>("f32"), (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(file.ReadDataset<std::int32_t>("i16"), (std::vector<std::int32_t>{-3, 4}));
  EXPECT_EQ(file.ReadDataset<std::int64_t>("i16"), (std::vector<std::int64_t>{-3, 4}));
  EXPECT_THROW(file.ReadDataset<std::int64_t>("u64"), Error);
  EXPECT_EQ(file.OpenDataset("u64").ReadAsDouble(), (std::vector<double>{1.0}));
  EXPECT_EQ(file.ReadDataset<std::string>("fixed"), (std::vector<std::string>{"abc", "de"}));
  EXPECT_EQ(file.ReadDataset<std::string>("vlen"), (std::vector<std::string>{"x", "yz"}));
  EXPECT_THROW(file.OpenDataset("f32").Type(), Error);
  const Error compound = CatchError([&] { file.ReadDataset<double>("compound"); });
  EXPECT_NE(compound.detail().find("expected double, found compound"), std::string::npos);
  EXPECT_EQ(file.GetAttribute<std::string>("fixed_attr"), "MATLAB-like");
  EXPECT_DOUBLE_EQ(file.GetAttribute<double>("one_element"), 3.5);
  EXPECT_THROW(file.GetAttribute<double>("two_elements"), Error);
  EXPECT_EQ(file.GetAttribute<std::string>("text"), "h5py str");
}

}  // namespace
}  // namespace corridor::h5
