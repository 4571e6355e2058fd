// Walks every command through every exit code docs/exit-codes.md documents
// for it: 0, 1 (check, compare), 2, 3 and, for `run`, 130 and 143.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/h5/h5.h"
#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

// A coarse mission, a small open-loop campaign and its complete store,
// shared by the tests of this file.
class ExitCodes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    WriteText(Mission(), ReplaceLine(ReadText(MissionPath()), "  output_step_s: 1.0",
                                     "  output_step_s: 20.0"));
    WriteText(Campaign(12), CampaignText(12));
    WriteText(dir_->File("gate-pass.yaml"),
              "criteria:\n  - {metric: status, statistic: nonzero, at_most: 0}\n");
    WriteText(dir_->File("gate-fail.yaml"),
              "criteria:\n  - {metric: miss_distance_m, statistic: max, at_most: 0}\n");
    const RunResult r = RunCorridor({"run", Campaign(12), "--out", Store(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r;
  }
  static void TearDownTestSuite() { delete dir_; }

  // Built by appending: GCC 12 reports a false -Wrestrict for some
  // `literal + std::string` chains.
  static std::string CampaignText(int trials) {
    std::string text = "mission: m.yaml\nguidance: {mode: open-loop, bank_deg: 40}\ntrials: ";
    text.append(std::to_string(trials));
    text.append(
        "\nseed: 7\ndispersions:\n  sampling: pseudo_random\n"
        "  density: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
        "retention: all\n");
    return text;
  }
  static std::string Mission() { return dir_->File("m.yaml"); }
  static std::string Campaign(int trials) {
    std::string name = "c";
    name.append(std::to_string(trials)).append(".yaml");
    return dir_->File(name);
  }
  static std::string Store() { return dir_->File("s.h5"); }
  // A copy of the store with `change` applied through HDF5.
  template <typename Change>
  static std::string StoreVariant(const std::string& name, Change&& change) {
    const std::string path = dir_->File(name);
    fs::copy_file(Store(), path, fs::copy_options::overwrite_existing);
    h5::File f = h5::File::Open(path, h5::OpenMode::kReadWrite);
    change(f);
    return path;
  }
  static ScratchDir* dir_;
};

ScratchDir* ExitCodes::dir_ = nullptr;

TEST_F(ExitCodes, Simulate) {
  EXPECT_EQ(RunCorridor({"simulate", Mission(), "--bank-deg", "40"}).exit_code, 0);
  ExpectBadInput(RunCorridor({"simulate", Mission(), "--bank-deg", "400"}), {"--bank-deg"});
  const std::string few_steps = dir_->File("few-steps.yaml");
  WriteText(few_steps, ReplaceLine(ReadText(Mission()), "  output_step_s: 20.0",
                                   "  output_step_s: 20.0\n  max_steps: 10"));
  const RunResult failed = RunCorridor({"simulate", few_steps, "--bank-deg", "0"});
  EXPECT_EQ(failed.exit_code, 3) << failed;
}

TEST_F(ExitCodes, Optimize) {
  const std::string small = dir_->File("small.yaml");
  WriteText(small, ReplaceLine(ReadText(Mission()),
                               "  nodes: 200                    # N intervals "
                               "(N + 1 nodes), 8 s steps",
                               "  nodes: 40"));
  const RunResult ok = RunCorridor({"optimize", small});
  EXPECT_EQ(ok.exit_code, 0) << ok;
  ExpectBadInput(RunCorridor({"optimize", small, "--nodes", "2"}), {"--nodes"});
  // 3: the flight check cannot fly the optimum (the plant's step limit).
  const std::string few_steps = dir_->File("optimize-few-steps.yaml");
  WriteText(few_steps, ReplaceLine(ReplaceLine(ReadText(small), "  output_step_s: 20.0",
                                               "  output_step_s: 20.0\n  max_steps: 10"),
                                   "  max_iterations: 100", "  max_iterations: 2"));
  const RunResult unverified = RunCorridor({"optimize", few_steps});
  EXPECT_EQ(unverified.exit_code, 3) << unverified;
  EXPECT_NE(unverified.err.find("flight check failed"), std::string::npos) << unverified;
  // 3: a subproblem the solver cannot solve. The printed method (seed mode:
  // the constant-control guess, no terminal continuation, no infeasibility
  // retries) meets an infeasible first subproblem on this mission.
  const std::string seed = dir_->File("optimize-seed.yaml");
  WriteText(seed, ReplaceLine(ReadText(small), "  max_iterations: 100",
                              "  max_iterations: 100\n  method: seed"));
  const RunResult failed = RunCorridor({"optimize", seed});
  EXPECT_EQ(failed.exit_code, 3) << failed;
  EXPECT_NE(failed.out.find("solver_failure"), std::string::npos) << failed;
}

TEST_F(ExitCodes, Socp) {
  const std::string cbf = dir_->File("p.cbf");
  WriteText(cbf, "VER\n3\nOBJSENSE\nMIN\nVAR\n1 1\nL+ 1\nOBJACOORD\n1\n0 1.0\n");
  EXPECT_EQ(RunCorridor({"socp", cbf}).exit_code, 0);
  WriteText(dir_->File("bad.cbf"), "VER\n3\nVAR\n1\n");
  ExpectBadInput(RunCorridor({"socp", dir_->File("bad.cbf")}), {"bad.cbf:4", "VAR"});
}

TEST_F(ExitCodes, Run) {
  // 0 is the fixture's own run; 2:
  ExpectBadInput(RunCorridor({"run", Campaign(12), "--out", dir_->File("x.h5"), "--trials", "0"}),
                 {"--trials"});
  // 3: the journal cannot be created (a directory with content is in its place).
  const std::string blocked = dir_->File("blocked.h5");
  fs::create_directories(blocked + ".journal/keep");
  const RunResult failed = RunCorridor({"run", Campaign(12), "--out", blocked, "--quiet"});
  EXPECT_EQ(failed.exit_code, 3) << failed;
  EXPECT_NE(failed.err.find("blocked.h5.journal"), std::string::npos) << failed;
  EXPECT_FALSE(fs::exists(blocked + ".lock"));
  // 130 and 143: stopped by a signal part way; --resume continues.
  WriteText(Campaign(200), CampaignText(200));
  for (const auto& [signal_name, code] :
       std::vector<std::pair<std::string, int>>{{"INT", 130}, {"TERM", 143}}) {
    const std::string store = dir_->File(std::string("stopped-").append(signal_name) + ".h5");
    const std::string rc = dir_->File(std::string("rc-").append(signal_name));
    const std::string script =
        ShellQuote(CORRIDOR_BINARY) + " run " + ShellQuote(Campaign(200)) + " --out " +
        ShellQuote(store) + " --threads 1 --quiet > /dev/null 2>&1 & pid=$!; " + "while [ ! -e " +
        ShellQuote(store) + " ]; do sleep 0.05; done; sleep 0.5; kill -" + signal_name +
        " $pid; wait $pid; echo $? > " + ShellQuote(rc);
    ASSERT_EQ(std::system(script.c_str()), 0);
    EXPECT_EQ(ReadText(rc), std::to_string(code) + "\n") << signal_name;
    const RunResult resumed =
        RunCorridor({"run", Campaign(200), "--out", store, "--resume", "--quiet"});
    EXPECT_EQ(resumed.exit_code, 0) << resumed;
  }
}

TEST_F(ExitCodes, Rerun) {
  EXPECT_EQ(RunCorridor({"rerun", Store(), "--trial", "3"}).exit_code, 0);
  ExpectBadInput(RunCorridor({"rerun", Store(), "--trial", "12"}), {"--trial"});
  const std::string changed = StoreVariant("changed.h5", [](h5::File& f) {
    std::vector<double> miss = f.ReadDataset<double>("/trials/miss_distance_m");
    miss[3] += 1.0;
    f.DeleteLink("/trials/miss_distance_m");
    f.WriteDataset<double>("/trials/miss_distance_m", miss);
  });
  const RunResult failed = RunCorridor({"rerun", changed, "--trial", "3"});
  EXPECT_EQ(failed.exit_code, 3) << failed;
  EXPECT_NE(failed.out.find("miss_distance_m"), std::string::npos) << failed;
}

TEST_F(ExitCodes, Report) {
  EXPECT_EQ(RunCorridor({"report", Store()}).exit_code, 0);
  ExpectBadInput(RunCorridor({"report", Store(), "--confidence", "2"}), {"--confidence"});
}

TEST_F(ExitCodes, Check) {
  EXPECT_EQ(RunCorridor({"check", Store(), "--criteria", dir_->File("gate-pass.yaml")}).exit_code,
            0);
  EXPECT_EQ(RunCorridor({"check", Store(), "--criteria", dir_->File("gate-fail.yaml")}).exit_code,
            1);
  ExpectBadInput(RunCorridor({"check", Store(), "--criteria", dir_->File("none.yaml")}),
                 {"none.yaml"});
}

TEST_F(ExitCodes, Compare) {
  EXPECT_EQ(RunCorridor({"compare", Store(), Store()}).exit_code, 0);
  // Every trial of the candidate failed: a significant regression.
  const std::string worse = StoreVariant("worse.h5", [](h5::File& f) {
    std::vector<std::int32_t> status = f.ReadDataset<std::int32_t>("/trials/status");
    for (std::int32_t& s : status) s = 1;
    f.DeleteLink("/trials/status");
    f.WriteDataset<std::int32_t>("/trials/status", status);
  });
  const RunResult regressed = RunCorridor({"compare", Store(), worse});
  EXPECT_EQ(regressed.exit_code, 1) << regressed;
  ExpectBadInput(RunCorridor({"compare", Store(), Store(), "--alpha", "2"}), {"--alpha"});
}

// The two stores whose bytes crash libhdf5 1.10.8 itself (found by the
// fuzzer, scripts/fuzz/crashes/) are bad input, never a crash: every reader
// of a store runs in a child process first. `report` and `check` read the
// whole store, so both files are exit 2 naming the file; `compare` and
// `rerun` read less of it (a rerun of a trial whose row is intact may
// succeed), but none of them may die of a signal.
TEST_F(ExitCodes, StoresThatCrashTheHdf5Library) {
  const std::string dir = std::string(CORRIDOR_SOURCE_DIR) + "/scripts/fuzz/crashes/";
  for (const char* name : {"hdf5-sigsegv-seed2-input6345.h5", "hdf5-sigabrt-seed3-input14171.h5"}) {
    const std::string damaged = dir + name;
    ASSERT_TRUE(fs::exists(damaged)) << damaged;
    for (const std::vector<std::string>& command :
         {std::vector<std::string>{"report", damaged, "--out", dir_->File("damaged.html")},
          std::vector<std::string>{"check", damaged, "--criteria", dir_->File("gate-pass.yaml")}}) {
      const RunResult r = RunCorridor(command);
      EXPECT_EQ(r.exit_code, 2) << r;
      EXPECT_NE(r.err.find(name), std::string::npos) << r;
      EXPECT_NE(r.err.find("corrupt"), std::string::npos) << r;
    }
    EXPECT_FALSE(fs::exists(dir_->File("damaged.html")));
    for (const std::vector<std::string>& command :
         {std::vector<std::string>{"compare", Store(), damaged},
          std::vector<std::string>{"rerun", damaged, "--trial", "0"}}) {
      const RunResult r = RunCorridor(command);
      EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << r;
      if (r.exit_code == 2) {
        EXPECT_NE(r.err.find(name), std::string::npos) << r;
      }
    }
  }
}

TEST_F(ExitCodes, UsageMistakes) {
  ExpectBadInput(RunCorridor({}), {"command"});
  ExpectBadInput(RunCorridor({"frobnicate"}), {"unknown command 'frobnicate'"});
  ExpectBadInput(RunCorridor({"simulate", Mission(), "--no-such-flag"}), {"--no-such-flag"});
  EXPECT_EQ(RunCorridor({"--version"}).exit_code, 0);
}

}  // namespace
}  // namespace corridor::cli::test
