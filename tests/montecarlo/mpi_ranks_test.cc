// MPI campaigns on more than two ranks: the store equals the single-process
// one, every rank flies its own share of the trials (k mod P), and a run
// stopped by a signal resumes to the uninterrupted store. Skipped when this
// build has no MPI support or mpirun is not installed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "core/h5/h5.h"
#include "montecarlo/mpi_runner.h"
#include "montecarlo/record.h"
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

const std::string kMpirun = "mpirun --allow-run-as-root --oversubscribe";

bool HaveMpi() { return MpiAvailable() && std::system("command -v mpirun > /dev/null 2>&1") == 0; }

std::string Corridor() { return std::string(CORRIDOR_BINARY); }

void RunSingle(const std::string& campaign, const std::string& out) {
  RunOptions o;
  o.out_path = out;
  o.threads = 1;
  o.progress = false;
  RunCampaign(LoadCampaign(campaign), o);
}

TEST(MpiRanks, ThreeRanksOverSeveralRoundsGiveTheSingleProcessStore) {
  if (!HaveMpi()) GTEST_SKIP() << "no MPI in this build or no mpirun";
  ScratchDir dir("mpi3");
  // 100 trials on 3 ranks of 1 thread are two rounds of 3 x 32 (mpi_runner.cc).
  const std::string campaign =
      WriteCampaign(dir, "c.yaml", CampaignText(100, "{worst: 5, metric: miss_distance_m}"));
  RunSingle(campaign, dir / "single.h5");
  const std::string command = kMpirun + " -np 3 " + Corridor() + " run " + campaign + " --out " +
                              (dir / "ranks.h5") + " --threads 1 --quiet > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  ExpectSameStore(dir / "single.h5", dir / "ranks.h5");
}

// Every non-timing /trials column of row k of `a` and `b` has the same bytes.
bool SameRow(const h5::File& a, const h5::File& b, std::size_t k) {
  for (const DoubleColumn& col : TrialDoubleColumns()) {
    if (TrialRecord::IsTimingColumn(col.name)) continue;
    const std::string path = std::string("/trials/") + col.name;
    const double x = a.ReadDataset<double>(path)[k];
    const double y = b.ReadDataset<double>(path)[k];
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

TEST(MpiRanks, EachRankFliesTheTrialsOfItsResidue) {
  if (!HaveMpi()) GTEST_SKIP() << "no MPI in this build or no mpirun";
  // Rank 1 is started on a campaign flown at another bank angle (MPMD). Only
  // rank 0 reads the campaign it commits, so every row flown by rank 1 shows
  // that bank angle's outcome: the trials k = 1 mod 3 and no others.
  ScratchDir a("mpi-share-a");
  ScratchDir b("mpi-share-b");
  std::string text_b = CampaignText(40);
  const std::string bank = "bank_deg: 40";
  text_b.replace(text_b.find(bank), bank.size(), "bank_deg: 25");
  const std::string campaign_a = WriteCampaign(a, "c.yaml", CampaignText(40));
  const std::string campaign_b = WriteCampaign(b, "c.yaml", text_b);
  RunSingle(campaign_a, a / "single.h5");
  RunSingle(campaign_b, b / "single.h5");
  const std::string rank = " run {} --out " + (a / "ranks.h5") + " --threads 1 --quiet";
  auto rank_args = [&](const std::string& campaign) {
    std::string r = rank;
    r.replace(r.find("{}"), 2, campaign);
    return Corridor() + r;
  };
  const std::string command = kMpirun + " -np 1 " + rank_args(campaign_a) + " : -np 1 " +
                              rank_args(campaign_b) + " : -np 1 " + rank_args(campaign_a) +
                              " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const h5::File ranks = h5::File::Open(a / "ranks.h5");
  const h5::File single_a = h5::File::Open(a / "single.h5");
  const h5::File single_b = h5::File::Open(b / "single.h5");
  ASSERT_EQ(ranks.OpenDataset("/trials/trial_index").Rows(), 40u);
  int from_b = 0;
  for (std::size_t k = 0; k < 40; ++k) {
    ASSERT_FALSE(SameRow(single_a, single_b, k)) << "the two bank angles must differ, trial " << k;
    const bool rank1 = k % 3 == 1;
    EXPECT_TRUE(SameRow(ranks, rank1 ? single_b : single_a, k)) << "trial " << k;
    from_b += SameRow(ranks, single_b, k) ? 1 : 0;
  }
  EXPECT_EQ(from_b, 13);  // k = 1, 4, ..., 37
}

pid_t SpawnShell(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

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

TEST(MpiRanks, AStoppedRunResumesOnThreeRanksToTheUninterruptedStore) {
  if (!HaveMpi()) GTEST_SKIP() << "no MPI in this build or no mpirun";
  ScratchDir dir("mpi-stop");
  // Three ranks of one thread fly rounds of 3 x WindowOf (64) = 192 trials
  // and look for a stop between rounds: 1200 trials give seven rounds, so a
  // stop sent once the first round is committed lands rounds before the end
  // even when this process is scheduled late on a loaded machine.
  constexpr int kTrials = 1200;
  const std::string campaign = WriteCampaign(dir, "c.yaml", CampaignText(kTrials, "{every: 40}"));
  RunSingle(campaign, dir / "single.h5");
  const std::string store = dir / "ranks.h5";
  const std::string journal = JournalPath(store);
  const std::string run = kMpirun + " -np 3 " + Corridor() + " run " + campaign + " --out " +
                          store + " --threads 1 --checkpoint-s 0 --quiet";
  // exec: the signal goes to mpirun itself, which passes SIGTERM to the ranks.
  const pid_t pid = SpawnShell("exec " + run + " > /dev/null 2>&1");
  // Wait for the first committed round (the journal grows past its header).
  std::uint64_t header = 0;
  bool finished = false;
  for (int i = 0; i < 30000; ++i) {
    const std::uint64_t size = FileSize(journal);
    if (header == 0 && size > 0) header = size;
    if (header > 0 && size > header) break;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      finished = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (finished) GTEST_SKIP() << "the run ended before it could be stopped";
  ::kill(pid, SIGTERM);
  EXPECT_NE(Wait(pid), 0);  // a stopped campaign is not a success
  ASSERT_TRUE(fs::exists(store));
  ASSERT_TRUE(fs::exists(journal));
  const StoreInfo info = ReadStoreInfo(store);
  EXPECT_FALSE(info.complete);
  EXPECT_LT(info.trials_stored, kTrials);
  {
    const h5::File f = h5::File::Open(store);
    const auto index = f.ReadDataset<std::int64_t>("/trials/trial_index");
    for (std::size_t i = 0; i < index.size(); ++i)
      EXPECT_EQ(index[i], static_cast<std::int64_t>(i));
  }
  const std::string resume = run + " --resume > /dev/null 2>&1";
  ASSERT_EQ(std::system(resume.c_str()), 0) << resume;
  EXPECT_FALSE(fs::exists(journal));
  ExpectSameStore(dir / "single.h5", store);
}

}  // namespace
}  // namespace corridor::montecarlo
