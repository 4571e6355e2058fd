// End-to-end tests of `corridor socp` (cli/socp_command.cc): the JSON of one
// conic solve on the external suite (shared/socp-suite), the objective's sense
// and constant term on small hand-written problems, infeasibility reported as
// a status, and malformed CBF files exiting 2 with the file and line named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/cli/cli_test_util.h"

namespace corridor::cli::test {
namespace {

const std::vector<std::string>& Statuses() {
  static const std::vector<std::string> s = {"optimal",
                                             "optimal_inaccurate",
                                             "primal_infeasible",
                                             "dual_infeasible",
                                             "primal_infeasible_inaccurate",
                                             "dual_infeasible_inaccurate",
                                             "max_iterations",
                                             "numerical_error"};
  return s;
}

// Checks the contract's keys of one conic solve, in the documented order.
void ExpectSolveKeys(const nlohmann::json& j) {
  ASSERT_TRUE(j.is_object());
  const std::vector<std::string> keys = {"status",          "objective",     "iterations",
                                         "primal_residual", "dual_residual", "gap",
                                         "solve_time_s",    "variables",     "constraints"};
  for (const std::string& key : keys) EXPECT_TRUE(j.contains(key)) << key << " in " << j.dump();
  ASSERT_TRUE(j["status"].is_string());
  EXPECT_NE(std::find(Statuses().begin(), Statuses().end(), j["status"].get<std::string>()),
            Statuses().end())
      << j["status"];
  EXPECT_TRUE(j["objective"].is_number() || j["objective"].is_null());
  EXPECT_TRUE(j["iterations"].is_number_integer());
  EXPECT_TRUE(j["variables"].is_number_integer());
  EXPECT_TRUE(j["constraints"].is_number_integer());
  ExpectFiniteNumbers(j, {"/primal_residual", "/dual_residual", "/gap", "/solve_time_s"});
  EXPECT_GE(j["solve_time_s"].get<double>(), 0.0);
}

RunResult Socp(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"socp"};
  all.insert(all.end(), args.begin(), args.end());
  return RunCorridor(all);
}

TEST(SocpCommand, Hs21JsonHasTheContractKeysAndValues) {
  const RunResult r = Socp({SocpSuitePath("mm-HS21.cbf"), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ExpectSolveKeys(j);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_NEAR(j["objective"].get<double>(), -99.96, 1e-6 * 99.96);
  EXPECT_GT(j["iterations"].get<int>(), 0);
  EXPECT_LT(j["primal_residual"].get<double>(), 1e-6);
  EXPECT_LT(j["dual_residual"].get<double>(), 1e-6);
  EXPECT_LT(std::abs(j["gap"].get<double>()), 1e-6);
  // HS21 as an SOCP: 3 variables; 3 + 2 linear rows and one rotated cone of 4.
  EXPECT_EQ(j["variables"], 3);
  EXPECT_EQ(j["constraints"], 9);
  // The documented key order, as printed.
  const std::size_t status_at = r.out.find("\"status\"");
  const std::size_t constraints_at = r.out.find("\"constraints\"");
  EXPECT_LT(status_at, r.out.find("\"objective\""));
  EXPECT_LT(r.out.find("\"solve_time_s\""), constraints_at);
}

// The whole external suite through the command line: every problem reaches
// its reference value (shared/socp-suite/README.md) to 6 significant digits.
struct SuiteProblem {
  const char* file;
  double optimum;
  double relative_tolerance;  // the reference's own precision when coarser
};

void PrintTo(const SuiteProblem& p, std::ostream* os) { *os << p.file; }

class SocpSuite : public ::testing::TestWithParam<SuiteProblem> {};

TEST_P(SocpSuite, ReachesTheReferenceOptimum) {
  const SuiteProblem& p = GetParam();
  const RunResult r = Socp({SocpSuitePath(p.file), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ExpectSolveKeys(j);
  EXPECT_EQ(j["status"], "optimal");
  ASSERT_TRUE(j["objective"].is_number());
  EXPECT_NEAR(j["objective"].get<double>(), p.optimum, p.relative_tolerance * std::abs(p.optimum));
}

INSTANTIATE_TEST_SUITE_P(Shared, SocpSuite,
                         ::testing::Values(SuiteProblem{"dimacs-nb.cbf", -0.05070309, 1e-6},
                                           SuiteProblem{"dimacs-qssp30.cbf", -6.496675, 1e-6},
                                           SuiteProblem{"dimacs-nql30.cbf", -0.9460, 1e-4},
                                           SuiteProblem{"mm-HS21.cbf", -99.96, 1e-6},
                                           SuiteProblem{"mm-HS35.cbf", 0.1111111, 1e-6},
                                           SuiteProblem{"mm-HS118.cbf", 664.82045, 1e-6},
                                           SuiteProblem{"mm-QAFIRO.cbf", -1.5907818, 1e-6},
                                           SuiteProblem{"mm-CVXQP1_S.cbf", 11590.718, 1e-6},
                                           SuiteProblem{"mm-DUAL1.cbf", 0.0350130, 1e-5},
                                           SuiteProblem{"mm-QPCBLEND.cbf", -0.0078425, 1e-5}),
                         [](const ::testing::TestParamInfo<SuiteProblem>& param_info) {
                           std::string name = param_info.param.file;
                           name = name.substr(0, name.size() - 4);
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

// maximize 5 - x subject to x - 2 >= 0: the optimum 3 is reported with the
// file's sense and constant term.
constexpr const char* kMaxProblem =
    "VER\n3\n\n"
    "OBJSENSE\nMAX\n\n"
    "VAR\n1 1\nF 1\n\n"
    "CON\n1 1\nL+ 1\n\n"
    "OBJACOORD\n1\n0 -1\n\n"
    "OBJBCOORD\n5\n\n"
    "ACOORD\n1\n0 0 1\n\n"
    "BCOORD\n1\n0 -2\n";

TEST(SocpCommand, ObjectiveFollowsSenseAndConstant) {
  ScratchDir dir;
  const std::string file = dir.File("max.cbf");
  WriteText(file, kMaxProblem);
  const RunResult r = Socp({file, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ExpectSolveKeys(j);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_NEAR(j["objective"].get<double>(), 3.0, 1e-6);
  EXPECT_EQ(j["variables"], 1);
  EXPECT_EQ(j["constraints"], 1);
}

// x >= 2 and x <= 1: infeasibility is an outcome, reported as a status with
// a null objective (JSON has no infinity), not an error.
TEST(SocpCommand, InfeasibleProblemReportsItsStatus) {
  ScratchDir dir;
  const std::string file = dir.File("infeasible.cbf");
  WriteText(file,
            "VER\n3\n\nOBJSENSE\nMIN\n\nVAR\n1 1\nF 1\n\nCON\n2 2\nL+ 1\nL- 1\n\n"
            "OBJACOORD\n1\n0 1\n\nACOORD\n2\n0 0 1\n1 0 1\n\nBCOORD\n2\n0 -2\n1 -1\n");
  const RunResult r = Socp({file, "--json"});
  EXPECT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ExpectSolveKeys(j);
  EXPECT_EQ(j["status"], "primal_infeasible");
  EXPECT_TRUE(j["objective"].is_null());
}

TEST(SocpCommand, UnboundedProblemReportsItsStatus) {
  ScratchDir dir;
  const std::string file = dir.File("unbounded.cbf");
  WriteText(file, "VER\n3\n\nOBJSENSE\nMIN\n\nVAR\n1 1\nF 1\n\nOBJACOORD\n1\n0 1\n");
  const RunResult r = Socp({file, "--json"});
  EXPECT_EQ(r.exit_code, 0) << r;
  const nlohmann::json j = ParseOneObject(r.out);
  ExpectSolveKeys(j);
  EXPECT_EQ(j["status"], "dual_infeasible");
  EXPECT_TRUE(j["objective"].is_null());
}

TEST(SocpCommand, RepeatSolvesAgainAndAgrees) {
  const RunResult once = Socp({SocpSuitePath("mm-HS35.cbf"), "--json"});
  const RunResult thrice = Socp({SocpSuitePath("mm-HS35.cbf"), "--json", "--repeat", "3"});
  ASSERT_EQ(once.exit_code, 0) << once;
  ASSERT_EQ(thrice.exit_code, 0) << thrice;
  const nlohmann::json a = ParseOneObject(once.out);
  const nlohmann::json b = ParseOneObject(thrice.out);
  ExpectSolveKeys(b);
  // The solver is deterministic: the same outcome, only the time differs.
  EXPECT_EQ(a["status"], b["status"]);
  EXPECT_EQ(a["objective"], b["objective"]);
  EXPECT_EQ(a["iterations"], b["iterations"]);
  EXPECT_GT(b["solve_time_s"].get<double>(), 0.0);
}

TEST(SocpCommand, TextOutputWithoutJson) {
  const RunResult r = Socp({SocpSuitePath("mm-HS21.cbf")});
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_NE(r.out.front(), '{') << r;
  EXPECT_NE(r.out.find("optimal"), std::string::npos) << r;
  EXPECT_NE(r.out.find("-99.96"), std::string::npos) << r;
}

// --- bad usage and bad input: exit 2 naming the file and line ---------------

TEST(SocpBadInput, RepeatMustBePositive) {
  ExpectBadInput(Socp({SocpSuitePath("mm-HS21.cbf"), "--json", "--repeat", "0"}), {"--repeat"});
  ExpectBadInput(Socp({SocpSuitePath("mm-HS21.cbf"), "--repeat", "two"}), {"--repeat"});
}

TEST(SocpBadInput, NonexistentFile) {
  ScratchDir dir;
  const std::string missing = dir.File("missing.cbf");
  ExpectBadInput(Socp({missing, "--json"}), {missing});
}

TEST(SocpBadInput, EmptyFile) {
  ScratchDir dir;
  const std::string file = dir.File("empty.cbf");
  WriteText(file, "");
  ExpectBadInput(Socp({file, "--json"}), {file});
}

// One malformed variant of mm-HS21.cbf and the line its error is on.
struct MalformedCbf {
  const char* name;
  const char* line;         // the line of mm-HS21.cbf to replace
  const char* replacement;  // its replacement
  int error_line;           // 1-based line stderr must name
  const char* keyword;      // the section stderr must name
};

void PrintTo(const MalformedCbf& m, std::ostream* os) { *os << m.name; }

class SocpMalformedCbf : public ::testing::TestWithParam<MalformedCbf> {};

TEST_P(SocpMalformedCbf, ExitsTwoNamingTheLine) {
  const MalformedCbf& m = GetParam();
  ScratchDir dir;
  const std::string file = dir.File(std::string(m.name) + ".cbf");
  const std::string original = ReadText(SocpSuitePath("mm-HS21.cbf"));
  WriteText(file, ReplaceLine(original, m.line, m.replacement));
  const RunResult r = Socp({file, "--json"});
  ExpectBadInput(r, {file + ":" + std::to_string(m.error_line), m.keyword});
}

// Line numbers of mm-HS21.cbf: 8 VAR, 12 CON, 13 "9 3", 28 "0 1 -1", 30 "2 1 1".
INSTANTIATE_TEST_SUITE_P(
    Variants, SocpMalformedCbf,
    ::testing::Values(MalformedCbf{"unknown_keyword", "VAR", "VARS", 8, "VARS"},
                      MalformedCbf{"count_not_integer", "9 3", "9 x", 13, "CON"},
                      MalformedCbf{"coefficient_not_number", "2 1 1", "2 1 one", 30, "ACOORD"},
                      MalformedCbf{"index_out_of_range", "0 1 -1", "0 7 -1", 28, "ACOORD"},
                      MalformedCbf{"unknown_cone", "QR 4", "SDP 4", 16, "CON"}),
    [](const ::testing::TestParamInfo<MalformedCbf>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace corridor::cli::test
