#pragma once
// The entry-shaped SOCP of the solver benchmarks (socp_bench.cc, kkt_bench.cc):
// the trapezoidal transcription of an entry-like trajectory with N nodes, 7
// states + 1 control per node, banded dynamics equalities of a stable linear
// time-varying system, box bounds on states and controls, a trust-region cone
// of dimension 8 on the state deviation at every node, linear terminal
// constraints and a linear objective.

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <vector>

#include "core/solver/problem_builder.h"
#include "core/solver/socp.h"

namespace corridor::socp::bench {

constexpr int kStates = 7;

// Builds the problem for N nodes; `perturbation` scales a change of the
// dynamics values (same pattern) for the re-solve benchmark.
inline Problem EntryShapedProblem(int nodes, double perturbation) {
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

}  // namespace corridor::socp::bench
