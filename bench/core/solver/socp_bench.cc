// Interior-point solve time on SOCPs shaped like the trapezoidal
// transcription of an entry trajectory (entry_shaped_problem.h).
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

#include "bench/core/solver/entry_shaped_problem.h"
#include "core/solver/cbf.h"
#include "core/solver/socp.h"

namespace corridor::socp {
namespace {

using bench::EntryShapedProblem;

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
