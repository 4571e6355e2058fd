// Regression tests of the campaign writer's ownership of a store (issue 17,
// items 1, 3, 5 and 9): one writer at a time, a store that must hold every
// committed trial, bounded counts and outputs that never replace inputs.
#include "montecarlo/writer.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "core/common/error.h"
#include "core/common/files.h"
#include "montecarlo/record.h"
#include "montecarlo/runner.h"
#include "montecarlo/store.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

namespace fs = std::filesystem;
using testing::CampaignText;
using testing::ScratchDir;
using testing::WriteCampaign;

RunOptions Options(const std::string& out) {
  RunOptions o;
  o.out_path = out;
  o.threads = 1;
  o.progress = false;
  return o;
}

// A second process that holds the store's lock until told to let go, as a
// concurrent `corridor run` does.
class LockHolder {
 public:
  explicit LockHolder(const std::string& lock_path) {
    int ready[2];
    int release[2];
    if (::pipe(ready) != 0 || ::pipe(release) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      char c = 0;
      {
        FileLock lock(lock_path, "the test's lock holder");
        if (::write(ready[1], "x", 1) != 1) ::_exit(3);
        if (::read(release[0], &c, 1) != 1) ::_exit(4);
      }
      ::_exit(0);
    }
    char c = 0;
    if (::read(ready[0], &c, 1) != 1) throw std::runtime_error("the lock holder did not start");
    release_ = release[1];
    ::close(ready[0]);
    ::close(ready[1]);
    ::close(release[0]);
  }
  ~LockHolder() {
    if (::write(release_, "x", 1) != 1) ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    ::close(release_);
  }

 private:
  pid_t pid_ = -1;
  int release_ = -1;
};

TEST(StoreLock, ASecondWriterIsRefusedAtOnceAndTouchesNothing) {
  ScratchDir dir("lock");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(6)));
  const std::string store = dir / "s.h5";
  {
    LockHolder other(StoreLockPath(store));
    try {
      RunCampaign(c, Options(store));
      FAIL() << "a second writer of a locked store was not refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("another 'corridor run'"), std::string::npos)
          << e.what();
      EXPECT_EQ(e.source(), StoreLockPath(store));
    }
    EXPECT_FALSE(fs::exists(store));
    EXPECT_FALSE(fs::exists(JournalPath(store)));
    // A resume of the locked store is refused the same way.
    RunOptions resume = Options(store);
    resume.resume = true;
    EXPECT_THROW(RunCampaign(c, resume), InputError);
  }
  // Once the other writer is gone the store is free again, and a finished
  // run leaves no lock file behind.
  const RunResult r = RunCampaign(c, Options(store));
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.trials_stored, 6);
  EXPECT_FALSE(fs::exists(StoreLockPath(store)));
}

TEST(StoreLock, IsHeldForTheWholeRun) {
  ScratchDir dir("lock-held");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(6)));
  const std::string store = dir / "s.h5";
  RunOptions o = Options(store);
  int refused = 0;
  o.on_commit = [&](std::int64_t) {
    try {
      FileLock intruder(StoreLockPath(store), "intruder");
    } catch (const InputError&) {
      ++refused;
    }
  };
  RunCampaign(c, o);
  EXPECT_GT(refused, 0);
}

TEST(StoreLock, ALockLeftByAKilledProcessDoesNotBlock) {
  ScratchDir dir("lock-stale");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(4)));
  const std::string store = dir / "s.h5";
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Dies holding the lock, without its destructor (as kill -9 would).
    new FileLock(StoreLockPath(store), "a process that dies");
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(fs::exists(StoreLockPath(store)));
  EXPECT_TRUE(RunCampaign(c, Options(store)).complete);
}

TEST(CampaignWriterTest, AStoreMissingCommittedTrialsIsAFailureAndKeepsTheJournal) {
  ScratchDir dir("lost");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(6)));
  const std::string store = dir / "s.h5";
  RunOptions o = Options(store);
  o.checkpoint_interval_s = 1e6;
  bool replaced = false;
  o.on_commit = [&](std::int64_t) {
    if (replaced) return;
    replaced = true;
    // What a second writer did: a fresh journal, without our trials.
    JournalHeader h = JournalReader(JournalPath(store)).header();
    fs::remove(JournalPath(store));
    JournalWriter fresh(JournalPath(store), h);
  };
  try {
    RunCampaign(c, o);
    FAIL() << "a store missing committed trials was reported as a success";
  } catch (const InputError& e) {
    FAIL() << "reported as bad input: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("were committed"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(JournalPath(store)));
}

TEST(CampaignWriterTest, CountsAreBounded) {
  ScratchDir dir("bounds");
  const CampaignConfig c = LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(4)));
  RunOptions o = Options(dir / "s.h5");
  o.trials = kMaxTrials + 1;
  EXPECT_THROW(CampaignWriter::Plan(c, o), InputError);
  o.trials = 0;
  EXPECT_THROW(CampaignWriter::Plan(c, o), InputError);
  o.trials.reset();
  o.threads = kMaxThreads + 1;
  EXPECT_THROW(CampaignWriter::Plan(c, o), InputError);
  o.threads = -1;
  EXPECT_THROW(CampaignWriter::Plan(c, o), InputError);
  o.threads = kMaxThreads;
  EXPECT_NO_THROW(CampaignWriter::Plan(c, o));
  EXPECT_FALSE(fs::exists(dir / "s.h5"));
  EXPECT_FALSE(fs::exists(StoreLockPath(dir / "s.h5")));
}

TEST(CampaignWriterTest, TheStoreIsNeverTheCampaignOrTheMission) {
  ScratchDir dir("overwrite");
  const std::string campaign = WriteCampaign(dir, "c.yaml", CampaignText(4));
  const CampaignConfig c = LoadCampaign(campaign);
  const std::string campaign_text = testing::ReadFile(campaign);
  const std::string mission_text = testing::ReadFile(dir / "mission.yaml");
  for (const std::string& out :
       {campaign, dir / "mission.yaml", dir / "./c.yaml", dir / "sub/../c.yaml"}) {
    fs::create_directories(dir / "sub");
    EXPECT_THROW(RunCampaign(c, Options(out)), InputError) << out;
  }
  // A symbolic link to the campaign is the campaign.
  fs::create_symlink(campaign, dir / "link.h5");
  EXPECT_THROW(RunCampaign(c, Options(dir / "link.h5")), InputError);
  EXPECT_EQ(testing::ReadFile(campaign), campaign_text);
  EXPECT_EQ(testing::ReadFile(dir / "mission.yaml"), mission_text);
}

}  // namespace
}  // namespace corridor::montecarlo
