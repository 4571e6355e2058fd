#pragma once
// Reading and writing conic problems in the Conic Benchmark Format (CBF, the
// format of CBLIB), restricted to linear and second-order cones.
//
// A CBF model is
//
//   minimize / maximize   sum_j objective_a[j] x_j + objective_b
//   subject to            x in K_var,   A x + b in K_con
//
// where K_var and K_con are products of the cones listed (in order) in the VAR
// and CON sections. The supported keywords are VER, OBJSENSE (MIN, MAX), VAR
// and CON (domains F, L+, L-, L=, Q, QR), OBJACOORD, OBJBCOORD, ACOORD and
// BCOORD; lines starting with '#' and blank lines are ignored. Q is the
// second-order cone x0 >= ||x1..||, QR the rotated cone 2 x0 x1 >= ||x2..||^2
// with x0, x1 >= 0.

#include <Eigen/SparseCore>

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "core/solver/socp.h"

namespace corridor::socp {

// Limits of what a CBF file may declare, checked before anything is
// allocated: the dimension of VAR or CON, and the number of entries of one
// coordinate section (OBJACOORD, ACOORD, BCOORD). A file claiming more is
// rejected (InputError naming the line).
inline constexpr int kCbfMaxDimension = 1000000;
inline constexpr int kCbfMaxEntries = 100000000;

enum class CbfDomain {
  kFree,              // F
  kNonnegative,       // L+
  kNonpositive,       // L-
  kZero,              // L=
  kQuadratic,         // Q
  kRotatedQuadratic,  // QR
};

// The CBF name of a domain ("F", "L+", ...).
const char* ToString(CbfDomain domain);

struct CbfConeBlock {
  CbfDomain domain = CbfDomain::kFree;
  int dimension = 0;
};

// A CBF model as stored in the file (no transformation applied).
struct CbfModel {
  int version = 3;
  bool maximize = false;
  int num_variables = 0;
  std::vector<CbfConeBlock> variable_cones;  // dimensions sum to num_variables
  int num_constraints = 0;
  std::vector<CbfConeBlock> constraint_cones;       // dimensions sum to num_constraints
  std::vector<std::pair<int, double>> objective_a;  // (variable, coefficient)
  double objective_b = 0.0;
  std::vector<Eigen::Triplet<double, int>> a;  // (constraint row, variable, coefficient)
  std::vector<std::pair<int, double>> b;       // (constraint row, value)
};

// Parses CBF text. `source` names the input in error messages. Throws
// corridor::InputError(source, line, keyword, what was expected) for any
// malformed, inconsistent (dimensions, indices out of range, repeated
// sections) or unsupported content.
CbfModel ParseCbf(std::istream& in, const std::string& source);

// Reads a CBF file. Throws corridor::InputError if it cannot be opened or is
// malformed.
CbfModel ReadCbfFile(const std::string& path);

// Writes `model` as CBF version 3 text with round-trip (17 digit) precision.
void WriteCbf(const CbfModel& model, std::ostream& out);
// Writes `model` to `path`. Throws corridor::InputError if the file cannot be
// written.
void WriteCbfFile(const CbfModel& model, const std::string& path);

// A CBF model converted to the solver's standard form. The standard-form
// variables are the CBF variables (same order); the standard-form objective is
// objective_sign times the CBF objective (objective_sign = -1 for MAX), so the
// objective in the file's sense is objective_sign * Result::objective.
struct StandardFormProgram {
  Problem problem;
  double objective_sign = 1.0;
};

// Converts a model: L= rows become equalities; L+, L- rows and variables
// become nonnegative-orthant rows; Q and QR blocks become second-order cones
// (QR through (x0 + x1)/sqrt2 >= ||((x0 - x1)/sqrt2, x2, ...)||). The
// orthant rows come first in s, then the cones in file order (variable cones
// before constraint cones). Duplicate coordinates are summed.
StandardFormProgram ToStandardForm(const CbfModel& model);

// The CBF model of a standard-form problem: free variables, constraint rows
// A x - b in L= then h - G x in L+ and Q blocks, objective c and constant.
// A quadratic diagonal (CBF has no quadratic objective) is written as one
// epigraph variable t_j per nonzero q_j, after the problem's variables, in
// the objective and in a Q block of three rows ((t_j + 1)/sqrt2, (t_j -
// 1)/sqrt2, sqrt(q_j) (x_j - x0_j)) after the problem's rows, with x0_j =
// -c_j / q_j (the square completed: c_j x_j leaves the objective and
// -(1/2) q_j x0_j^2 joins its constant): the same objective and optimum.
// Throws corridor::ApiError if problem.Validate() fails.
CbfModel FromProblem(const Problem& problem);

}  // namespace corridor::socp
