#include "core/solver/cbf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "core/common/error.h"
#include "tests/core/solver/test_problems.h"

namespace corridor::socp {
namespace {

// A small model with an analytic optimum: minimize x0 + 2 x1 - 3 over free
// (x0, x1, x2) subject to x0 + x1 - 1 >= 0, x1 - 0.25 >= 0 and
// (1, x0 - 0.5, x1 - 0.5) in Q: along x0 + x1 = 1 the objective is x1 - 2, so
// x1 = 0.25, x0 = 0.75 (inside the disk), objective -1.75.
const char* kSmallModel = R"(# a comment
VER
3

OBJSENSE
MIN

VAR
3 1
F 3

CON
5 2
L+ 2
Q 3

OBJACOORD
2
0 1
1 2

OBJBCOORD
-3

ACOORD
5
0 0 1
0 1 1
1 1 1
3 0 1
4 1 1

BCOORD
5
0 -1
1 -0.25
2 1
3 -0.5
4 -0.5
)";

CbfModel Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseCbf(in, "test.cbf");
}

// Parses `text`, expecting an InputError on `line`; returns the message.
std::string ExpectError(const std::string& text, int line) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.source(), "test.cbf");
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return "";
}

TEST(Cbf, ParsesAllSupportedSections) {
  const CbfModel m = Parse(kSmallModel);
  EXPECT_EQ(m.version, 3);
  EXPECT_FALSE(m.maximize);
  EXPECT_EQ(m.num_variables, 3);
  ASSERT_EQ(m.variable_cones.size(), 1u);
  EXPECT_EQ(m.variable_cones[0].domain, CbfDomain::kFree);
  EXPECT_EQ(m.num_constraints, 5);
  ASSERT_EQ(m.constraint_cones.size(), 2u);
  EXPECT_EQ(m.constraint_cones[1].domain, CbfDomain::kQuadratic);
  EXPECT_EQ(m.objective_a.size(), 2u);
  EXPECT_DOUBLE_EQ(m.objective_b, -3.0);
  EXPECT_EQ(m.a.size(), 5u);
  EXPECT_EQ(m.b.size(), 5u);
}

TEST(Cbf, SmallModelSolvesToItsAnalyticOptimum) {
  const StandardFormProgram p = ToStandardForm(Parse(kSmallModel));
  EXPECT_EQ(p.problem.cones.nonnegative, 2);
  ASSERT_EQ(p.problem.cones.second_order.size(), 1u);
  const Result r = Solve(p.problem);
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(p.objective_sign * r.objective, -1.75, 1e-8);
  EXPECT_NEAR(r.x(0), 0.75, 1e-6);
  EXPECT_NEAR(r.x(1), 0.25, 1e-6);
}

TEST(Cbf, MaximizationFlipsTheSignAndReportsInTheFileSense) {
  // max x0 + 1 s.t. x0 <= 2 (as 2 - x0 in L+), x0 in L+: objective 3.
  const std::string text =
      "VER\n3\nOBJSENSE\nMAX\nVAR\n1 1\nL+ 1\nCON\n1 1\nL+ 1\nOBJACOORD\n1\n0 1\n"
      "OBJBCOORD\n1\nACOORD\n1\n0 0 -1\nBCOORD\n1\n0 2\n";
  const StandardFormProgram p = ToStandardForm(Parse(text));
  EXPECT_EQ(p.objective_sign, -1.0);
  const Result r = Solve(p.problem);
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(p.objective_sign * r.objective, 3.0, 1e-8);
}

TEST(Cbf, RotatedAndNonpositiveDomainsAreTransformed) {
  // min t over x in L-, t free, s.t. x + 3 = 0 (L=) and (t, 1, x) in QR
  // (2 t >= x^2): t = 4.5.
  const std::string text =
      "VER\n3\nOBJSENSE\nMIN\nVAR\n2 2\nL- 1\nF 1\nCON\n4 2\nL= 1\nQR 3\n"
      "OBJACOORD\n1\n1 1\nACOORD\n3\n0 0 1\n1 1 1\n3 0 1\nBCOORD\n2\n0 3\n2 1\n";
  const StandardFormProgram p = ToStandardForm(Parse(text));
  EXPECT_EQ(p.problem.A.rows(), 1);
  EXPECT_EQ(p.problem.cones.nonnegative, 1);
  ASSERT_EQ(p.problem.cones.second_order.size(), 1u);
  EXPECT_EQ(p.problem.cones.second_order[0], 3);
  const Result r = Solve(p.problem);
  ASSERT_EQ(r.status, Status::kOptimal);
  EXPECT_NEAR(r.objective, 4.5, 1e-7);
  EXPECT_NEAR(r.x(0), -3.0, 1e-7);
}

TEST(Cbf, MalformedInputsNameTheLine) {
  // Missing VER.
  EXPECT_NE(ExpectError("OBJSENSE\nMIN\n", 1).find("VER"), std::string::npos);
  // Unknown domain on line 6 (comment lines count).
  EXPECT_NE(ExpectError("VER\n3\n# c\nVAR\n2 1\nX 2\n", 6).find("X"), std::string::npos);
  // Cone dimensions that do not add up.
  ExpectError("VER\n3\nVAR\n3 1\nF 2\n", 5);
  // Variable index out of range.
  EXPECT_NE(ExpectError("VER\n3\nVAR\n2 1\nF 2\nOBJACOORD\n1\n2 1.0\n", 8).find("out of range"),
            std::string::npos);
  // A number that is not a number.
  ExpectError("VER\n3\nVAR\n2 1\nF 2\nOBJACOORD\n1\n0 abc\n", 8);
  // Too many tokens.
  ExpectError("VER\n3\nVAR\n2 1\nF 2\nOBJACOORD\n1\n0 1 2\n", 8);
  // Truncated section: the error points at the last line read.
  EXPECT_NE(ExpectError("VER\n3\nVAR\n2 1\nF 2\nOBJACOORD\n2\n0 1\n", 8).find("end of file"),
            std::string::npos);
  // Unsupported keyword.
  ExpectError("VER\n3\nVAR\n1 1\nF 1\nPSDVAR\n1\n2\n", 6);
  // Repeated section.
  ExpectError("VER\n3\nVAR\n1 1\nF 1\nVAR\n1 1\nF 1\n", 6);
  // Bad sense.
  ExpectError("VER\n3\nOBJSENSE\nMINIMIZE\n", 4);
  // ACOORD before CON.
  ExpectError("VER\n3\nVAR\n1 1\nF 1\nACOORD\n0\n", 6);
  // Unsupported version.
  ExpectError("VER\n9\n", 2);
  // No VAR section at all.
  ExpectError("VER\n3\n", 2);
}

TEST(Cbf, MissingFileIsAnInputError) {
  try {
    ReadCbfFile("/nonexistent/dir/problem.cbf");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/dir/problem.cbf");
  }
}

TEST(Cbf, WriteReadRoundTripSolvesToTheSameObjective) {
  const testing::KnownSolution k = testing::RandomFeasible(15, 3, Cones{5, {3, 4, 1}}, 21, 22);
  std::stringstream text;
  WriteCbf(FromProblem(k.problem), text);
  const CbfModel back = ParseCbf(text, "round-trip");
  const StandardFormProgram p = ToStandardForm(back);
  // The data come back exactly (17 significant digits).
  EXPECT_EQ((Eigen::MatrixXd(p.problem.A) - Eigen::MatrixXd(k.problem.A)).norm(), 0.0);
  EXPECT_EQ((Eigen::MatrixXd(p.problem.G) - Eigen::MatrixXd(k.problem.G)).norm(), 0.0);
  EXPECT_EQ((p.problem.h - k.problem.h).norm(), 0.0);
  EXPECT_EQ((p.problem.c - k.problem.c).norm(), 0.0);
  const Result direct = Solve(k.problem);
  const Result replay = Solve(p.problem);
  ASSERT_EQ(direct.status, Status::kOptimal);
  ASSERT_EQ(replay.status, Status::kOptimal);
  EXPECT_DOUBLE_EQ(replay.objective, direct.objective);
  EXPECT_NEAR(replay.objective, k.optimal_value, 1e-6 * (1 + std::abs(k.optimal_value)));
}

// CBF has no quadratic objective: a problem with a quadratic diagonal is
// written with one epigraph cone per nonzero q_j, and the file solves to the
// same optimum (to the epigraph form's accuracy in x, sqrt of the gap).
TEST(Cbf, AQuadraticDiagonalIsWrittenAsEpigraphCones) {
  testing::KnownSolution k = testing::RandomFeasible(10, 2, Cones{4, {3}}, 31, 32);
  k.problem.quadratic = Eigen::VectorXd::LinSpaced(10, 0.0, 2.0);  // q_0 = 0: no cone
  const CbfModel model = FromProblem(k.problem);
  EXPECT_EQ(model.num_variables, 10 + 9);
  EXPECT_EQ(model.num_constraints, 2 + static_cast<int>(k.problem.G.rows()) + 3 * 9);
  std::stringstream text;
  WriteCbf(model, text);
  const StandardFormProgram p = ToStandardForm(ParseCbf(text, "quadratic"));
  EXPECT_EQ(p.problem.quadratic.size(), 0);
  const Result direct = Solve(k.problem);
  const Result replay = Solve(p.problem);
  ASSERT_EQ(direct.status, Status::kOptimal);
  ASSERT_EQ(replay.status, Status::kOptimal);
  EXPECT_NEAR(replay.objective, direct.objective, 1e-7 * (1 + std::abs(direct.objective)));
  EXPECT_LT((replay.x.head(10) - direct.x).lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(Cbf, SuiteFileRoundTripsThroughAFile) {
  const std::string source = CORRIDOR_SHARED_DIR "/socp-suite/mm-HS118.cbf";
  const CbfModel model = ReadCbfFile(source);
  const std::string path =
      (std::filesystem::temp_directory_path() / "corridor_cbf_roundtrip_test.cbf").string();
  WriteCbfFile(model, path);
  const CbfModel back = ReadCbfFile(path);
  std::remove(path.c_str());
  EXPECT_EQ(back.num_variables, model.num_variables);
  EXPECT_EQ(back.num_constraints, model.num_constraints);
  EXPECT_EQ(back.a.size(), model.a.size());
  const StandardFormProgram p1 = ToStandardForm(model);
  const StandardFormProgram p2 = ToStandardForm(back);
  const Result r1 = Solve(p1.problem);
  const Result r2 = Solve(p2.problem);
  ASSERT_EQ(r1.status, Status::kOptimal);
  ASSERT_EQ(r2.status, Status::kOptimal);
  EXPECT_DOUBLE_EQ(r1.objective, r2.objective);
  EXPECT_NEAR(r2.objective, 664.82045, 1e-6 * 664.82045);
}

}  // namespace
}  // namespace corridor::socp
