// The store survives kill -9 and stops cleanly on SIGINT and SIGTERM; a
// resumed run equals an uninterrupted one. These tests drive the real
// `corridor` binary in child processes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "core/h5/h5.h"
#include "montecarlo/runner.h"
#include "montecarlo/store.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

using testing::CampaignText;
using testing::ExpectSameStore;
using testing::ScratchDir;
using testing::WriteCampaign;

namespace fs = std::filesystem;

pid_t Spawn(const std::vector<std::string>& args, const std::string& stdout_path = "/dev/null") {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::FILE* out = std::freopen(stdout_path.c_str(), "w", stdout);
    std::FILE* err = std::freopen("/dev/null", "w", stderr);
    (void)out;
    (void)err;
    ::execv(CORRIDOR_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for a child and returns its exit code, or 128 + signal.
int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::uint64_t FileSize(const std::string& path) {
  std::error_code ec;
  const auto n = fs::file_size(path, ec);
  return ec ? 0 : n;
}

// Waits until the journal has grown past `bytes` (or the child ended).
void WaitForJournal(const std::string& journal, std::uint64_t bytes, pid_t pid) {
  for (int i = 0; i < 4000; ++i) {
    if (FileSize(journal) > bytes) return;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// The store is a readable HDF5 file whose rows are trials 0..n-1 in order.
std::int64_t CheckReadablePrefix(const std::string& store) {
  const h5::File f = h5::File::Open(store);
  const auto index = f.ReadDataset<std::int64_t>("/trials/trial_index");
  for (std::size_t i = 0; i < index.size(); ++i) {
    EXPECT_EQ(index[i], static_cast<std::int64_t>(i));
  }
  EXPECT_EQ(f.OpenDataset("/trials/miss_distance_m").Rows(), index.size());
  EXPECT_EQ(f.GetAttribute<std::uint8_t>("complete"), 0);
  return static_cast<std::int64_t>(index.size());
}

constexpr int kTrials = 500;

class CrashTest : public ::testing::Test {
 protected:
  // The uninterrupted reference run, flown once for the whole suite.
  static void SetUpTestSuite() {
    reference_dir_ = new ScratchDir("crash-reference");
    const std::string campaign =
        WriteCampaign(*reference_dir_, "c.yaml", CampaignText(kTrials, "{every: 50}"));
    RunOptions o;
    o.out_path = *reference_dir_ / "reference.h5";
    o.threads = 2;
    o.progress = false;
    RunCampaign(LoadCampaign(campaign), o);
  }
  static void TearDownTestSuite() {
    delete reference_dir_;
    reference_dir_ = nullptr;
  }
  void SetUp() override {
    campaign_ = WriteCampaign(dir_, "c.yaml", CampaignText(kTrials, "{every: 50}"));
  }
  static std::string Reference() { return *reference_dir_ / "reference.h5"; }
  static inline ScratchDir* reference_dir_ = nullptr;
  std::vector<std::string> RunArgs(bool resume) const {
    std::vector<std::string> a = {"corridor",  "run", campaign_,        "--out", dir_ / "s.h5",
                                  "--threads", "2",   "--checkpoint-s", "0.05",  "--quiet"};
    if (resume) a.push_back("--resume");
    return a;
  }
  ScratchDir dir_{"crash"};
  std::string campaign_;
};

TEST_F(CrashTest, KillNineLeavesAReadableStoreAndResumeLosesNothing) {
  const std::string store = dir_ / "s.h5";
  const std::string journal = JournalPath(store);
  std::int64_t most_stored = 0;
  for (int round = 0; round < 3; ++round) {
    const pid_t pid = Spawn(RunArgs(round > 0));
    WaitForJournal(journal, FileSize(journal) + 20000, pid);
    std::this_thread::sleep_for(std::chrono::milliseconds(60 + 70 * round));
    ::kill(pid, SIGKILL);
    const int code = Wait(pid);
    if (code != 128 + SIGKILL) break;  // finished before the kill: nothing to test
    ASSERT_TRUE(fs::exists(store));
    const std::int64_t stored = CheckReadablePrefix(store);
    EXPECT_GE(stored, most_stored);  // a later kill never loses stored trials
    most_stored = stored;
  }
  EXPECT_GT(most_stored, 0) << "no checkpoint happened before the kills";
  EXPECT_LT(most_stored, kTrials);
  EXPECT_EQ(Wait(Spawn(RunArgs(true))), 0);
  EXPECT_FALSE(fs::exists(journal));
  ExpectSameStore(Reference(), store);
}

TEST_F(CrashTest, SigintAndSigtermStopCleanlyAndResume) {
  const std::string store = dir_ / "s.h5";
  const std::string journal = JournalPath(store);
  pid_t pid = Spawn(RunArgs(false));
  WaitForJournal(journal, 20000, pid);
  ::kill(pid, SIGINT);
  EXPECT_EQ(Wait(pid), 130);
  const std::int64_t after_int = CheckReadablePrefix(store);
  EXPECT_GT(after_int, 0);
  // A clean stop writes a final store holding every committed trial.
  EXPECT_EQ(ReadStoreInfo(store).trials_stored, after_int);

  pid = Spawn(RunArgs(true));
  WaitForJournal(journal, FileSize(journal) + 20000, pid);
  ::kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 128 + SIGTERM);
  EXPECT_GT(CheckReadablePrefix(store), after_int);

  EXPECT_EQ(Wait(Spawn(RunArgs(true))), 0);
  ExpectSameStore(Reference(), store);
}

TEST(Cli, BadCampaignExitsTwoAndWritesNothing) {
  ScratchDir dir("cli");
  const std::string campaign = WriteCampaign(dir, "c.yaml", CampaignText(5) + "colour: red\n");
  const std::string out = dir / "s.h5";
  EXPECT_EQ(Wait(Spawn({"corridor", "run", campaign, "--out", out})), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".journal"));
  EXPECT_EQ(Wait(Spawn({"corridor", "run", campaign, "--out", out, "--threads", "-1"})), 2);
}

}  // namespace
}  // namespace corridor::montecarlo
