// Benchmark of core/solver/kkt.cc (and the LDL factorization under it): the
// pieces of one interior-point iteration on the KKT system of the
// entry-shaped SOCP (entry_shaped_problem.h) at N nodes, with the NT scaling
// of a random interior point:
//
//   BM_KktConstruct   building the KKT pattern and its symbolic analysis (the
//                     analysis comes from the per-thread cache after the
//                     first construction, as in every guidance cycle after a
//                     campaign's first trial)
//   BM_KktFactor      one numeric factorization
//   BM_KktTwoSolves   two refined solves, one after the other
//   BM_KktSolvePair   the same two solves sharing their triangular solves
//                     (what the solver does for sol1 and the affine step)
//
// Compare BM_KktSolvePair with BM_KktTwoSolves as a ratio in one run:
//   bench_core_solver --benchmark_filter=Kkt --benchmark_repetitions=5

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <random>

#include "bench/core/solver/entry_shaped_problem.h"
#include "core/solver/cones.h"
#include "core/solver/kkt.h"

namespace corridor::socp {
namespace {

// A problem, its cones and a scaling at a random interior point.
struct KktCase {
  explicit KktCase(int nodes)
      : problem(bench::EntryShapedProblem(nodes, 0.0)), cones(problem.cones) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int m = cones.dimension();
    Eigen::VectorXd s(m), z(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      s(i) = u(rng);
      z(i) = u(rng);
    }
    // Interior: orthant entries positive, each cone's head above its tail's norm.
    for (int i = 0; i < cones.nonnegative(); ++i) {
      s(i) = 1.0 + std::abs(s(i));
      z(i) = 1.0 + std::abs(z(i));
    }
    for (int k = 0; k < cones.num_soc(); ++k) {
      const int o = cones.soc_offset(k), q = cones.soc_dim(k);
      s(o) = 1.0 + s.segment(o + 1, q - 1).norm();
      z(o) = 1.0 + z.segment(o + 1, q - 1).norm();
    }
    cones.Allocate(scaling);
    cones.ComputeScaling(s, z, scaling);
    rhs1 = Eigen::VectorXd::Random(problem.A.cols() + problem.A.rows() + m);
    rhs2 = Eigen::VectorXd::Random(rhs1.size());
  }
  KktSolver MakeSolver() const {
    const Settings defaults;
    return KktSolver(problem.A, problem.G, cones, defaults.dense_cone_max_dimension,
                     defaults.static_regularization, defaults.cone_regularization);
  }
  Problem problem;
  ConeSet cones;
  NtScaling scaling;
  Eigen::VectorXd rhs1, rhs2;
};

constexpr double kEpsilon = 1e-13, kDelta = 2e-7;

void SetCounters(benchmark::State& state, const KktSolver& kkt) {
  state.counters["N"] = static_cast<double>(state.range(0));
  state.counters["kkt_rows"] = kkt.reduced_size();
  state.counters["L_nonzeros"] = static_cast<double>(kkt.factor_nonzeros());
}

void BM_KktConstruct(benchmark::State& state) {
  const KktCase c(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    KktSolver kkt = c.MakeSolver();
    benchmark::DoNotOptimize(kkt.factor_nonzeros());
  }
  SetCounters(state, c.MakeSolver());
}

void BM_KktFactor(benchmark::State& state) {
  const KktCase c(static_cast<int>(state.range(0)));
  KktSolver kkt = c.MakeSolver();
  for (auto _ : state) benchmark::DoNotOptimize(kkt.Factor(c.scaling, kEpsilon, kDelta));
  SetCounters(state, kkt);
}

// Two refined solves of the factored system per iteration: one after the
// other (pair = false) or side by side with SolvePair (pair = true).
void SolveTwo(benchmark::State& state, bool pair) {
  const KktCase c(static_cast<int>(state.range(0)));
  KktSolver kkt = c.MakeSolver();
  kkt.Factor(c.scaling, kEpsilon, kDelta);
  const Settings defaults;
  const int steps = defaults.refinement_steps;
  const double tolerance = defaults.refinement_tolerance;
  Eigen::VectorXd x1(c.rhs1.size()), x2(c.rhs1.size());
  for (auto _ : state) {
    if (pair) {
      kkt.SolvePair(c.rhs1, x1, c.rhs2, x2, steps, tolerance);
    } else {
      kkt.Solve(c.rhs1, x1, steps, tolerance);
      kkt.Solve(c.rhs2, x2, steps, tolerance);
    }
    benchmark::DoNotOptimize(x1.data());
    benchmark::DoNotOptimize(x2.data());
  }
  SetCounters(state, kkt);
}

void BM_KktTwoSolves(benchmark::State& state) { SolveTwo(state, false); }
void BM_KktSolvePair(benchmark::State& state) { SolveTwo(state, true); }

void Sizes(benchmark::internal::Benchmark* b) {
  for (const int nodes : {100, 400}) b->Arg(nodes);
  b->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_KktConstruct)->Apply(Sizes);
BENCHMARK(BM_KktFactor)->Apply(Sizes);
BENCHMARK(BM_KktTwoSolves)->Apply(Sizes);
BENCHMARK(BM_KktSolvePair)->Apply(Sizes);

}  // namespace
}  // namespace corridor::socp
