// Files, groups and attributes of core/h5 (object.cc): round trips, create
// modes, compression, durability and the errors that name what failed.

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

}  // namespace
}  // namespace corridor::h5
