// Handles of core/h5 (handle.cc): move-only ownership and closing.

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

}  // namespace
}  // namespace corridor::h5
