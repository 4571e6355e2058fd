// The file checks every command runs before it writes: each bad path is an
// InputError naming the flag, and a lock is exclusive while it is held.
#include "core/common/files.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.h"

namespace corridor {
namespace {

namespace fs = std::filesystem;

class FilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("corridor_files_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
  }
  fs::path dir_;
};

// Runs `f`, which must throw InputError, and returns its field.
template <typename F>
std::string FieldOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

TEST_F(FilesTest, OutputPathNeedsAnExistingDirectoryAndIsNoDirectory) {
  EXPECT_NO_THROW(CheckWritableOutputPath(Path("new.h5"), "--out"));
  EXPECT_EQ(FieldOf([&] { CheckWritableOutputPath(Path("missing/new.h5"), "--out"); }), "--out");
  EXPECT_EQ(FieldOf([&] { CheckWritableOutputPath(dir_.string(), "--out"); }), "--out");
}

TEST_F(FilesTest, OutputDirectoryMayBeNewButNotAFile) {
  EXPECT_NO_THROW(CheckWritableOutputDirectory(dir_.string(), "--out"));
  EXPECT_NO_THROW(CheckWritableOutputDirectory(Path("report"), "--out"));
  Write("file", "x");
  EXPECT_EQ(FieldOf([&] { CheckWritableOutputDirectory(Path("file"), "--out"); }), "--out");
  EXPECT_EQ(FieldOf([&] { CheckWritableOutputDirectory(Path("a/b"), "--out"); }), "--out");
}

TEST_F(FilesTest, OutputMayNotBeAnInputUnderAnotherSpelling) {
  Write("campaign.yaml", "name: x\n");
  const std::vector<NamedInput> inputs = {{Path("campaign.yaml"), "the campaign file"},
                                          {"", "an unset input"},
                                          {Path("absent.yaml"), "a missing input"}};
  EXPECT_NO_THROW(CheckOutputIsNotInput(Path("store.h5"), "--out", inputs));
  EXPECT_NO_THROW(CheckOutputIsNotInput("", "--out", inputs));
  const std::string other_spelling = (dir_ / "." / "campaign.yaml").string();
  EXPECT_EQ(FieldOf([&] { CheckOutputIsNotInput(other_spelling, "--out", inputs); }), "--out");
  fs::create_symlink(Path("campaign.yaml"), Path("link.yaml"));
  EXPECT_EQ(FieldOf([&] { CheckOutputIsNotInput(Path("link.yaml"), "--out", inputs); }), "--out");
}

TEST_F(FilesTest, ReadInputFileReturnsTheBytesOrNamesTheFile) {
  const std::string bytes("a\0b\r\nc", 6);
  Write("in.bin", bytes);
  EXPECT_EQ(ReadInputFile(Path("in.bin"), "a test file"), bytes);
  try {
    ReadInputFile(Path("none.yaml"), "a campaign file");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), Path("none.yaml"));
    EXPECT_NE(std::string(e.what()).find("a campaign file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CheckInputFile(dir_.string(), "a campaign file"), InputError);
}

TEST_F(FilesTest, LockIsExclusiveAndRemovedOnRelease) {
  const std::string lock = Path("store.h5.lock");
  {
    FileLock held(lock, "the first holder");
    EXPECT_EQ(held.path(), lock);
    EXPECT_TRUE(fs::exists(lock));
    try {
      FileLock second(lock, "the first holder");
      FAIL() << "second lock taken";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("the first holder"), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists(lock));
  EXPECT_NO_THROW(FileLock again(lock, "x"));
}

TEST(UtcNow, IsIso8601WithinASecondOfTheClock) {
  const std::time_t before = std::time(nullptr);
  const std::string now = UtcNow();
  const std::time_t after = std::time(nullptr);
  ASSERT_EQ(now.size(), 20u) << now;
  std::tm tm{};
  ASSERT_NE(strptime(now.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm), nullptr) << now;
  const std::time_t parsed = timegm(&tm);
  EXPECT_GE(parsed, before);
  EXPECT_LE(parsed, after);
}

}  // namespace
}  // namespace corridor
