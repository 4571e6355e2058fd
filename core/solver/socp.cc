#include "core/solver/socp.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.h"
#include "core/solver/cones.h"
#include "core/solver/kkt.h"

namespace corridor::socp {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

bool AllFinite(const SparseMatrix& M) {
  const double* v = M.valuePtr();
  for (Eigen::Index p = 0; p < M.nonZeros(); ++p) {
    if (!std::isfinite(v[p])) return false;
  }
  return true;
}

// Throws ApiError, the message starting with `where`, unless every entry of
// the quadratic diagonal is finite and >= 0.
void CheckQuadraticEntries(const Eigen::VectorXd& quadratic, const char* where) {
  for (Eigen::Index j = 0; j < quadratic.size(); ++j) {
    if (!(quadratic(j) >= 0.0) || !std::isfinite(quadratic(j))) {
      throw ApiError(fmt::format("{}: quadratic[{}] = {} must be a finite number >= 0", where, j,
                                 quadratic(j)));
    }
  }
}

// max_i |v_i * scale_i| (multiply) or max_i |v_i / scale_i| (divide).
double ScaledInfNorm(const Eigen::VectorXd& v, const Eigen::VectorXd& scale, bool divide) {
  double norm = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double value = divide ? v(i) / scale(i) : v(i) * scale(i);
    norm = std::max(norm, std::abs(value));
  }
  return norm;
}

bool SamePattern(const SparseMatrix& a, const SparseMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  if (!a.isCompressed() || !b.isCompressed()) return false;
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}

// Convergence measures of one iterate.
struct Metrics {
  double primal_objective = 0.0;  // without the constant
  double dual_objective = 0.0;
  double primal_residual = 0.0;
  double dual_residual = 0.0;
  double gap = 0.0;
  double relative_gap = 0.0;
  double primal_infeasibility = std::numeric_limits<double>::infinity();
  double dual_infeasibility = std::numeric_limits<double>::infinity();
};

}  // namespace

int Cones::Dimension() const {
  int dim = nonnegative;
  for (const int q : second_order) dim += q;
  return dim;
}

void Problem::Validate() const {
  const Eigen::Index n = c.size();
  if (A.cols() != n) {
    throw ApiError(fmt::format("Problem: A has {} columns but c has {} entries", A.cols(), n));
  }
  if (G.cols() != n) {
    throw ApiError(fmt::format("Problem: G has {} columns but c has {} entries", G.cols(), n));
  }
  if (b.size() != A.rows()) {
    throw ApiError(fmt::format("Problem: b has {} entries but A has {} rows", b.size(), A.rows()));
  }
  if (h.size() != G.rows()) {
    throw ApiError(fmt::format("Problem: h has {} entries but G has {} rows", h.size(), G.rows()));
  }
  if (cones.nonnegative < 0) throw ApiError("Problem: cones.nonnegative must be >= 0");
  for (std::size_t k = 0; k < cones.second_order.size(); ++k) {
    if (cones.second_order[k] < 1) {
      throw ApiError(fmt::format("Problem: cones.second_order[{}] = {} must be >= 1", k,
                                 cones.second_order[k]));
    }
  }
  if (cones.Dimension() != G.rows()) {
    throw ApiError(fmt::format("Problem: the cones have total dimension {} but G has {} rows",
                               cones.Dimension(), G.rows()));
  }
  if (quadratic.size() != 0 && quadratic.size() != n) {
    throw ApiError(fmt::format("Problem: quadratic has {} entries but c has {} (0 or n expected)",
                               quadratic.size(), n));
  }
  CheckQuadraticEntries(quadratic, "Problem");
  if (!AllFinite(c)) throw ApiError("Problem: c has a non-finite entry");
  if (!AllFinite(b)) throw ApiError("Problem: b has a non-finite entry");
  if (!AllFinite(h)) throw ApiError("Problem: h has a non-finite entry");
  if (!AllFinite(A)) throw ApiError("Problem: A has a non-finite entry");
  if (!AllFinite(G)) throw ApiError("Problem: G has a non-finite entry");
  if (!std::isfinite(objective_constant))
    throw ApiError("Problem: objective_constant is not finite");
}

void Settings::Validate() const {
  auto positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw ApiError(fmt::format("Settings::{} = {} must be a finite number > 0", name, value));
    }
  };
  positive(feasibility_tolerance, "feasibility_tolerance");
  positive(absolute_gap_tolerance, "absolute_gap_tolerance");
  positive(relative_gap_tolerance, "relative_gap_tolerance");
  positive(infeasibility_tolerance, "infeasibility_tolerance");
  positive(reduced_feasibility_tolerance, "reduced_feasibility_tolerance");
  positive(reduced_absolute_gap_tolerance, "reduced_absolute_gap_tolerance");
  positive(reduced_relative_gap_tolerance, "reduced_relative_gap_tolerance");
  positive(reduced_infeasibility_tolerance, "reduced_infeasibility_tolerance");
  positive(dynamic_regularization_epsilon, "dynamic_regularization_epsilon");
  positive(dynamic_regularization_delta, "dynamic_regularization_delta");
  positive(refinement_tolerance, "refinement_tolerance");
  if (max_iterations < 0) {
    throw ApiError(fmt::format("Settings::max_iterations = {} must be >= 0", max_iterations));
  }
  if (!(step_fraction > 0.0 && step_fraction < 1.0)) {
    throw ApiError(fmt::format("Settings::step_fraction = {} must be in (0, 1)", step_fraction));
  }
  if (!(static_regularization >= 0.0) || !std::isfinite(static_regularization)) {
    throw ApiError(fmt::format("Settings::static_regularization = {} must be a finite number >= 0",
                               static_regularization));
  }
  if (!(cone_regularization >= 0.0) || !std::isfinite(cone_regularization)) {
    throw ApiError(fmt::format("Settings::cone_regularization = {} must be a finite number >= 0",
                               cone_regularization));
  }
  if (refinement_steps < 0) {
    throw ApiError(fmt::format("Settings::refinement_steps = {} must be >= 0", refinement_steps));
  }
  if (equilibration_iterations < 0) {
    throw ApiError(fmt::format("Settings::equilibration_iterations = {} must be >= 0",
                               equilibration_iterations));
  }
  if (dense_cone_max_dimension < 1) {
    throw ApiError(fmt::format("Settings::dense_cone_max_dimension = {} must be >= 1",
                               dense_cone_max_dimension));
  }
}

const char* ToString(Status status) {
  switch (status) {
    case Status::kUnsolved:
      return "unsolved";
    case Status::kOptimal:
      return "optimal";
    case Status::kOptimalInaccurate:
      return "optimal_inaccurate";
    case Status::kPrimalInfeasible:
      return "primal_infeasible";
    case Status::kDualInfeasible:
      return "dual_infeasible";
    case Status::kPrimalInfeasibleInaccurate:
      return "primal_infeasible_inaccurate";
    case Status::kDualInfeasibleInaccurate:
      return "dual_infeasible_inaccurate";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kNumericalError:
      return "numerical_error";
  }
  return "unknown";
}

struct Solver::Impl {
  Settings settings;
  int n = 0, p = 0, m = 0;
  ConeSet cones;
  // Equilibrated data (same patterns as the caller's matrices) and scalings:
  // A_s = diag(ea) A diag(d), G_s = diag(eg) G diag(d), c_s = d o c, ...
  SparseMatrix A, G;
  Eigen::VectorXd c, b, h;
  // The objective's quadratic diagonal, equilibrated (quad = d o d o q), and
  // whether there is one.
  Eigen::VectorXd quad;
  bool quadratic = false;
  Eigen::VectorXd d, ea, eg;
  double objective_constant = 0.0;
  double norm_b = 0.0, norm_h = 0.0, norm_c = 0.0;  // unscaled, infinity norms
  std::unique_ptr<KktSolver> kkt;
  NtScaling scaling;
  // Iterate (equilibrated space).
  Eigen::VectorXd x, y, z, s;
  double tau = 1.0, kappa = 1.0;
  // Residuals and products.
  Eigen::VectorXd rx, ry, rz, aty_gtz, ax, gx;
  double rtau = 0.0;
  // Directions and KKT vectors.
  Eigen::VectorXd dx, dy, dz, ds, sol1, sol2, rhs, rhs2;
  Eigen::VectorXd ds_prime, wds, tmp1, tmp2, tmp3, ds_aff_scaled, dz_aff_scaled;
  // The caller's data, unequilibrated, against which an infeasibility
  // certificate is checked before it is reported, and its workspaces.
  SparseMatrix A_orig, G_orig;
  Eigen::VectorXd c_orig, b_orig, h_orig, quad_orig;
  Eigen::VectorXd cert_n, cert_p, cert_m;
  double setup_time_s = 0.0;

  Impl(const Problem& problem, const Settings& s_in) : settings(s_in), cones(problem.cones) {}

  void Allocate() {
    x.setZero(n);
    y.setZero(p);
    z.setZero(m);
    s.setZero(m);
    rx.setZero(n);
    ry.setZero(p);
    rz.setZero(m);
    aty_gtz.setZero(n);
    ax.setZero(p);
    gx.setZero(m);
    dx.setZero(n);
    dy.setZero(p);
    dz.setZero(m);
    ds.setZero(m);
    const int nr = n + p + m;
    sol1.setZero(nr);
    sol2.setZero(nr);
    rhs.setZero(nr);
    rhs2.setZero(nr);
    ds_prime.setZero(m);
    wds.setZero(m);
    tmp1.setZero(m);
    tmp2.setZero(m);
    tmp3.setZero(m);
    ds_aff_scaled.setZero(m);
    dz_aff_scaled.setZero(m);
    cert_n.setZero(n);
    cert_p.setZero(p);
    cert_m.setZero(m);
    cones.Allocate(scaling);
  }

  // Copies the caller's data into the equilibrated storage and equilibrates.
  // The quadratic diagonal, quad_orig, is the construction's and is only
  // re-equilibrated here.
  void LoadData(const Eigen::VectorXd& c_in, const SparseMatrix& A_in, const Eigen::VectorXd& b_in,
                const SparseMatrix& G_in, const Eigen::VectorXd& h_in) {
    std::copy(A_in.valuePtr(), A_in.valuePtr() + A_in.nonZeros(), A.valuePtr());
    std::copy(G_in.valuePtr(), G_in.valuePtr() + G_in.nonZeros(), G.valuePtr());
    std::copy(A_in.valuePtr(), A_in.valuePtr() + A_in.nonZeros(), A_orig.valuePtr());
    std::copy(G_in.valuePtr(), G_in.valuePtr() + G_in.nonZeros(), G_orig.valuePtr());
    c_orig = c_in;
    b_orig = b_in;
    h_orig = h_in;
    norm_b = b_in.lpNorm<Eigen::Infinity>();
    norm_h = h_in.lpNorm<Eigen::Infinity>();
    norm_c = c_in.lpNorm<Eigen::Infinity>();
    if (n == 0) norm_c = 0.0;
    if (p == 0) norm_b = 0.0;
    if (m == 0) norm_h = 0.0;
    d.setOnes(n);
    ea.setOnes(p);
    eg.setOnes(m);
    if (settings.equilibrate) Equilibrate();
    c = c_in.cwiseProduct(d);
    b = b_in.cwiseProduct(ea);
    h = h_in.cwiseProduct(eg);
    if (quadratic) {
      quad = quad_orig.cwiseProduct(d).cwiseProduct(d);
    } else {
      quad.setZero(n);
    }
  }

  // x' Q x in the equilibrated space (0 without a quadratic term).
  double QuadraticForm(const Eigen::VectorXd& v) const {
    return quadratic ? v.dot(quad.cwiseProduct(v)) : 0.0;
  }

  // Ruiz equilibration: repeatedly divide each column of [Q; A; G] (Q the
  // quadratic diagonal, 0 without one) and each row of [A; G] by the square
  // root of its infinity norm. Rows of one second-order cone share one factor
  // (their largest norm) so that the cone is preserved.
  void Equilibrate() {
    Eigen::VectorXd col_norm(n), row_a(p), row_g(m);
    const double kMin = 1e-4, kMax = 1e4;
    auto factor = [&](double norm) {
      if (norm == 0.0) return 1.0;
      return 1.0 / std::sqrt(std::clamp(norm, kMin, kMax));
    };
    for (int iter = 0; iter < settings.equilibration_iterations; ++iter) {
      col_norm.setZero();
      row_a.setZero();
      row_g.setZero();
      for (int j = 0; j < n; ++j) {
        for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
          const double v = std::abs(it.value());
          col_norm(j) = std::max(col_norm(j), v);
          row_a(it.row()) = std::max(row_a(it.row()), v);
        }
        for (SparseMatrix::InnerIterator it(G, j); it; ++it) {
          const double v = std::abs(it.value());
          col_norm(j) = std::max(col_norm(j), v);
          row_g(it.row()) = std::max(row_g(it.row()), v);
        }
      }
      // The quadratic diagonal is part of column j of the KKT matrix (its
      // equilibrated entry d_j^2 q_j), so a large q_j is scaled down with the
      // rest of its column.
      if (quadratic) {
        for (int j = 0; j < n; ++j) col_norm(j) = std::max(col_norm(j), quad_orig(j) * d(j) * d(j));
      }
      for (int k = 0; k < cones.num_soc(); ++k) {
        const int o = cones.soc_offset(k);
        const int q = cones.soc_dim(k);
        const double block = row_g.segment(o, q).maxCoeff();
        row_g.segment(o, q).setConstant(block);
      }
      for (int j = 0; j < n; ++j) col_norm(j) = factor(col_norm(j));
      for (int i = 0; i < p; ++i) row_a(i) = factor(row_a(i));
      for (int i = 0; i < m; ++i) row_g(i) = factor(row_g(i));
      for (int j = 0; j < n; ++j) {
        for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
          it.valueRef() *= col_norm(j) * row_a(it.row());
        }
        for (SparseMatrix::InnerIterator it(G, j); it; ++it) {
          it.valueRef() *= col_norm(j) * row_g(it.row());
        }
      }
      d = d.cwiseProduct(col_norm);
      ea = ea.cwiseProduct(row_a);
      eg = eg.cwiseProduct(row_g);
    }
  }

  // Residuals of the homogeneous embedding at the current iterate.
  void ComputeResiduals() {
    aty_gtz.setZero();
    ax.setZero();
    gx.setZero();
    for (int j = 0; j < n; ++j) {
      double sum = 0.0;
      const double xj = x(j);
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) {
        sum += it.value() * y(it.row());
        ax(it.row()) += it.value() * xj;
      }
      for (SparseMatrix::InnerIterator it(G, j); it; ++it) {
        sum += it.value() * z(it.row());
        gx(it.row()) += it.value() * xj;
      }
      aty_gtz(j) = sum;
    }
    rx = aty_gtz + tau * c;
    if (quadratic) rx += quad.cwiseProduct(x);
    ry = ax - tau * b;
    rz = gx + s - tau * h;
    rtau = kappa + c.dot(x) + b.dot(y) + h.dot(z) + QuadraticForm(x) / tau;
  }

  Metrics Evaluate() const {
    Metrics mt;
    const double cx = c.dot(x);
    const double by_hz = b.dot(y) + h.dot(z);
    const double half_xqx = 0.5 * QuadraticForm(x) / tau;
    mt.primal_objective = (half_xqx + cx) / tau;
    mt.dual_objective = (-half_xqx - by_hz) / tau;
    const double norm_x = ScaledInfNorm(x, d, false) / tau;
    const double norm_s = ScaledInfNorm(s, eg, true) / tau;
    const double norm_y = ScaledInfNorm(y, ea, false) / tau;
    const double norm_z = ScaledInfNorm(z, eg, false) / tau;
    const double res_p = std::max(ScaledInfNorm(ry, ea, true), ScaledInfNorm(rz, eg, true)) / tau;
    const double res_d = ScaledInfNorm(rx, d, true) / tau;
    mt.primal_residual = res_p / std::max(1.0, norm_b + norm_h + norm_x + norm_s);
    mt.dual_residual = res_d / std::max(1.0, norm_c + norm_y + norm_z);
    mt.gap = s.dot(z) / (tau * tau);
    // The objectives' size with and without the constant, the smaller
    // (Settings: the stricter of the two readings).
    const double size_without =
        std::min(std::abs(mt.primal_objective), std::abs(mt.dual_objective));
    const double size_with = std::min(std::abs(mt.primal_objective + objective_constant),
                                      std::abs(mt.dual_objective + objective_constant));
    mt.relative_gap = mt.gap / std::max(1.0, std::min(size_without, size_with));
    // A certificate is only considered when the embedding says so: kappa >
    // tau (tau -> 0 with kappa > 0 is infeasibility; kappa -> 0 with tau > 0
    // is optimality). Without this test the normalized residual of a nearly
    // optimal point of a feasible problem, ||c|| / |objective|, passes for
    // a certificate when the objective is large (badly scaled problems).
    const bool infeasible_side = kappa > tau;
    if (infeasible_side && by_hz < 0.0) {
      mt.primal_infeasibility = ScaledInfNorm(aty_gtz, d, true) / (-by_hz);
    }
    if (infeasible_side && cx < 0.0) {
      double res = 0.0;
      for (int i = 0; i < p; ++i) res = std::max(res, std::abs(ax(i) / ea(i)));
      for (int i = 0; i < m; ++i) res = std::max(res, std::abs((gx(i) + s(i)) / eg(i)));
      if (quadratic) {  // Q x = 0 too, in the caller's units (no temporary in the loop)
        for (int j = 0; j < n; ++j) res = std::max(res, std::abs(quad(j) * x(j) / d(j)));
      }
      mt.dual_infeasibility = res / (-cx);
    }
    return mt;
  }

  bool IsOptimal(const Metrics& mt, double feas, double abs_gap, double rel_gap) const {
    return mt.primal_residual <= feas && mt.dual_residual <= feas &&
           (mt.gap <= abs_gap || mt.relative_gap <= rel_gap);
  }

  // Status from the tests at the given tolerances, or kUnsolved if none holds.
  Status Classify(const Metrics& mt, bool reduced) const {
    const Settings& st = settings;
    if (reduced) {
      if (IsOptimal(mt, st.reduced_feasibility_tolerance, st.reduced_absolute_gap_tolerance,
                    st.reduced_relative_gap_tolerance)) {
        return Status::kOptimalInaccurate;
      }
      if (mt.primal_infeasibility <= st.reduced_infeasibility_tolerance) {
        return Status::kPrimalInfeasibleInaccurate;
      }
      if (mt.dual_infeasibility <= st.reduced_infeasibility_tolerance) {
        return Status::kDualInfeasibleInaccurate;
      }
      return Status::kUnsolved;
    }
    if (IsOptimal(mt, st.feasibility_tolerance, st.absolute_gap_tolerance,
                  st.relative_gap_tolerance)) {
      return Status::kOptimal;
    }
    if (mt.primal_infeasibility <= st.infeasibility_tolerance) return Status::kPrimalInfeasible;
    if (mt.dual_infeasibility <= st.infeasibility_tolerance) return Status::kDualInfeasible;
    return Status::kUnsolved;
  }

  // Solves the KKT system for rhs into out.
  void KktSolve(const Eigen::VectorXd& r, Eigen::VectorXd& out) {
    kkt->Solve(r, out, settings.refinement_steps, settings.refinement_tolerance);
  }
  // The same for two right-hand sides at once (the same results).
  void KktSolvePair(const Eigen::VectorXd& r1, Eigen::VectorXd& out1, const Eigen::VectorXd& r2,
                    Eigen::VectorXd& out2) {
    kkt->SolvePair(r1, out1, r2, out2, settings.refinement_steps, settings.refinement_tolerance);
  }

  // Moves v into the interior of K if needed: v += (1 + alpha) e when the
  // smallest shift alpha with v + alpha e in K is >= -1e-3.
  void ShiftToInterior(Eigen::VectorXd& v) {
    const double alpha = cones.MinIdentityShift(v);
    if (alpha >= -1e-3) {
      cones.SetIdentity(tmp1);
      v += (1.0 + alpha) * tmp1;
    }
  }

  void InitialPoint() {
    cones.SetIdentityScaling(scaling);
    kkt->Factor(scaling, settings.dynamic_regularization_epsilon,
                settings.dynamic_regularization_delta);
    // Primal: min ||G x - h||^2 subject to A x = b; s = h - G x. Dual:
    // min ||z||^2 subject to A'y + G'z + c = 0.
    rhs.head(n).setZero();
    rhs.segment(n, p) = b;
    rhs.tail(m) = h;
    rhs2.head(n) = -c;
    rhs2.segment(n, p).setZero();
    rhs2.tail(m).setZero();
    KktSolvePair(rhs, sol1, rhs2, sol2);
    x = sol1.head(n);
    s = -sol1.tail(m);
    ShiftToInterior(s);
    y = sol2.segment(n, p);
    z = sol2.tail(m);
    ShiftToInterior(z);
    tau = 1.0;
    kappa = 1.0;
  }

  // Given the KKT solution sol2 of the current right-hand side, sol1 of
  // [-c; b; h], the residual weight eta_r (1 for the affine step, 1 - sigma
  // for the combined one) and the tau and kappa right-hand sides, forms the
  // full direction (dx, dy, dz, ds, dtau, dkappa).
  void AssembleDirection(double eta_r, double d_tau, double d_kappa, double& dtau, double& dkappa) {
    // With a quadratic objective the tau row carries x'Qx / tau, whose
    // linearization adds 2 Q xi to c (xi = x / tau) and -xi'Q xi to the
    // coefficient of dtau.
    double num = d_tau - d_kappa / tau - c.dot(sol2.head(n)) - b.dot(sol2.segment(n, p)) -
                 h.dot(sol2.tail(m));
    double den =
        c.dot(sol1.head(n)) + b.dot(sol1.segment(n, p)) + h.dot(sol1.tail(m)) - kappa / tau;
    if (quadratic) {
      double q_xi_2 = 0.0, q_xi_1 = 0.0, xi_q_xi = 0.0;
      for (int j = 0; j < n; ++j) {
        const double q_xi = quad(j) * x(j) / tau;
        q_xi_2 += q_xi * sol2(j);
        q_xi_1 += q_xi * sol1(j);
        xi_q_xi += q_xi * x(j) / tau;
      }
      num -= 2.0 * q_xi_2;
      den += 2.0 * q_xi_1 - xi_q_xi;
    }
    dtau = num / den;
    dx = sol2.head(n) + dtau * sol1.head(n);
    dy = sol2.segment(n, p) + dtau * sol1.segment(n, p);
    dz = sol2.tail(m) + dtau * sol1.tail(m);
    // ds from the linearized primal rows, G dx + ds - h dtau = -eta_r rz,
    // rather than from the complementarity row W dz + W^{-1} ds = ds': the
    // (small) error of the KKT solve then perturbs centrality, which later
    // steps correct, instead of primal feasibility, which would accumulate.
    ds = -eta_r * rz + dtau * h;
    for (int j = 0; j < n; ++j) {
      const double dxj = dx(j);
      for (SparseMatrix::InnerIterator it(G, j); it; ++it) ds(it.row()) -= it.value() * dxj;
    }
    dkappa = (d_kappa - kappa * dtau) / tau;
  }

  double StepLength(double dtau, double dkappa) const {
    double alpha = cones.MaxStep(s, ds, 1e10);
    alpha = std::min(alpha, cones.MaxStep(z, dz, alpha));
    if (dtau < 0.0) alpha = std::min(alpha, -tau / dtau);
    if (dkappa < 0.0) alpha = std::min(alpha, -kappa / dkappa);
    return alpha;
  }

  // Checks a certificate in the caller's data, after unscaling, before it is
  // reported. Primal: (y, z) = (ea o y, eg o z) / t with t = -(b'y + h'z) > 0
  // must have ||A'y + G'z||_inf <= tolerance, |b'y + h'z + 1| <= tolerance
  // and z in K up to tolerance * max(1, ||z||_inf). Dual: (x, s) = (d o x,
  // s / eg) / t with t = -c'x > 0 and ||Ax||_inf, ||Gx + s||_inf, |c'x + 1|
  // <= tolerance, s in K likewise. The certificate is left in cert_*
  // (normalized).
  bool CertificateHolds(bool primal, double tolerance) {
    double residual = 0.0;
    double violation = 0.0;
    double size = 1.0;
    if (primal) {
      const double t = -(b.dot(y) + h.dot(z));
      if (!(t > 0.0)) return false;
      cert_p = y.cwiseProduct(ea) / t;
      cert_m = z.cwiseProduct(eg) / t;
      for (int j = 0; j < n; ++j) {
        double sum_a = 0.0, sum_g = 0.0;
        for (SparseMatrix::InnerIterator it(A_orig, j); it; ++it)
          sum_a += it.value() * cert_p(it.row());
        for (SparseMatrix::InnerIterator it(G_orig, j); it; ++it)
          sum_g += it.value() * cert_m(it.row());
        cert_n(j) = sum_a + sum_g;
      }
      residual = std::max(cert_n.lpNorm<Eigen::Infinity>(),
                          std::abs(b_orig.dot(cert_p) + h_orig.dot(cert_m) + 1.0));
      violation = std::max(0.0, cones.MinIdentityShift(cert_m));
      size = std::max(size, cert_m.lpNorm<Eigen::Infinity>());
    } else {
      const double t = -c.dot(x);
      if (!(t > 0.0)) return false;
      cert_n = x.cwiseProduct(d) / t;
      cert_m = s.cwiseQuotient(eg) / t;
      cert_p.setZero();
      tmp2.setZero();
      for (int j = 0; j < n; ++j) {
        const double xj = cert_n(j);
        for (SparseMatrix::InnerIterator it(A_orig, j); it; ++it)
          cert_p(it.row()) += it.value() * xj;
        for (SparseMatrix::InnerIterator it(G_orig, j); it; ++it) tmp2(it.row()) += it.value() * xj;
      }
      double gs = 0.0;
      for (int i = 0; i < m; ++i) gs = std::max(gs, std::abs(tmp2(i) + cert_m(i)));
      if (quadratic) gs = std::max(gs, quad_orig.cwiseProduct(cert_n).lpNorm<Eigen::Infinity>());
      residual = std::max(
          {p > 0 ? cert_p.lpNorm<Eigen::Infinity>() : 0.0, gs, std::abs(c_orig.dot(cert_n) + 1.0)});
      violation = std::max(0.0, cones.MinIdentityShift(cert_m));
      size = std::max(size, cert_m.lpNorm<Eigen::Infinity>());
    }
    return std::isfinite(residual) && residual <= tolerance && violation <= tolerance * size;
  }

  // Whether `status` (from Classify) may be reported: infeasibility
  // statuses only with a certificate that holds in the caller's data.
  bool Confirmed(Status status) {
    const Settings& st = settings;
    switch (status) {
      case Status::kPrimalInfeasible:
        return CertificateHolds(true, st.infeasibility_tolerance);
      case Status::kPrimalInfeasibleInaccurate:
        return CertificateHolds(true, st.reduced_infeasibility_tolerance);
      case Status::kDualInfeasible:
        return CertificateHolds(false, st.infeasibility_tolerance);
      case Status::kDualInfeasibleInaccurate:
        return CertificateHolds(false, st.reduced_infeasibility_tolerance);
      default:
        return true;
    }
  }

  Result Run() {
    const auto start = Clock::now();
    Result result;
    Status status = Status::kUnsolved;
    int regularized = 0;
    InitialPoint();
    const double nu = static_cast<double>(cones.degree()) + 1.0;
    const int num_iter_limit = settings.max_iterations;
    int iter = 0;
    Metrics mt;
    if (settings.verbose) {
      fmt::print("{:>4} {:>14} {:>14} {:>9} {:>9} {:>9} {:>9} {:>9} {:>7}\n", "iter", "pcost",
                 "dcost", "gap", "pres", "dres", "k/t", "sigma", "step");
    }
    double sigma = 0.0, alpha = 0.0;
    for (;; ++iter) {
      ComputeResiduals();
      mt = Evaluate();
      if (settings.verbose) {
        fmt::print("{:4d} {:+14.7e} {:+14.7e} {:9.2e} {:9.2e} {:9.2e} {:9.2e} {:9.2e} {:7.4f}\n",
                   iter, mt.primal_objective, mt.dual_objective, mt.gap, mt.primal_residual,
                   mt.dual_residual, kappa / tau, sigma, alpha);
      }
      status = Classify(mt, false);
      if (status != Status::kUnsolved && Confirmed(status)) break;
      status = Status::kUnsolved;
      if (iter >= num_iter_limit) {
        status = Status::kMaxIterations;
        break;
      }
      if (!cones.ComputeScaling(s, z, scaling) ||
          !kkt->Factor(scaling, settings.dynamic_regularization_epsilon,
                       settings.dynamic_regularization_delta)) {
        if (settings.verbose) fmt::print("stop: no NT scaling or a non-finite pivot\n");
        status = Status::kNumericalError;
        break;
      }
      regularized += kkt->last_regularized_pivots();
      const Eigen::VectorXd& lambda = scaling.lambda;
      const double mu = (s.dot(z) + tau * kappa) / nu;

      // sol1 solves K sol1 = [-c; b; h], and sol2 the affine (predictor)
      // direction's system: ds' = -lambda, so W ds' = -s.
      rhs.head(n) = -c;
      rhs.segment(n, p) = b;
      rhs.tail(m) = h;
      rhs2.head(n) = -rx;
      rhs2.segment(n, p) = -ry;
      rhs2.tail(m) = s - rz;
      KktSolvePair(rhs, sol1, rhs2, sol2);
      double dtau_aff = 0.0, dkappa_aff = 0.0;
      AssembleDirection(1.0, -rtau, -tau * kappa, dtau_aff, dkappa_aff);
      const double alpha_aff = std::min(1.0, StepLength(dtau_aff, dkappa_aff));
      sigma = std::clamp(std::pow(1.0 - alpha_aff, 3.0), 0.0, 1.0);

      // Combined direction with Mehrotra's second-order correction:
      // ds' = lambda \ (-lambda o lambda + sigma mu e - (W^{-1} ds_a) o (W dz_a)).
      cones.ApplyWInverse(scaling, ds, ds_aff_scaled);
      cones.ApplyW(scaling, dz, dz_aff_scaled);
      cones.JordanProduct(ds_aff_scaled, dz_aff_scaled, tmp3);
      cones.JordanProduct(lambda, lambda, tmp1);
      cones.SetIdentity(tmp2);
      tmp3 = -tmp1 + (sigma * mu) * tmp2 - tmp3;
      cones.JordanDivide(lambda, tmp3, ds_prime);
      cones.ApplyW(scaling, ds_prime, wds);
      const double eta = 1.0 - sigma;
      rhs.head(n) = -eta * rx;
      rhs.segment(n, p) = -eta * ry;
      rhs.tail(m) = -eta * rz - wds;
      KktSolve(rhs, sol2);
      double dtau = 0.0, dkappa = 0.0;
      AssembleDirection(eta, -eta * rtau, -tau * kappa + sigma * mu - dtau_aff * dkappa_aff, dtau,
                        dkappa);
      alpha = std::min(1.0, settings.step_fraction * StepLength(dtau, dkappa));
      if (!std::isfinite(alpha) || !dx.allFinite() || !dz.allFinite() || !ds.allFinite() ||
          !dy.allFinite()) {
        if (settings.verbose) fmt::print("stop: non-finite search direction\n");
        status = Status::kNumericalError;
        break;
      }
      if (alpha < 1e-10) {
        if (settings.verbose) fmt::print("stop: step length {:.2e} too small\n", alpha);
        status = Status::kNumericalError;
        break;
      }
      x += alpha * dx;
      y += alpha * dy;
      z += alpha * dz;
      s += alpha * ds;
      tau += alpha * dtau;
      kappa += alpha * dkappa;
    }
    if (status == Status::kMaxIterations || status == Status::kNumericalError) {
      const Status reduced = Classify(mt, true);
      if (reduced != Status::kUnsolved && Confirmed(reduced)) status = reduced;
    }
    result.status = status;
    result.iterations = iter;
    result.regularized_pivots = regularized;
    result.primal_residual = mt.primal_residual;
    result.dual_residual = mt.dual_residual;
    result.gap = mt.gap;
    result.relative_gap = mt.relative_gap;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    if (status == Status::kPrimalInfeasible || status == Status::kPrimalInfeasibleInaccurate) {
      const double t = -(b.dot(y) + h.dot(z));
      result.y = y.cwiseProduct(ea) / t;
      result.z = z.cwiseProduct(eg) / t;
      result.x = Eigen::VectorXd::Constant(n, nan);
      result.s = Eigen::VectorXd::Constant(m, nan);
      result.objective = inf;
      result.dual_objective = inf;
      result.infeasibility_residual = mt.primal_infeasibility;
    } else if (status == Status::kDualInfeasible || status == Status::kDualInfeasibleInaccurate) {
      const double t = -c.dot(x);
      result.x = x.cwiseProduct(d) / t;
      result.s = s.cwiseQuotient(eg) / t;
      result.y = Eigen::VectorXd::Constant(p, nan);
      result.z = Eigen::VectorXd::Constant(m, nan);
      result.objective = -inf;
      result.dual_objective = -inf;
      result.infeasibility_residual = mt.dual_infeasibility;
    } else {
      result.x = x.cwiseProduct(d) / tau;
      result.s = s.cwiseQuotient(eg) / tau;
      result.y = y.cwiseProduct(ea) / tau;
      result.z = z.cwiseProduct(eg) / tau;
      result.objective = mt.primal_objective + objective_constant;
      result.dual_objective = mt.dual_objective + objective_constant;
    }
    result.setup_time_s = setup_time_s;
    result.solve_time_s = SecondsSince(start);
    return result;
  }
};

Solver::Solver(const Problem& problem, const Settings& settings) {
  const auto start = Clock::now();
  settings.Validate();
  problem.Validate();
  impl_ = std::make_unique<Impl>(problem, settings);
  Impl& im = *impl_;
  im.n = static_cast<int>(problem.c.size());
  im.p = static_cast<int>(problem.A.rows());
  im.m = static_cast<int>(problem.G.rows());
  im.A = problem.A;
  im.G = problem.G;
  im.A.makeCompressed();
  im.G.makeCompressed();
  im.A_orig = im.A;
  im.G_orig = im.G;
  im.objective_constant = problem.objective_constant;
  im.quadratic = problem.quadratic.size() != 0;
  if (im.quadratic) {
    im.quad_orig = problem.quadratic;
  } else {
    im.quad_orig.setZero(im.n);
  }
  im.Allocate();
  SparseMatrix a_in = problem.A;
  SparseMatrix g_in = problem.G;
  a_in.makeCompressed();
  g_in.makeCompressed();
  im.LoadData(problem.c, a_in, problem.b, g_in, problem.h);
  im.kkt = std::make_unique<KktSolver>(im.A, im.G, im.cones, settings.dense_cone_max_dimension,
                                       settings.static_regularization, settings.cone_regularization,
                                       im.quadratic ? &im.quad : nullptr);
  im.setup_time_s = SecondsSince(start);
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

void Solver::UpdateData(const Eigen::VectorXd& c, const SparseMatrix& A, const Eigen::VectorXd& b,
                        const SparseMatrix& G, const Eigen::VectorXd& h) {
  UpdateData(c, A, b, G, h, impl_->quadratic ? impl_->quad_orig : Eigen::VectorXd());
}

void Solver::UpdateData(const Eigen::VectorXd& c, const SparseMatrix& A, const Eigen::VectorXd& b,
                        const SparseMatrix& G, const Eigen::VectorXd& h,
                        const Eigen::VectorXd& quadratic) {
  const auto start = Clock::now();
  Impl& im = *impl_;
  const Eigen::Index expected_quadratic = im.quadratic ? im.n : 0;
  if (quadratic.size() != expected_quadratic) {
    throw ApiError(fmt::format(
        "Solver::UpdateData: quadratic has {} entries, {} expected (the construction's problem "
        "{} a quadratic term)",
        quadratic.size(), expected_quadratic, im.quadratic ? "had" : "had no"));
  }
  CheckQuadraticEntries(quadratic, "Solver::UpdateData");
  if (c.size() != im.n || b.size() != im.p || h.size() != im.m) {
    throw ApiError(fmt::format(
        "Solver::UpdateData: sizes c {}, b {}, h {} differ from the problem's {}, {}, {}", c.size(),
        b.size(), h.size(), im.n, im.p, im.m));
  }
  SparseMatrix a_copy, g_copy;
  const SparseMatrix* a_in = &A;
  const SparseMatrix* g_in = &G;
  if (!A.isCompressed()) {
    a_copy = A;
    a_copy.makeCompressed();
    a_in = &a_copy;
  }
  if (!G.isCompressed()) {
    g_copy = G;
    g_copy.makeCompressed();
    g_in = &g_copy;
  }
  if (!SamePattern(*a_in, im.A)) {
    throw ApiError(
        "Solver::UpdateData: A does not have the sparsity pattern the solver was built with");
  }
  if (!SamePattern(*g_in, im.G)) {
    throw ApiError(
        "Solver::UpdateData: G does not have the sparsity pattern the solver was built with");
  }
  if (!AllFinite(c) || !AllFinite(b) || !AllFinite(h) || !AllFinite(*a_in) || !AllFinite(*g_in)) {
    throw ApiError("Solver::UpdateData: the data have a non-finite entry");
  }
  if (im.quadratic && &quadratic != &im.quad_orig) im.quad_orig = quadratic;
  im.LoadData(c, *a_in, b, *g_in, h);
  im.kkt->UpdateMatrices();
  im.setup_time_s = SecondsSince(start);
}

void Solver::UpdateObjectiveConstant(double objective_constant) {
  if (!std::isfinite(objective_constant)) {
    throw ApiError("Solver::UpdateObjectiveConstant: the constant is not finite");
  }
  impl_->objective_constant = objective_constant;
}

Result Solver::Solve() { return impl_->Run(); }

int Solver::num_variables() const { return impl_->n; }
int Solver::num_equalities() const { return impl_->p; }
int Solver::num_cone_rows() const { return impl_->m; }
long long Solver::factor_nonzeros() const { return impl_->kkt->factor_nonzeros(); }

Result Solve(const Problem& problem, const Settings& settings) {
  Solver solver(problem, settings);
  return solver.Solve();
}

}  // namespace corridor::socp
