// Tests of cli/output.cc: an OutputFile checks its destination before any
// work, hands out a temporary path beside it, and either renames the
// temporary file into place (Commit) or removes it, leaving the destination
// as it was. Every check reads the directory itself.
#include "cli/output.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli {
namespace {

using test::ReadText;
using test::ScratchDir;
using test::WriteText;

TEST(OutputFile, AnEmptyPathDisablesOutput) {
  OutputFile out("");
  EXPECT_FALSE(out.enabled());
  EXPECT_EQ(out.temporary_path(), "");
  EXPECT_NO_THROW(out.Commit());
}

TEST(OutputFile, TheTemporaryFileIsAHiddenSiblingNamedByTheProcess) {
  ScratchDir dir;
  OutputFile out(dir.File("result.h5"));
  EXPECT_TRUE(out.enabled());
  EXPECT_EQ(out.path(), dir.File("result.h5"));
  EXPECT_EQ(out.temporary_path(), dir.File(".result.h5.tmp-" + std::to_string(::getpid())));
  // Nothing is created until the command writes.
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(OutputFile, CommitMovesTheTemporaryFileIntoPlace) {
  ScratchDir dir;
  WriteText(dir.File("result.txt"), "old\n");
  {
    OutputFile out(dir.File("result.txt"));
    WriteText(out.temporary_path(), "new\n");
    EXPECT_EQ(ReadText(dir.File("result.txt")), "old\n");  // untouched before Commit
    out.Commit();
  }
  EXPECT_EQ(ReadText(dir.File("result.txt")), "new\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"result.txt"});
}

TEST(OutputFile, WithoutCommitTheDestinationIsUntouchedAndTheTemporaryRemoved) {
  ScratchDir dir;
  WriteText(dir.File("result.txt"), "old\n");
  try {
    OutputFile out(dir.File("result.txt"));
    WriteText(out.temporary_path(), "half-writ");
    throw std::runtime_error("the command failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(ReadText(dir.File("result.txt")), "old\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"result.txt"});
}

TEST(OutputFile, ACommitThatCannotRenameNamesBothFiles) {
  ScratchDir dir;
  OutputFile out(dir.File("result.txt"));
  // The command never wrote its temporary file: there is nothing to move.
  try {
    out.Commit();
    FAIL() << "Commit() succeeded without a temporary file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(out.temporary_path()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dir.File("result.txt")), std::string::npos) << e.what();
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(OutputFile, BadDestinationsFailUpFrontNamingTheFlag) {
  ScratchDir dir;
  WriteText(dir.File("campaign.yaml"), "trials: 1\n");
  const std::vector<NamedInput> inputs = {{dir.File("campaign.yaml"), "the campaign file"}};
  const std::vector<std::string> bad = {
      dir.File("missing-dir/result.h5"),  // the directory does not exist
      dir.path().string(),                // a directory
      dir.File("campaign.yaml"),          // an input of the command
  };
  for (const std::string& path : bad) {
    SCOPED_TRACE(path);
    try {
      OutputFile out(path, "--report", inputs);
      FAIL() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--report") << e.what();
    }
  }
  EXPECT_EQ(ReadText(dir.File("campaign.yaml")), "trials: 1\n");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"campaign.yaml"});
}

}  // namespace
}  // namespace corridor::cli
