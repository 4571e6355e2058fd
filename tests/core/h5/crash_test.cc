// What is on disk after a writer is killed with SIGKILL.
//
// KilledAfterFlush* fork a child that appends row batches to /trials-like
// columns and flushes after each batch, then appends one more batch without
// flushing and waits. The parent kills it with SIGKILL at a random round
// while it waits, reopens the file and checks that every flushed row reads
// back exactly. That is the contract File::Flush documents.
//
// KilledAtRandomMoments kills a child that appends and flushes in a loop at
// random moments. A kill between two flushes must leave every flushed row
// intact (the File::Flush contract); a kill inside H5Fflush may damage the
// file (h5.h), so those are counted and printed, not checked. Flushes are
// short, so few kills land inside one; raise CORRIDOR_H5_KILL_TRIALS (kills
// per format, default 12) to measure that case:
//   CORRIDOR_H5_KILL_TRIALS=300 test_core_h5 --gtest_filter='*KillAtRandom*'
// Results of earlier measurements are in docs/h5-crash-notes.md.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/h5/h5.h"
#include "tests/core/h5/test_util.h"

namespace corridor::h5 {
namespace {

using testing::TempDir;

constexpr std::int64_t kBatch = 7;
constexpr std::size_t kCycleColumns = 3;

double MissDistance(std::int64_t row) { return 0.25 * static_cast<double>(row) + 1.0; }
std::string Reason(std::int64_t row) {
  return row % 5 == 0 ? "" : "reason for trial " + std::to_string(row);
}

std::string ExtraName(int k) { return "trials/extra_" + std::to_string(k); }

// Creates the columns the child appends to: a trial index (fill -1), a double
// column, a string column, a 2-D per-cycle table and `extra` more double
// columns (a real /trials group has about forty).
void CreateStore(const std::string& path, int extra) {
  File file = File::Create(path, CreateMode::kTruncate);
  ExtendibleOptions index;
  index.chunk_rows = 64;
  index.fill_value = -1.0;
  file.CreateExtendible<std::int64_t>("trials/trial_index", index);
  ExtendibleOptions column;
  column.chunk_rows = 64;
  file.CreateExtendible<double>("trials/miss_distance_m", column);
  file.CreateExtendible<std::string>("trials/failure_reason", column);
  ExtendibleOptions cycles;
  cycles.chunk_rows = 64;
  cycles.columns = kCycleColumns;
  file.CreateExtendible<double>("cycles/times", cycles);
  for (int k = 0; k < extra; ++k) file.CreateExtendible<double>(ExtraName(k), column);
  file.SetAttribute("extra_columns", std::int64_t{extra});
  file.SetAttribute("trials_planned", std::int64_t{1000000});
  file.Close();
}

// The columns of a store opened for writing.
struct Columns {
  explicit Columns(File& file)
      : index(file.OpenDataset("trials/trial_index")),
        miss(file.OpenDataset("trials/miss_distance_m")),
        reason(file.OpenDataset("trials/failure_reason")),
        cycles(file.OpenDataset("cycles/times")) {
    const auto extra = file.GetAttribute<std::int64_t>("extra_columns");
    for (int k = 0; k < extra; ++k) extras.push_back(file.OpenDataset(ExtraName(k)));
  }
  Dataset index;
  Dataset miss;
  Dataset reason;
  Dataset cycles;
  std::vector<Dataset> extras;
};

// Appends rows [first, first + kBatch) to every column.
void AppendBatch(Columns& columns, std::int64_t first) {
  std::vector<std::int64_t> rows;
  std::vector<double> misses;
  std::vector<std::string> reasons;
  std::vector<double> cycle_rows;
  for (std::int64_t row = first; row < first + kBatch; ++row) {
    rows.push_back(row);
    misses.push_back(MissDistance(row));
    reasons.push_back(Reason(row));
    for (std::size_t c = 0; c < kCycleColumns; ++c) {
      cycle_rows.push_back(static_cast<double>(row) + 0.1 * static_cast<double>(c));
    }
  }
  columns.miss.Append(misses);
  columns.reason.Append(reasons);
  columns.cycles.Append(cycle_rows);
  for (Dataset& extra : columns.extras) extra.Append(misses);
  columns.index.Append(rows);
}

// Child side of the protocol. After each flushed batch it reports the number
// of flushed rows on `report_fd`, appends one unflushed batch, and waits for
// a byte on `go_fd`. Never returns.
[[noreturn]] void RunWriter(const std::string& path, int report_fd, int go_fd) {
  try {
    File file = File::Open(path, OpenMode::kReadWrite);
    Columns columns(file);
    std::int64_t rows = 0;
    for (;;) {
      AppendBatch(columns, rows);
      rows += kBatch;
      file.Flush();
      const std::int64_t flushed = rows;
      AppendBatch(columns, rows);  // left unflushed
      rows += kBatch;
      if (::write(report_fd, &flushed, sizeof flushed) != sizeof flushed) ::_exit(4);
      char go = 0;
      if (::read(go_fd, &go, 1) != 1) ::_exit(0);
    }
  } catch (...) {
    ::_exit(3);
  }
}

// Checks that the first `flushed` rows of every column read back exactly.
void ExpectFlushedRows(const File& file, std::int64_t flushed) {
  const auto n = static_cast<std::size_t>(flushed);
  const auto index = file.ReadDataset<std::int64_t>("trials/trial_index");
  const auto miss = file.ReadDataset<double>("trials/miss_distance_m");
  const auto reason = file.ReadDataset<std::string>("trials/failure_reason");
  const Dataset cycles_ds = file.OpenDataset("cycles/times");
  ASSERT_GE(index.size(), n);
  ASSERT_GE(miss.size(), n);
  ASSERT_GE(reason.size(), n);
  ASSERT_GE(cycles_ds.Rows(), n);
  const auto cycles = cycles_ds.ReadRows<double>(0, n);
  const auto extra = file.GetAttribute<std::int64_t>("extra_columns");
  for (int k = 0; k < extra; ++k) {
    const auto values = file.ReadDataset<double>(ExtraName(k));
    ASSERT_GE(values.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(values[i], MissDistance(static_cast<std::int64_t>(i))) << ExtraName(k);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = static_cast<std::int64_t>(i);
    ASSERT_EQ(index[i], row) << "row " << i;
    ASSERT_EQ(miss[i], MissDistance(row)) << "row " << i;
    ASSERT_EQ(reason[i], Reason(row)) << "row " << i;
    ASSERT_EQ(cycles[i * kCycleColumns + 2], static_cast<double>(row) + 0.2) << "row " << i;
  }
  EXPECT_EQ(file.GetAttribute<std::int64_t>("trials_planned"), 1000000);
}

// Runs the writer in a child, lets it flush `rounds` batches and kills it
// with SIGKILL while it waits. Returns the rows known to be flushed.
std::int64_t RunAndKill(const std::string& path, int rounds) {
  int report[2];
  int go[2];
  if (::pipe(report) != 0 || ::pipe(go) != 0) {
    ADD_FAILURE() << "pipe failed";
    return -1;
  }
  const pid_t child = ::fork();
  if (child < 0) {
    ADD_FAILURE() << "fork failed";
    return -1;
  }
  if (child == 0) {
    ::close(report[0]);
    ::close(go[1]);
    RunWriter(path, report[1], go[0]);
  }
  ::close(report[1]);
  ::close(go[0]);
  std::int64_t flushed = 0;
  for (int round = 0; round < rounds; ++round) {
    std::int64_t value = 0;
    if (::read(report[0], &value, sizeof value) != sizeof value) {
      ADD_FAILURE() << "writer died in round " << round;
      break;
    }
    flushed = value;
    if (round + 1 < rounds) {
      const char token = 1;
      if (::write(go[1], &token, 1) != 1) ADD_FAILURE() << "cannot signal the writer";
    }
  }
  // The writer now waits in read(2) with one unflushed batch in its caches.
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
  ::close(report[0]);
  ::close(go[1]);
  return flushed;
}

TEST(H5Crash, KilledAfterFlushKeepsEveryFlushedRow) {
  TempDir dir;
  const std::string path = dir.File("store_v18.h5");
  std::mt19937 random(18);
  for (int attempt = 0; attempt < 3; ++attempt) {
    CreateStore(path, 8);
    const int rounds = std::uniform_int_distribution<int>(1, 40)(random);
    const std::int64_t flushed = RunAndKill(path, rounds);
    ASSERT_EQ(flushed, rounds * 2 * kBatch - kBatch);
    // A 1.8-format file opens normally after its writer was killed.
    File file = File::Open(path);
    ExpectFlushedRows(file, flushed);
    file.Close();
    // The campaign can resume writing where the flushed rows end.
    File resumed = File::Open(path, OpenMode::kReadWrite);
    Dataset index = resumed.OpenDataset("trials/trial_index");
    index.Resize(static_cast<std::size_t>(flushed));
    index.Append(std::vector<std::int64_t>{flushed});
    resumed.Close();
    EXPECT_EQ(File::Open(path).OpenDataset("trials/trial_index").Rows(),
              static_cast<std::size_t>(flushed + 1));
  }
}

TEST(H5Crash, H5pyReadsFlushedRowsOfAKilledWriter) {
  if (!testing::HaveH5py()) GTEST_SKIP() << "/usr/bin/python3 with h5py is not available";
  TempDir dir;
  const std::string path = dir.File("store_h5py.h5");
  CreateStore(path, 0);
  const std::int64_t flushed = RunAndKill(path, 9);
  ASSERT_EQ(flushed, 9 * 2 * kBatch - kBatch);
  const std::string script = R"PY(
import sys, h5py
flushed = int(sys.argv[1].split(':')[1])
f = h5py.File(sys.argv[1].split(':')[0], 'r')
idx = f['trials/trial_index'][:]
miss = f['trials/miss_distance_m'][:]
assert len(idx) >= flushed and len(miss) >= flushed
for i in range(flushed):
    assert idx[i] == i and miss[i] == 0.25 * i + 1.0, i
print('h5py read', flushed, 'flushed rows')
)PY";
  EXPECT_EQ(testing::RunPython(dir, script, path + ":" + std::to_string(flushed)), 0);
}

// ---------------------------------------------------------------------------
// Kills at random moments.
// ---------------------------------------------------------------------------

// Outcome of one kill, as seen by a reader of the file afterwards.
enum class Outcome { kIntact, kDamaged };

// Reads every column completely and compares the first `flushed` rows.
Outcome Inspect(const std::string& path, std::int64_t flushed) {
  try {
    const File file = File::Open(path);
    const auto index = file.ReadDataset<std::int64_t>("trials/trial_index");
    const auto miss = file.ReadDataset<double>("trials/miss_distance_m");
    const auto reason = file.ReadDataset<std::string>("trials/failure_reason");
    const auto cycles = file.ReadDataset<double>("cycles/times");
    const auto n = static_cast<std::size_t>(flushed);
    if (index.size() < n || miss.size() < n || reason.size() < n ||
        cycles.size() < n * kCycleColumns) {
      std::cout << "  damaged: flushed rows missing\n";
      return Outcome::kDamaged;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto row = static_cast<std::int64_t>(i);
      if (index[i] != row || miss[i] != MissDistance(row) || reason[i] != Reason(row)) {
        std::cout << "  damaged: flushed row " << i << " reads back wrong\n";
        return Outcome::kDamaged;
      }
    }
    const auto extra = file.GetAttribute<std::int64_t>("extra_columns");
    for (int k = 0; k < extra; ++k) {
      const auto values = file.ReadDataset<double>(ExtraName(k));
      for (std::size_t i = 0; i < n; ++i) {
        if (i >= values.size() || values[i] != MissDistance(static_cast<std::int64_t>(i))) {
          std::cout << "  damaged: " << ExtraName(k) << " row " << i << " missing or wrong\n";
          return Outcome::kDamaged;
        }
      }
    }
    return Outcome::kIntact;
  } catch (const std::exception& e) {
    std::cout << "  damaged: " << std::string(e.what()).substr(0, 300) << "\n";
    return Outcome::kDamaged;
  }
}

TEST(H5Crash, KilledAtRandomMomentsBetweenFlushesKeepsEveryFlushedRow) {
  int trials = 12;
  if (const char* env = std::getenv("CORRIDOR_H5_KILL_TRIALS")) trials = std::atoi(env);
  TempDir dir;
  const std::string path = dir.File("random_kill.h5");
  // Shared with the child: 1 while it is inside File::Flush, else 0; and the
  // rows flushed so far.
  auto* shared = static_cast<volatile std::int64_t*>(
      ::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(shared, MAP_FAILED);
  std::mt19937 random(2026);
  {
    int intact[2] = {0, 0};
    int damaged[2] = {0, 0};
    for (int trial = 0; trial < trials; ++trial) {
      CreateStore(path, 36);
      shared[0] = 0;
      shared[1] = 0;
      const pid_t child = ::fork();
      ASSERT_GE(child, 0);
      if (child == 0) {
        try {
          File file = File::Open(path, OpenMode::kReadWrite);
          Columns columns(file);
          for (std::int64_t rows = 0;; rows += kBatch) {
            AppendBatch(columns, rows);
            shared[0] = 1;
            file.Flush();
            shared[1] = rows + kBatch;
            shared[0] = 0;
          }
        } catch (...) {
          ::_exit(3);
        }
      }
      const int delay_us = std::uniform_int_distribution<int>(2000, 60000)(random);
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
      ::kill(child, SIGKILL);
      const bool in_flush = shared[0] != 0;
      const std::int64_t flushed = shared[1];
      int status = 0;
      ::waitpid(child, &status, 0);
      if (Inspect(path, flushed) == Outcome::kIntact) {
        ++intact[in_flush ? 1 : 0];
      } else {
        ++damaged[in_flush ? 1 : 0];
      }
    }
    std::cout << "killed outside H5Fflush " << intact[0] << " intact / " << damaged[0]
              << " damaged; killed inside H5Fflush " << intact[1] << " intact / " << damaged[1]
              << " damaged\n";
    EXPECT_EQ(damaged[0], 0) << "a kill between two flushes damaged flushed rows";
    EXPECT_GT(intact[0] + damaged[0], 0) << "no kill landed between two flushes";
  }
  ::munmap(const_cast<std::int64_t*>(shared), 4096);
}

}  // namespace
}  // namespace corridor::h5
