// Interior-point solve time on SOCPs shaped like the trapezoidal
// transcription of an entry trajectory: N nodes, 7 states + 1 control per
// node, banded (trapezoidal) dynamics equalities of a stable linear
// time-varying system, box bounds on states and controls, a trust-region cone
// of dimension 8 on the state deviation at every node, linear terminal
// constraints and a linear objective.
//
// BM_CbfFile solves stored problems instead: two tracking QCQPs of the
// offline flight (tests/core/solver/data) and the shared SOCP suite
// (../shared/socp-suite), setup included, and reports the iterations.
//
// Run: bench_core_solver --benchmark_repetitions=3

#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/solver/cbf.h"
#include "core/solver/problem_builder.h"
#include "core/solver/socp.h"

namespace corridor::socp {
namespace {

constexpr int kStates = 7;

// Builds the problem for N nodes; `perturbation` scales a change of the
// dynamics values (same pattern) for the re-solve benchmark.
Problem EntryShapedProblem(int nodes, double perturbation) {
  std::mt19937 rng(2026);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double h = 1.0 / nodes;
  // A_k = A0 + 0.2 sin(k h) A1 with A0 stable (negative definite symmetric part).
  Eigen::MatrixXd A0 =
      Eigen::MatrixXd::NullaryExpr(kStates, kStates, [&]() { return normal(rng); });
  A0 = 0.5 * (A0 - A0.transpose()) - Eigen::MatrixXd::Identity(kStates, kStates);
  const Eigen::MatrixXd A1 =
      Eigen::MatrixXd::NullaryExpr(kStates, kStates, [&]() { return 0.3 * normal(rng); });
  const Eigen::VectorXd B0 = Eigen::VectorXd::NullaryExpr(kStates, [&]() { return normal(rng); });
  auto a_k = [&](int k) {
    return Eigen::MatrixXd(A0 + (0.2 * std::sin(k * h * 3.0) + perturbation) * A1);
  };
  auto b_k = [&](int k) { return Eigen::VectorXd((1.0 + 0.1 * std::cos(k * h * 2.0)) * B0); };
  // Reference trajectory from the same trapezoidal rule with u_k = sin(4 k h).
  std::vector<Eigen::VectorXd> x_ref(static_cast<std::size_t>(nodes));
  std::vector<double> u_ref(static_cast<std::size_t>(nodes));
  x_ref[0] = Eigen::VectorXd::Ones(kStates);
  for (int k = 0; k < nodes; ++k) u_ref[static_cast<std::size_t>(k)] = std::sin(4.0 * k * h);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(kStates, kStates);
  for (int k = 0; k + 1 < nodes; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const Eigen::VectorXd rhs = (I + 0.5 * h * a_k(k)) * x_ref[uk] +
                                0.5 * h * (b_k(k) * u_ref[uk] + b_k(k + 1) * u_ref[uk + 1]);
    x_ref[uk + 1] = (I - 0.5 * h * a_k(k + 1)).lu().solve(rhs);
  }

  ProblemBuilder builder;
  std::vector<int> x(static_cast<std::size_t>(nodes)), u(static_cast<std::size_t>(nodes));
  for (int k = 0; k < nodes; ++k) {
    x[static_cast<std::size_t>(k)] = builder.AddVariables(kStates);
    u[static_cast<std::size_t>(k)] = builder.AddVariables(1);
  }
  // Initial state.
  for (int i = 0; i < kStates; ++i) {
    builder.AddEquality(AffineExpression::Variable(x[0] + i) += -x_ref[0](i));
  }
  // Trapezoidal dynamics.
  for (int k = 0; k + 1 < nodes; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const Eigen::MatrixXd Ak = a_k(k), Ak1 = a_k(k + 1);
    const Eigen::VectorXd Bk = b_k(k), Bk1 = b_k(k + 1);
    for (int i = 0; i < kStates; ++i) {
      AffineExpression e;
      e.Add(x[uk + 1] + i, 1.0).Add(x[uk] + i, -1.0);
      for (int j = 0; j < kStates; ++j) {
        e.Add(x[uk] + j, -0.5 * h * Ak(i, j));
        e.Add(x[uk + 1] + j, -0.5 * h * Ak1(i, j));
      }
      e.Add(u[uk], -0.5 * h * Bk(i)).Add(u[uk + 1], -0.5 * h * Bk1(i));
      builder.AddEquality(e);
    }
  }
  // Terminal constraints on three states.
  const auto last = static_cast<std::size_t>(nodes - 1);
  for (int i = 0; i < 3; ++i) {
    builder.AddEquality(AffineExpression::Variable(x[last] + i) += -x_ref[last](i));
  }
  // Boxes and trust regions.
  for (int k = 0; k < nodes; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    for (int i = 0; i < kStates; ++i) {
      builder.AddBounds(x[uk] + i, x_ref[uk](i) - 2.0, x_ref[uk](i) + 2.0);
    }
    builder.AddBounds(u[uk], -1.5, 1.5);
    std::vector<AffineExpression> cone;
    cone.emplace_back(1.0);
    for (int i = 0; i < kStates; ++i) {
      cone.push_back(AffineExpression::Variable(x[uk] + i) += -x_ref[uk](i));
    }
    builder.AddSecondOrderCone(cone);
  }
  // Objective: maximize the final fourth state, penalize control effort linearly.
  AffineExpression objective = AffineExpression::Variable(x[last] + 3, -1.0);
  for (int k = 0; k < nodes; ++k) objective.Add(u[static_cast<std::size_t>(k)], 0.01 * h);
  builder.AddObjective(objective);
  return builder.Build();
}

void ReportCounters(benchmark::State& state, const Solver& solver, const Result& r,
                    double total_solve_s, long long total_iterations) {
  if (r.status != Status::kOptimal) throw std::runtime_error("benchmark problem not solved");
  state.counters["N"] = static_cast<double>(state.range(0));
  state.counters["iterations"] = r.iterations;
  state.counters["ms_per_iteration"] =
      1e3 * total_solve_s / static_cast<double>(std::max<long long>(total_iterations, 1));
  state.counters["variables"] = solver.num_variables();
  state.counters["rows"] = solver.num_equalities() + solver.num_cone_rows();
  state.counters["L_nonzeros"] = static_cast<double>(solver.factor_nonzeros());
}

// Setup (equilibration, ordering, symbolic analysis) plus solve.
void BM_EntryShapedSetupAndSolve(benchmark::State& state) {
  const Problem problem = EntryShapedProblem(static_cast<int>(state.range(0)), 0.0);
  double total_solve_s = 0.0;
  long long total_iterations = 0;
  Result r;
  std::unique_ptr<Solver> last;
  for (auto _ : state) {
    auto solver = std::make_unique<Solver>(problem);
    r = solver->Solve();
    total_solve_s += r.solve_time_s;
    total_iterations += r.iterations;
    benchmark::DoNotOptimize(r.objective);
    last = std::move(solver);
  }
  ReportCounters(state, *last, r, total_solve_s, total_iterations);
}

// The SCP pattern: new numbers with the same sparsity, UpdateData + Solve.
void BM_EntryShapedUpdateAndResolve(benchmark::State& state) {
  const int nodes = static_cast<int>(state.range(0));
  const Problem p0 = EntryShapedProblem(nodes, 0.0);
  const Problem p1 = EntryShapedProblem(nodes, 0.05);
  Solver solver(p0);
  double total_solve_s = 0.0;
  long long total_iterations = 0;
  Result r;
  bool flip = false;
  for (auto _ : state) {
    const Problem& p = flip ? p0 : p1;
    flip = !flip;
    solver.UpdateData(p.c, p.A, p.b, p.G, p.h);
    r = solver.Solve();
    total_solve_s += r.solve_time_s;
    total_iterations += r.iterations;
    benchmark::DoNotOptimize(r.objective);
  }
  ReportCounters(state, solver, r, total_solve_s, total_iterations);
}

// The stored problems of BM_CbfFile, indexed by its argument.
const char* const kCbfFiles[] = {
    CORRIDOR_SOURCE_DIR "/tests/core/solver/data/tracking_t01280.0.cbf",
    CORRIDOR_SOURCE_DIR "/tests/core/solver/data/tracking_t01360.0.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/dimacs-nb.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/dimacs-nql30.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/dimacs-qssp30.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/mm-CVXQP1_S.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/mm-DUAL1.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/mm-HS118.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/mm-HS21.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/mm-HS35.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/mm-QAFIRO.cbf",
    CORRIDOR_SHARED_DIR "/socp-suite/mm-QPCBLEND.cbf",
};

// Setup and solve of one stored problem (the time `corridor socp` reports).
void BM_CbfFile(benchmark::State& state) {
  const std::string path = kCbfFiles[state.range(0)];
  const StandardFormProgram program = ToStandardForm(ReadCbfFile(path));
  Result r;
  for (auto _ : state) {
    Solver solver(program.problem);
    r = solver.Solve();
    benchmark::DoNotOptimize(r.objective);
  }
  if (r.status != Status::kOptimal) throw std::runtime_error(path + ": not solved optimal");
  state.SetLabel(path.substr(path.find_last_of('/') + 1));
  state.counters["iterations"] = r.iterations;
  state.counters["objective"] = program.objective_sign * r.objective;
}

BENCHMARK(BM_CbfFile)->DenseRange(0, 11)->Unit(benchmark::kMillisecond);
// The entry-shaped problems' sizes (intervals).
void EntrySizes(benchmark::internal::Benchmark* b) {
  for (const int intervals : {50, 100, 200, 400, 800}) b->Arg(intervals);
  b->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_EntryShapedSetupAndSolve)->Apply(EntrySizes);
BENCHMARK(BM_EntryShapedUpdateAndResolve)->Apply(EntrySizes);

}  // namespace
}  // namespace corridor::socp
