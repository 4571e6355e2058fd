#include "reports/plots.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace corridor::reports {
namespace {

TEST(PercentileBands, InterpolatesTrajectoriesStillFlying) {
  // Two straight lines y = t and y = 3 t on [0, 2], and one on [0, 1] with
  // y = 2 t: at t = 0.5 all three fly (values 0.5, 1, 1.5), at t = 2 only
  // the first two (2 and 6).
  const std::vector<double> t2{0.0, 2.0};
  const std::vector<double> t1{0.0, 1.0};
  const std::vector<double> a{0.0, 2.0};
  const std::vector<double> b{0.0, 6.0};
  const std::vector<double> c{0.0, 2.0};
  const Bands bands = PercentileBands({&t2, &t2, &t1}, {&a, &b, &c}, 5);
  ASSERT_EQ(bands.grid.size(), 5u);
  EXPECT_DOUBLE_EQ(bands.grid[1], 0.5);
  EXPECT_EQ(bands.count[1], 3u);
  EXPECT_DOUBLE_EQ(bands.p0[1], 0.5);
  EXPECT_DOUBLE_EQ(bands.p50[1], 1.0);
  EXPECT_DOUBLE_EQ(bands.p100[1], 1.5);
  // numpy: np.percentile([0.5, 1, 1.5], 5) = 0.5 + 0.1 * 0.5.
  EXPECT_DOUBLE_EQ(bands.p5[1], 0.55);
  EXPECT_EQ(bands.count[4], 2u);
  EXPECT_DOUBLE_EQ(bands.p0[4], 2.0);
  EXPECT_DOUBLE_EQ(bands.p100[4], 6.0);
  EXPECT_DOUBLE_EQ(bands.p50[4], 4.0);
}

TEST(PercentileBands, KeepsTheFirstPassageOfNonMonotonicX) {
  // x goes 0, 2, 1, 3: the sample at x = 1 (after x = 2) is dropped.
  const std::vector<double> x{0.0, 2.0, 1.0, 3.0};
  const std::vector<double> y{0.0, 2.0, 100.0, 3.0};
  const Bands bands = PercentileBands({&x}, {&y}, 4);
  ASSERT_EQ(bands.grid.size(), 4u);
  EXPECT_DOUBLE_EQ(bands.p50[1], 1.0);
  EXPECT_DOUBLE_EQ(bands.p50[2], 2.0);
}

TEST(PercentileBands, NoUsableTrajectoryGivesNoBands) {
  const std::vector<double> x{1.0};
  const std::vector<double> y{1.0};
  EXPECT_TRUE(PercentileBands({&x}, {&y}, 10).grid.empty());
  EXPECT_TRUE(PercentileBands({}, {}, 10).grid.empty());
}

TEST(Gnuplot, MissingProgramIsReportedNotThrown) {
  ::setenv("CORRIDOR_GNUPLOT", "/nonexistent/gnuplot", 1);
  std::string error;
  EXPECT_FALSE(RunGnuplot("/tmp", "/dev/null", error));
  EXPECT_NE(error.find("gnuplot"), std::string::npos) << error;
  ::unsetenv("CORRIDOR_GNUPLOT");
}

}  // namespace
}  // namespace corridor::reports
