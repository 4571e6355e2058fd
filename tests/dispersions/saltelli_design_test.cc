#include "dispersions/saltelli_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "dispersions/dispersion_set.h"

namespace corridor::dispersions {
namespace {

TEST(SaltelliDesign, LaysOutRowGroupsOneAfterTheOther) {
  const SaltelliDesign design(5, 3);
  EXPECT_EQ(design.group_size(), 5u);
  EXPECT_EQ(design.trials(), 25u);
  std::set<std::pair<std::int64_t, std::uint64_t>> seen;
  for (std::uint64_t t = 0; t < design.trials(); ++t) {
    const DesignCoordinates c = design.Locate(t);
    EXPECT_EQ(c.row, t / 5);
    EXPECT_EQ(c.matrix, static_cast<std::int64_t>(t % 5));
    EXPECT_EQ(design.TrialOf(c.row, c.matrix), t);
    seen.insert({c.matrix, c.row});
  }
  EXPECT_EQ(seen.size(), 25u);  // every (matrix, row) exactly once
  EXPECT_THROW(design.TrialOf(0, 5), ApiError);
  EXPECT_THROW(design.TrialOf(0, -1), ApiError);
  EXPECT_THROW(SaltelliDesign(0, 3), ApiError);
  EXPECT_THROW(SaltelliDesign(4, 0), ApiError);
}

// The defining structure: A and B are independent points of the base
// sampler (dimensions 0..d-1 and d..2d-1 of the same point), and column i of
// A_B^(i) comes from B while its other columns come from A.
TEST(SaltelliDesign, ColumnIOfABiIsFromBTheRestFromA) {
  constexpr std::size_t d = 4;
  const SaltelliDesign design(16, d);
  for (const SamplingMethod m : {SamplingMethod::kPseudoRandom, SamplingMethod::kSobol}) {
    const auto base = MakeSampler(m, 99, 1);
    for (std::uint64_t row = 0; row < 16; ++row) {
      std::vector<double> a(d), b(d);
      for (std::size_t k = 0; k < d; ++k) {
        a[k] = design.Uniform(*base, design.TrialOf(row, 0), k);
        b[k] = design.Uniform(*base, design.TrialOf(row, 1), k);
        EXPECT_EQ(a[k], base->Uniform(row, k));
        EXPECT_EQ(b[k], base->Uniform(row, d + k));
        EXPECT_NE(a[k], b[k]);
      }
      for (std::size_t i = 0; i < d; ++i) {
        const std::uint64_t t = design.TrialOf(row, 2 + static_cast<std::int64_t>(i));
        for (std::size_t k = 0; k < d; ++k) {
          EXPECT_EQ(design.Uniform(*base, t, k), k == i ? b[k] : a[k])
              << SamplingMethodName(m) << " row " << row << " A_B^(" << i << ") column " << k;
          EXPECT_EQ(design.TakesColumnFromB(t, k), k == i);
        }
      }
    }
  }
  EXPECT_THROW(design.Uniform(*MakeSampler(SamplingMethod::kPseudoRandom, 1, 1), 0, d), ApiError);
}

// The same structure through DispersionSet::Sample, in the parameters'
// units: the trial's inputs are its matrix row, a pure function of (seed,
// trial) whatever the planned count.
TEST(SaltelliDesign, DispersionSetSamplesTheDesign) {
  DispersionSet set = Table61(SamplingMethod::kSobol);
  set.SetSaltelliDesign(8);
  ASSERT_TRUE(set.saltelli_design().has_value());
  const std::vector<std::string> dims = set.SamplerDimensions();
  ASSERT_EQ(set.saltelli_design()->dimensions(), dims.size());
  const std::uint64_t g = dims.size() + 2;
  for (std::uint64_t row = 0; row < 8; ++row) {
    const TrialInputs a = set.Sample(5, row * g, 1);
    const TrialInputs b = set.Sample(5, row * g + 1, 1);
    for (std::size_t i = 0; i < dims.size(); ++i) {
      const TrialInputs ab = set.Sample(5, row * g + 2 + i, 7);  // the planned count is unused
      for (std::size_t k = 0; k < dims.size(); ++k) {
        EXPECT_EQ(ab.values.at(dims[k]), (k == i ? b : a).values.at(dims[k]));
      }
      EXPECT_NE(a.values.at(dims[i]), b.values.at(dims[i]));
    }
  }
}

TEST(SaltelliDesign, DispersionSetRejectsWhatTheDesignCannotHold) {
  DispersionSet lhs = Table61(SamplingMethod::kLatinHypercube);
  EXPECT_THROW(lhs.SetSaltelliDesign(8), ApiError);
  DispersionSet empty;
  EXPECT_THROW(empty.SetSaltelliDesign(8), ApiError);
  DispersionSet grouped;
  Eigen::MatrixXd cov(2, 2);
  cov << 1.0, 0.5, 0.5, 1.0;
  grouped.AddGroup("entry", {"initial_altitude_m", "initial_speed_m_s"},
                   MultivariateNormal(Eigen::VectorXd::Zero(2), cov));
  grouped.AddScalar("density", ScalarDistribution::Uniform(-0.05, 0.05));
  EXPECT_THROW(grouped.SetSaltelliDesign(8), ApiError);
  // A parameter added after the design changes its columns: refused at Sample.
  DispersionSet late;
  late.AddScalar("density", ScalarDistribution::Uniform(-0.05, 0.05));
  late.SetSaltelliDesign(2);
  late.AddScalar("navigation_altitude_m", ScalarDistribution::Uniform(-1.0, 1.0));
  EXPECT_NO_THROW(late.Sample(1, 0, 1));  // navigation errors are not design columns
  late.AddScalar("cl", ScalarDistribution::Uniform(-0.05, 0.05));
  EXPECT_THROW(late.Sample(1, 0, 1), ApiError);
}

// Without a design nothing changed: the inputs of the shipped offline
// campaign's first trials (Table 6.1, Latin hypercube over 200 trials, seed
// 20261212) are those the code before the Saltelli design drew, as stored in
// a 200-trial store of it (h5py, repr of /trials/inputs/<name>[0:3]).
TEST(SaltelliDesign, PlainCampaignsDrawTheSameInputsAsBefore) {
  const DispersionSet set = Table61(SamplingMethod::kLatinHypercube);
  const std::vector<std::pair<std::string, std::vector<double>>> before = {
      {"cd", {1.0200157618742844, 1.0137764789948964, 0.9612782678974526}},
      {"cl", {0.964723827894881, 1.0449462512709127, 0.9803368900302033}},
      {"density", {1.0286172350178728, 0.9871994909009785, 1.0494197027401555}},
      {"initial_altitude_m", {58.273993729751055, 23.084567847271586, 29.234078446357927}},
      {"initial_flight_path_deg",
       {-0.012915996574562327, -0.01956504855142215, -0.04192674182575402}},
      {"initial_heading_deg", {0.01756920245882912, -0.03678688349403546, -0.0005933673058340638}},
      {"initial_latitude_deg", {0.004776345390644275, -0.04388266584111023, 0.039075265844254956}},
      {"initial_longitude_deg", {0.042379799948119315, 0.008285956037616934, 0.038645996964974186}},
      {"initial_speed_m_s", {14.367798666568163, 11.820444718248744, -7.533802369237945}},
  };
  for (std::uint64_t k = 0; k < 3; ++k) {
    const TrialInputs inputs = set.Sample(20261212, k, 200);
    for (const auto& [name, values] : before) {
      EXPECT_EQ(inputs.values.at(name), values[k]) << name << " trial " << k;
    }
  }
}

}  // namespace
}  // namespace corridor::dispersions
