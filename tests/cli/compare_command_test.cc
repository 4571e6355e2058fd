// Tests of cli/compare_command.cc through the `corridor` binary: two small
// open-loop campaigns of the same 12 density draws, flown at 20 and 25 deg of
// constant bank. The steeper bank lands every trial farther downrange short of
// the target, so every miss of the candidate exceeds every miss of the
// baseline: a complete separation, whose two-sample Kolmogorov-Smirnov p
// value is exact and known, P(D = 1) = 2 / C(24, 12).
#include <gtest/gtest.h>

#include <string>

#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

class CompareCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    for (const std::string bank : {"20", "25"}) {
      const RunResult r = RunOpenLoopCampaign(*dir_, "c" + bank + ".yaml", bank, 12, Store(bank));
      ASSERT_EQ(r.exit_code, 0) << r;
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Store(const std::string& bank) { return dir_->File("s" + bank + ".h5"); }
  static ScratchDir* dir_;
};
ScratchDir* CompareCommand::dir_ = nullptr;

TEST_F(CompareCommand, AStoreAgainstItselfHasNoSignificantChange) {
  const RunResult r = RunCorridor({"compare", Store("20"), Store("20"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  EXPECT_TRUE(j.at("campaign_differences").empty());
  int tested = 0;
  for (const auto& [name, m] : j.at("metrics").items()) {
    EXPECT_FALSE(m.at("significant").get<bool>()) << name;
    EXPECT_FALSE(m.at("regression").get<bool>()) << name;
    if (m.at("tested").get<bool>()) {
      ++tested;
      EXPECT_DOUBLE_EQ(m.at("shift_median").get<double>(), 0.0) << name;
    }
  }
  EXPECT_GT(tested, 5);
}

TEST_F(CompareCommand, AFartherMissIsARegressionWithTheExactSeparationPValue) {
  const RunResult r = RunCorridor({"compare", Store("20"), Store("25"), "--json"});
  EXPECT_EQ(r.exit_code, 1) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  const nlohmann::json& miss = j.at("metrics").at("miss_distance_m");
  EXPECT_EQ(miss.at("direction"), "higher-is-worse");
  EXPECT_TRUE(miss.at("regression").get<bool>());
  EXPECT_GT(miss.at("candidate").at("median").get<double>(),
            miss.at("baseline").at("median").get<double>());
  // C(24, 12) = 2704156.
  EXPECT_DOUBLE_EQ(miss.at("ks").at("statistic").get<double>(), 1.0);
  EXPECT_NEAR(miss.at("ks").at("p_value").get<double>(), 2.0 / 2704156.0, 1e-12);
  EXPECT_DOUBLE_EQ(miss.at("mann_whitney").at("probability_candidate_greater").get<double>(), 1.0);
  // The stores differ in their guidance block: a warning, or bad input when
  // the same campaign is required.
  EXPECT_FALSE(j.at("campaign_differences").empty());
  ExpectBadInput(RunCorridor({"compare", Store("20"), Store("25"), "--same-campaign"}),
                 {"guidance"});
}

}  // namespace
}  // namespace corridor::cli::test
