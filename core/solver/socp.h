#pragma once
// Sparse primal-dual interior-point solver for second-order cone programs.
//
// Standard conic form:
//
//   minimize    (1/2) sum_j q_j x_j^2 + c'x + objective_constant
//   subject to  A x = b
//               G x + s = h,   s in K
//
// where K = R^l_+ x Q^{q_1} x ... x Q^{q_m} is the product of a nonnegative
// orthant of dimension l (first l entries of s) and second-order cones
// Q^q = { (t, u) in R x R^{q-1} : ||u||_2 <= t } (next q_1, q_2, ... entries).
//
// The algorithm is a homogeneous self-dual embedding solved by a Mehrotra
// predictor-corrector method with Nesterov-Todd scaling, so that infeasible
// problems end with a certificate instead of diverging. Each iteration solves
// the quasi-definite KKT system with a sparse LDL' factorization whose
// fill-reducing ordering and symbolic analysis are computed once per sparsity
// pattern; the iteration loop allocates no heap memory.
//
// Dual variables follow the Lagrangian c'x + y'(Ax - b) + z'(Gx + s - h): at an
// optimum c + A'y + G'z = 0, z in K (K is self-dual) and s'z = 0.

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace corridor::socp {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// The cone K. Entries of s are ordered: the nonnegative orthant first, then the
// second-order cones in the order listed. Each second-order cone has dimension
// >= 1; its first entry is the "t" bounding the norm of the others.
struct Cones {
  int nonnegative = 0;
  std::vector<int> second_order;

  // Total number of entries of s (l + sum of q_i).
  int Dimension() const;
};

// A problem in standard conic form (see the file comment). A is p x n, G is
// m x n with m == cones.Dimension(); b has p entries, h has m, c has n;
// quadratic (the diagonal q of the objective's quadratic term) is empty (a
// linear objective) or has n entries >= 0.
struct Problem {
  Eigen::VectorXd c;
  Eigen::VectorXd quadratic;
  SparseMatrix A;
  Eigen::VectorXd b;
  SparseMatrix G;
  Eigen::VectorXd h;
  Cones cones;
  double objective_constant = 0.0;

  // Throws corridor::ApiError with a message naming the inconsistent member
  // when dimensions disagree, a cone dimension is < 1, or any entry is not
  // finite.
  void Validate() const;
};

// Solver settings. Tolerances are relative as described next to each field.
struct Settings {
  // Optimal when the primal residual max(||Ax - b||, ||Gx + s - h||) and the
  // dual residual ||c + A'y + G'z|| (infinity norms, original data scaling,
  // normalized by 1 + the size of the data and iterates) are below
  // feasibility_tolerance and the gap s'z is below absolute_gap_tolerance or
  // s'z / max(1, min(|primal objective|, |dual objective|)) below
  // relative_gap_tolerance, the objectives taken both with and without
  // Problem::objective_constant and the smaller size used (the stricter
  // test). Without the constant alone, squared terms about a large offset (a
  // proximal term about a reference) make both objectives large and the
  // test loose although the objective as posed is small; with it alone, a
  // large constant would do the same (HS21). An infeasibility certificate
  // is accepted only when the embedding points to infeasibility (kappa >
  // tau) and its residual in the caller's data is below
  // infeasibility_tolerance: for a primal
  // certificate normalized to b'y + h'z = -1, ||A'y + G'z||_inf; for a dual
  // one normalized to c'x = -1, max(||Ax||_inf, ||Gx + s||_inf). It is
  // checked again in the caller's data, after unscaling, before it is
  // reported.
  double feasibility_tolerance = 1e-8;
  double absolute_gap_tolerance = 1e-8;
  double relative_gap_tolerance = 1e-8;
  double infeasibility_tolerance = 1e-8;
  // The same tests with these looser tolerances give the "inaccurate"
  // statuses when the solver has to stop early (iteration limit, stalled
  // progress or numerical trouble).
  double reduced_feasibility_tolerance = 1e-5;
  double reduced_absolute_gap_tolerance = 5e-5;
  double reduced_relative_gap_tolerance = 5e-5;
  double reduced_infeasibility_tolerance = 5e-5;
  // Iteration limit, >= 0 (0 only evaluates the initial point).
  int max_iterations = 100;
  // Fraction of the step to the cone boundary taken each iteration, in (0, 1).
  double step_fraction = 0.99;
  // Static regularization added to the diagonal of the KKT matrix (+ on the
  // x block, - on the y block), >= 0.
  double static_regularization = 1e-8;
  // Static regularization of the cone (z) block: -W^2 - cone_regularization,
  // >= 0. Kept far below static_regularization: near the optimum the W^2
  // entries of active constraints (s_i / z_i) fall far below 1e-8, and a
  // larger shift turns them into soft constraints whose error the iterative
  // refinement cannot remove, so the gap stalls (tracking QCQPs).
  double cone_regularization = 1e-10;
  // Dynamic regularization: a pivot whose signed value is below
  // dynamic_regularization_epsilon is replaced by dynamic_regularization_delta
  // with the expected sign. Both > 0.
  double dynamic_regularization_epsilon = 1e-13;
  double dynamic_regularization_delta = 2e-7;
  // Iterative refinement of each KKT solve against the unregularized matrix:
  // at most this many correction steps (>= 0), stopping when the residual
  // falls below refinement_tolerance * (1 + ||rhs||_inf) (> 0) or stops
  // decreasing by at least a factor of 5 per step.
  int refinement_steps = 10;
  double refinement_tolerance = 1e-13;
  // Ruiz equilibration of [A; G] (iterations >= 0; ignored when off).
  bool equilibrate = true;
  int equilibration_iterations = 25;
  // Second-order cones up to this dimension enter the KKT matrix as a dense
  // W^2 block; larger ones use a sparse expansion with two extra rows (O(q)
  // nonzeros instead of O(q^2)). >= 1.
  int dense_cone_max_dimension = 32;
  // Print one line per iteration on stdout (printing is the only work in
  // the iteration loop that may allocate).
  bool verbose = false;

  // Throws corridor::ApiError naming the first setting outside its valid
  // range and that range.
  void Validate() const;
};

enum class Status {
  kUnsolved,
  kOptimal,
  kOptimalInaccurate,
  kPrimalInfeasible,
  kDualInfeasible,
  kPrimalInfeasibleInaccurate,
  kDualInfeasibleInaccurate,
  kMaxIterations,
  kNumericalError,
};

// "unsolved", "optimal", "optimal_inaccurate", "primal_infeasible",
// "dual_infeasible", "primal_infeasible_inaccurate",
// "dual_infeasible_inaccurate", "max_iterations", "numerical_error".
const char* ToString(Status status);

// The outcome of a solve, in the original (unequilibrated) data scaling.
//
// kOptimal / kOptimalInaccurate: (x, s) is primal and (y, z) dual (near-)
// optimal; objective is c'x + constant.
// kPrimalInfeasible(/Inaccurate): (y, z) is a certificate normalized so that
// b'y + h'z = -1, with A'y + G'z ~ 0 and z in K; x and s are NaN and
// objective is +infinity.
// kDualInfeasible(/Inaccurate): (x, s) is a certificate (an unbounded
// direction) normalized so that c'x = -1, with Ax ~ 0, Gx + s ~ 0, s in K;
// y and z are NaN and objective is -infinity.
// kMaxIterations / kNumericalError: the last iterate, scaled by 1/tau.
struct Result {
  Status status = Status::kUnsolved;
  Eigen::VectorXd x, y, z, s;
  double objective = 0.0;        // primal objective c'x + constant
  double dual_objective = 0.0;   // -b'y - h'z + constant
  double primal_residual = 0.0;  // normalized, see Settings
  double dual_residual = 0.0;    // normalized, see Settings
  double gap = 0.0;              // s'z
  double relative_gap = 0.0;
  double infeasibility_residual = 0.0;  // residual of the certificate (see Settings)
  int iterations = 0;
  int regularized_pivots = 0;  // dynamic regularizations over the whole solve
  double setup_time_s = 0.0;   // construction or last UpdateData
  double solve_time_s = 0.0;   // this Solve() call
};

// An interior-point solver bound to one sparsity pattern. Construction
// validates the problem and settings, equilibrates the data, builds the KKT
// pattern, orders it (AMD) and computes the symbolic factorization; Solve()
// then only does numeric work in preallocated memory.
class Solver {
 public:
  // Throws corridor::ApiError if problem.Validate() or settings.Validate()
  // fails.
  explicit Solver(const Problem& problem, const Settings& settings = {});
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  // Replaces the numeric data, keeping the cones and the sparsity patterns of
  // A and G: both must be compressed with exactly the same nonzero structure
  // (outer and inner index arrays) as the matrices the solver was built with;
  // explicit zeros count as nonzeros. The symbolic analysis is reused. Throws
  // corridor::ApiError on a dimension or pattern mismatch or non-finite data
  // (the solver keeps its previous data then). The quadratic diagonal
  // (Problem::quadratic) is the construction's and is kept.
  void UpdateData(const Eigen::VectorXd& c, const SparseMatrix& A, const Eigen::VectorXd& b,
                  const SparseMatrix& G, const Eigen::VectorXd& h);
  // The same, and the quadratic diagonal replaced by `quadratic`: it must have
  // n entries, finite and >= 0, when the construction's problem had a
  // quadratic term, and none otherwise (the KKT pattern holds the diagonal
  // only when it was there at construction). Entries may change to or from
  // zero. Throws corridor::ApiError otherwise, keeping the previous data.
  void UpdateData(const Eigen::VectorXd& c, const SparseMatrix& A, const Eigen::VectorXd& b,
                  const SparseMatrix& G, const Eigen::VectorXd& h,
                  const Eigen::VectorXd& quadratic);
  // Replaces only the objective constant.
  void UpdateObjectiveConstant(double objective_constant);

  // Runs the interior-point method from the default starting point. Never
  // throws for numerical reasons: the outcome is in Result::status.
  Result Solve();

  int num_variables() const;
  int num_equalities() const;
  int num_cone_rows() const;
  // Nonzeros of the factor L (below the diagonal), a measure of fill.
  long long factor_nonzeros() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Convenience: construct a Solver and solve once.
Result Solve(const Problem& problem, const Settings& settings = {});

}  // namespace corridor::socp
