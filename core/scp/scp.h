#pragma once
// Entry trajectory optimization by sequential convex programming (Wang 2018,
// chapter 5): the 7-state bank-rate model transcribed by core/scp/transcription.h
// (the exact discretization by default, the seed's trapezoid on request), linearized
// about the previous iterate, solved as a sequence of SOCPs by one of three
// algorithms:
//
//   basic         Algorithm 5.1: fixed componentwise trust region (5.46).
//   line-search   Algorithm 5.2: quadratic trust region with slack s
//                 (||x_i - x_i^k||^2 <= s_i, + w_s ||s||_2 in the objective),
//                 l1 merit function and a line search with both Goldstein
//                 conditions (5.75), see GoldsteinLineSearch().
//   trust-region  Algorithm 5.3: virtual control nu_i (||nu_i|| <= eta_i,
//                 + w_eta ||eta||_2), acceptance by the ratio of the actual
//                 to the predicted merit decrease (5.82-5.84), see
//                 EvaluateTrustRegionStep().
//
// Corridor adds to the printed algorithms a handful of devices, each a named
// setting of ScpSettings with Corridor's choice as its default;
// ApplySeedMethod() switches all of them to the printed method (docs/ablation.md
// measures what each one buys).
//
// Time grid: N equal intervals (N + 1 nodes) over [t0, tf]. Decision vector
// y = (x_0..x_N, u_0..u_N, extras), x_i the dimensionless 7-state and u_i the
// dimensionless bank rate. With the trapezoid the planet-rotation terms are
// evaluated on the previous iterate (not linearized), as in the seed; the
// exact discretization differentiates the full dynamics.
//
// Conventions the seed leaves open, chosen here (docs/scp-details.md):
//   * path constraints enter the merit function normalized by their limits
//     (p / p_max - 1), so mu_2 weighs comparable quantities;
//   * the Goldstein test uses the directional derivative of the merit function
//     at the base point along the step (the textbook form), evaluated by a
//     forward difference;
//   * the predicted merit (5.83) measures h^_i, the violation of the
//     linearized dynamics (5.78) about the current reference, with each
//     candidate's own virtual controls: zero (to solver accuracy) at the
//     subproblem's solution, and at the reference itself its nonlinear defect
//     less what its virtual controls inject;
//   * the heat-load objective is the trapezoidal integral of the heat rate in
//     kW/m^2 over dimensionless time (the seed's unit), reported in J/m^2 too.

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/mission/mission.h"
#include "core/models/entry_dynamics.h"
#include "core/plant/bank_command.h"
#include "core/plant/plant.h"
#include "core/scp/transcription.h"
#include "core/solver/socp.h"

namespace corridor::scp {

enum class Objective { kMinFinalSpeed, kMaxFinalSpeed, kMinHeatLoad };
enum class Algorithm { kBasic, kLineSearch, kTrustRegion };

// "min-final-speed", "max-final-speed", "min-heat-load"; Parse* throw
// InputError (field `field`) on an unknown name.
const char* ToString(Objective objective);
const char* ToString(Algorithm algorithm);
Objective ParseObjective(const std::string& name, const std::string& source,
                         const std::string& field);
Algorithm ParseAlgorithm(const std::string& name, const std::string& source,
                         const std::string& field);

// Per-state vectors in user units: m, deg, deg, m/s, deg, deg, deg.
using StateVectorSi = std::array<double, 7>;

// The lower bound of ScpSettings::proximal_decay in its settings_ranges.h entry.
inline constexpr double kProximalDecayMin = 1e-3;

// Which method a settings object was preset to (optimizer.method): Corridor's
// (the default, every addition on) or the seed's as printed
// (ApplySeedMethod()).
enum class Method { kCorridor, kSeed };
// "corridor", "seed"; Parse throws InputError (field `field`) otherwise.
const char* ToString(Method method);
Method ParseMethod(const std::string& name, const std::string& source, const std::string& field);

// How the initial guess is made when ScpSettings::initial_guess_bank_deg is
// unset: the ramp grid (Corridor) or a constant control (Algorithm 5.1,
// step 1, as printed).
enum class InitialGuessKind { kRampGrid, kConstantControl };
// "ramp-grid", "constant-control"; Parse throws InputError otherwise.
const char* ToString(InitialGuessKind kind);
InitialGuessKind ParseInitialGuessKind(const std::string& name, const std::string& source,
                                       const std::string& field);

// The range of every numeric field (and of every per-state entry) is
// declared once in core/scp/settings_ranges.h; Validate() and
// ParseScpSettings() check it.
struct ScpSettings {
  // The preset these settings started from (informational: the behaviour is
  // that of the fields below; ApplySeedMethod() sets it to kSeed).
  Method method = Method::kCorridor;
  Objective objective = Objective::kMinFinalSpeed;
  Algorithm algorithm = Algorithm::kBasic;
  int intervals = 200;  // N; the mission key is `nodes` (docs/file-formats.md)
  // The discretization of the dynamics (see core/scp/transcription.h). Exact
  // by default: the optimum flies what it plans (docs/scp.md); the guidance
  // tuning for exact references is in docs/guidance.md.
  Discretization discretization = Discretization::kExact;
  // 30 until lead8. The mission sweep's runs that converge take 5-85
  // iterations, and a run that converges is the same under any larger
  // limit (docs/scp.md, "The iteration limit").
  int max_iterations = 100;
  // Algorithm 5.1's fixed trust region.
  StateVectorSi trust_region = {10e3, 20.0, 20.0, 500.0, 20.0, 20.0, 20.0};
  // Algorithm 5.3's initial trust region.
  StateVectorSi initial_trust_region = {20e3, 20.0, 20.0, 500.0, 20.0, 20.0, 20.0};
  // Convergence: every state's largest change between iterations below these.
  // Unset: the seed's values, [100 m, 0.05, 0.05 deg, 1 m/s, 0.05, 0.05,
  // 1 deg] for the basic algorithm (Examples 1 and 2) and [200 m, 0.1, 0.1
  // deg, 1 m/s, 0.1, 0.1, 1 deg] for the others (section 5.6).
  std::optional<StateVectorSi> tolerance;
  StateVectorSi Tolerance() const;
  // Weight w_u of ||u||_2 (the dimensionless bank-rate history) added to every
  // subproblem's objective, 0 to disable. Linear objectives leave flat
  // directions in the bank history; without this small penalty the interior
  // point solution jumps between optimal faces and basic SCP can fall into a
  // two-cycle. It prefers smooth bank profiles; with a positive weight the
  // result is the optimum of the regularized objective (docs/scp-details.md).
  double control_regularization = 0.0;
  // Weight w_p of the proximal term sum_i ||(x_i - x_i^k) ./ delta||^2 added
  // to the basic algorithm's subproblems (delta its trust region), 0 to
  // disable (the other two algorithms have their own step control). It vanishes at a fixed point,
  // so a converged solution is unchanged, but it removes the flat directions of the linearized
  // problem (the bank sign near sigma = 0, where d cos(sigma) / d sigma = 0) along which
  // consecutive subproblems otherwise jump to opposite corners of the trust region and cycle
  // (docs/scp-details.md).
  double proximal_weight = 1e-3;
  // Once the exact terminal conditions are imposed, the proximal weight is
  // halved after every iteration whose largest change (in units of the
  // tolerance) fell below proximal_decay times the previous one, and doubled
  // otherwise, within [proximal_weight / 64, 64 proximal_weight].
  double proximal_decay = 0.6;
  // Step acceleration of the basic algorithm (once the exact terminal
  // conditions apply). With c the cosine between the last two full steps
  // (in units of the tolerance), the next linearization point is the
  // midpoint of the step when c < -0.3 (a reversal, the start of a cycle)
  // and twice the step when c > 0.95 (a steady drift, which the proximal
  // term slows down); from c > 0.9 on, the proximal weight is not raised
  // either.
  // Convergence is still judged on the full step z - ref, and a converged
  // trajectory is a subproblem's solution z, so this changes the path, not
  // the criterion. Unset: on for the min-heat-load objective and off for the
  // final-speed objectives (docs/scp-details.md gives the reason and the
  // measurements).
  std::optional<bool> step_acceleration;
  bool StepAcceleration() const {
    return step_acceleration.value_or(objective == Objective::kMinHeatLoad);
  }
  double slack_weight = 0.01;            // w_s (5.2)
  double merit_dynamics_weight = 100.0;  // mu_1
  double merit_path_weight = 100.0;      // mu_2
  double goldstein_parameter = 0.4;      // lambda
  double contraction = 0.5;              // c
  int max_line_search_steps = 10;
  double virtual_control_weight = 100.0;  // w_eta (5.3)
  double acceptance_ratio = 0.3;          // xi
  double trust_region_growth = 1.1;       // beta_1
  double trust_region_shrink = 0.5;       // beta_2
  // The initial guess flies the nominal dynamics under a bank command running
  // linearly from a start bank (at t0) to an end bank (at tf), through the
  // rate-limited actuator from the entry bank. When unset ("auto"), both are
  // chosen on a 10 deg grid within +-min(60, bank_max) so that the propagated
  // trajectory best fits the problem: the largest terminal error in units of
  // the (initial) trust region, plus 100 times the largest relative
  // path-constraint excess. A guess inside the trust region keeps the first
  // subproblem feasible under the hard terminal conditions.
  std::optional<std::array<double, 2>> initial_guess_bank_deg;
  // With initial_guess_bank_deg unset: kRampGrid searches the grid above;
  // kConstantControl flies the constant bank rate
  // initial_guess_bank_rate_deg_s from the entry bank (the seed's "specific
  // constant control", which the dissertation does not give; 0 holds the
  // entry bank), clipped to the bank limit; the rate is clipped to
  // +-limits.bank_rate_max_deg_s at run time.
  InitialGuessKind initial_guess = InitialGuessKind::kRampGrid;
  double initial_guess_bank_rate_deg_s = 0.0;
  // Terminal continuation (all algorithms): while the reference is farther
  // from a terminal condition than 0.3 of the trust region, the condition is
  // moved to the edge of that reach, so early subproblems stay feasible under
  // a poor guess; false imposes the exact terminal conditions from the first
  // subproblem, as printed.
  bool terminal_continuation = true;
  // Infeasibility retries (all algorithms): an infeasible subproblem is
  // solved again with the trust region widened 2x up to 16x, then with the
  // continuation reach halved down to 1/16; false ends the run with
  // kSolverFailure at the first infeasible subproblem, as printed.
  bool infeasibility_retries = true;
  // Weight mu_T of the l1 distance of the final node from the terminal
  // conditions in the merit functions (5.70, 5.82, 5.83), a Corridor addition
  // (the printed merits have no such term: 0), so that the progress of the
  // terminal continuation counts as a decrease. Corridor's default is
  // mu_1's 100 (docs/scp.md compares other weights).
  double merit_terminal_weight = 100.0;
  // Trust region (Algorithm 5.3), a Corridor change: every subproblem
  // penalizes the terminal conditions, terminal_penalty_weight times the l1
  // distance of the final node from the target (dimensionless), instead of
  // imposing them as equalities under the terminal continuation, and the
  // merit functions weigh the terminal error with the same weight. The
  // subproblem then minimizes the model merit its ratio test measures
  // against, so the predicted decrease is never negative; with hard
  // conditions it was negative whenever reaching the target cost more
  // virtual control than the merit paid for the progress, the steps were
  // rejected and the radius shrank to nothing (7 of the 39 sweep cells at
  // the iteration limit, docs/scp.md). A run whose steps fall within the
  // tolerance while the terminal error exceeds it is at a stationary point
  // of too light a penalty: the weight is multiplied by
  // kTerminalPenaltyGrowth and the trust region restarts from its initial
  // size, at most kTerminalPenaltyRaises times; after that the run ends
  // kTerminalUnreachable. A subproblem the solver cannot solve is a rejected
  // step (the radius shrinks) instead of the end of the run. false: the hard
  // conditions, the continuation and merit_terminal_weight, as before (the
  // printed method: false).
  bool terminal_penalty = true;
  double terminal_penalty_weight = 1e4;
  // State bounds (5.43) in user units.
  double altitude_min_m = 0.0;
  double altitude_max_m = 200e3;
  double speed_min_m_s = 10.0;
  double speed_max_m_s = 12000.0;
  double flight_path_min_deg = -89.0;
  double flight_path_max_deg = 89.0;
  socp::Settings solver;
  // When set, every subproblem is written there as CBF (iteration_NNN.cbf).
  std::string export_directory;

  // Throws ApiError naming the first invalid setting and its valid range.
  void Validate() const;
};

// Presets `settings` to Algorithms 5.1-5.3 as printed, leaving the problem
// fields (objective, algorithm, intervals, max_iterations, trust regions,
// tolerance, state bounds, solver, export) alone: no proximal term, no
// control regularization, no step acceleration, no terminal continuation, no
// infeasibility retries, no terminal error in the merit (mu_T 0), the constant-control
// initial guess (bank rate 0), the printed weights and line-search and
// trust-region parameters (w_s 0.01, mu 100/100, lambda 0.4, c 0.5, w_eta
// 100, xi 0.3, beta 1.1/0.5) and the trapezoidal discretization; method
// becomes kSeed.
//
// What the printed method cannot run without, and keeps in seed mode: a cap
// on the line-search trials (max_line_search_steps; the dissertation expects a
// step "after a finite number of trials") and the rule that a full step
// (alpha = 1) that the Goldstein test finds too short is taken (the step
// cannot extend past the subproblem's solution, and Remark 5.4 expects full
// steps in most iterations); the choice of the constant control of the
// initial guess (0); and that a failed subproblem ends the run with a status.
void ApplySeedMethod(ScpSettings& settings);

// Reads the optional `optimizer:` block of a mission file into settings
// (unknown keys and out-of-range values throw InputError). The key
// `method: corridor | seed` selects the preset first (seed:
// ApplySeedMethod()); every other key present then overrides it.
ScpSettings ParseScpSettings(const ConfigNode& node);

// The Goldstein conditions (5.75) for a step length alpha > 0 along a
// direction with directional derivative `slope` of the merit at the base
// point (merit `merit_base`), with parameter lambda in (0, 0.5):
//   kTooLong   merit_trial > merit_base + lambda alpha slope (not a
//              sufficient decrease);
//   kTooShort  merit_trial < merit_base + (1 - lambda) alpha slope (a
//              decrease larger than the linear model's, a step that could be
//              longer);
//   kAccepted  otherwise (both conditions hold).
enum class GoldsteinOutcome { kAccepted, kTooLong, kTooShort };
GoldsteinOutcome GoldsteinTest(double merit_base, double slope, double alpha, double merit_trial,
                               double lambda);

struct LineSearchResult {
  double step_length = 0.0;  // the step taken; 0 when no tested step decreased enough
  double merit = 0.0;        // the merit at that step (merit_base when none)
  int trials = 0;            // merit evaluations
  GoldsteinOutcome last = GoldsteinOutcome::kTooLong;  // the test of the step taken
  // Whether a step was taken: both conditions held, or the full step was too
  // short, or (trials exhausted) the tested step of lowest merit among those
  // with a sufficient decrease.
  bool found() const { return step_length > 0.0; }
};

// Finds a step length in (0, 1] satisfying both Goldstein conditions, every
// candidate tested with `merit_at(alpha)`. It starts at alpha = 1 (the
// subproblem's solution); a too-long step is contracted by `contraction`
// until a too-short one brackets the window, which is then bisected. A full
// step that is too short is taken (it is the longest step allowed). When
// `max_trials` run out, the tested step with a sufficient decrease and the
// lowest merit is taken; when no tested step had a sufficient decrease, none
// is taken (step_length 0) and the caller must not move. No untested step is
// ever returned.
LineSearchResult GoldsteinLineSearch(const std::function<double(double)>& merit_at,
                                     double merit_base, double slope, double lambda,
                                     double contraction, int max_trials);

// The terms of the l1 merit functions (5.70, 5.82, 5.83) of one candidate,
// all in the SOCP's dimensionless units.
struct MeritTerms {
  // J: the objective (5.71 / 5.84: the nonlinear one for the actual merit,
  // the subproblem's linearized one (5.80) for the predicted merit), with the
  // slack penalty w_s ||s|| of the line search and the control
  // regularization, but without the virtual-control penalty.
  double objective = 0.0;
  double virtual_control_norm = 0.0;  // ||eta||_2; MeritValue weighs it by w_eta (5.84)
  double dynamics_l1 = 0.0;           // sum_i ||h_i||_1 (or of the linearized h^_i)
  double path_l1 = 0.0;               // sum_i ||g_i^+||_1, normalized by the limits
  double terminal_l1 = 0.0;           // l1 terminal error; MeritValue weighs it by mu_T
};
// J + w_eta ||eta|| + mu_1 dynamics + mu_T terminal + mu_2 path.
double MeritValue(const MeritTerms& terms, const ScpSettings& settings);
// The same with the terminal error weighted by `terminal_weight` instead of
// settings.merit_terminal_weight (the trust region's terminal penalty).
double MeritValue(const MeritTerms& terms, const ScpSettings& settings, double terminal_weight);

// Algorithm 5.3, step 4: the actual decrease phi(z^{k-1}) - phi(z^k), the
// predicted decrease phi^(z^{k-1}) - phi^(z^k), their ratio (+-infinity for a
// zero prediction with a nonzero actual decrease, 1 when both vanish), and
// acceptance as printed: actual >= acceptance_ratio * predicted.
struct TrustRegionStep {
  double actual_decrease = 0.0;
  double predicted_decrease = 0.0;
  double ratio = 1.0;
  bool accepted = false;
};
TrustRegionStep EvaluateTrustRegionStep(double merit_reference, double merit_candidate,
                                        double model_merit_reference, double model_merit_candidate,
                                        double acceptance_ratio);

// A trajectory on the transcription grid.
struct NodeTrajectory {
  std::vector<double> time_s;
  std::vector<models::Vector7> x;  // dimensionless 7-states
  std::vector<double> u;           // dimensionless bank rates
  std::size_t size() const { return time_s.size(); }
};

struct IterationRecord {
  int iteration = 0;
  double objective = 0.0;  // in the objective's user unit (m/s or J/m^2)
  double merit = 0.0;      // l1 merit of the accepted iterate (dimensionless objective)
  // The line search's alpha; the basic algorithm's step factor (0.5 or 2
  // under step acceleration, 1 otherwise); the trust-region algorithm's ratio
  // of actual to predicted merit decrease (TrustRegionStep::ratio).
  double step_length = 1.0;
  // The factor on the trust region of this iteration's last subproblem: the
  // trust-region algorithm's scale of its initial radius (1 for the others)
  // times the infeasibility retries' widening.
  double trust_radius_scale = 1.0;
  StateVectorSi max_change{};  // largest change of each state vs. the previous iterate
  bool accepted = true;
  // The subproblem's socp::ToString(status), or kNonFiniteLinearization when
  // the linearization about the iterate was not finite and no subproblem was
  // solved (the iteration then fails as an infeasible subproblem does).
  std::string solver_status;
  int solver_iterations = 0;
  double solver_time_s = 0.0;
  double defect_norm = 0.0;  // max |h_i| of the nonlinear dynamics defects
};

inline constexpr const char* kNonFiniteLinearization = "non_finite_linearization";

// kLineSearchFailure: no tested step length decreased the merit enough
// (GoldsteinLineSearch); the result is the last accepted iterate.
// kTerminalUnreachable: the target is out of reach. Either the trust-region
// steps converged with the terminal conditions violated at the largest
// terminal penalty (ScpSettings::terminal_penalty), a stationary point at
// which the penalized problem cannot reach the target; or a run of any
// algorithm reached max_iterations with the target beyond the range that
// full lift up flies from the start (the message gives the shortfall).
enum class ScpStatus {
  kConverged,
  kMaxIterations,
  kSolverFailure,
  kLineSearchFailure,
  kTerminalUnreachable
};

// The terminal penalty's growth factor and the number of raises
// (ScpSettings::terminal_penalty).
inline constexpr double kTerminalPenaltyGrowth = 10.0;
inline constexpr int kTerminalPenaltyRaises = 3;
// A trust-region run whose radius falls below this fraction of the initial
// trust region after unsolvable subproblems ends kSolverFailure.
inline constexpr double kTrustRegionMinScale = 1e-6;
const char* ToString(ScpStatus status);

// The optimization problem: start state (at t0) and the mission's target,
// limits and final time.
struct ScpProblem {
  models::Vector7 initial_state;  // dimensionless, bank included
  double initial_time_s = 0.0;
  double final_time_s = 1600.0;
  mission::Target target;
  mission::Limits limits;
  // Elastic subproblems (0 = off, the default: the subproblem as printed).
  // When positive, the five terminal conditions become |x_N,j - goal_j| <= e_j
  // and the linearized path constraints p_i / p_max <= 1 + s_i, with e_j,
  // s_i >= 0 added to the objective as elastic_weight (sum_j e_j / tol_j +
  // 1000 sum_i s_i), tol the convergence tolerance (dimensionless). At weight
  // 1, a terminal error of one tolerance costs as much as the whole
  // dimensionless final speed, and 1 % over a limit as ten tolerances. Every
  // subproblem is then feasible, and where the exact one is feasible in the
  // same trust region the solutions agree (an exact penalty; tested). Online
  // guidance uses it to retry a per-cycle reference SOCP that is infeasible
  // from the current state. The bank and bank-rate limits and the trust
  // region stay hard.
  double elastic_weight = 0.0;
};

struct ScpResult {
  ScpStatus status = ScpStatus::kMaxIterations;
  std::string message;
  int iterations = 0;
  NodeTrajectory trajectory;
  double objective_value = 0.0;       // user unit: m/s, or J/m^2 for heat load
  double heat_load_seed_units = 0.0;  // trapezoid of kW/m^2 over dimensionless time
  std::vector<IterationRecord> history;
  double total_time_s = 0.0;
  double solver_time_s = 0.0;
  int socp_solves = 0;
  bool converged() const { return status == ScpStatus::kConverged; }
};

// Whether a subproblem solution can serve as the next iterate or guidance
// command: optimal or optimal_inaccurate, or a solve that stopped early
// (max_iterations or numerical_error) with finite x, normalized primal and
// dual residuals <= 1e-6 and relative gap <= 1e-3 (the next linearization
// corrects it).
bool UsableSolution(const socp::Result& result);

// Flies the nominal model (the CVODE plant, nominal environment) from the
// problem's initial state and time under `command` to its final time, and
// samples the flight on `intervals` equal steps, bank rates included; the
// first node is the initial state exactly. A flight that fails early holds
// its last state on the remaining nodes. `summary`, when given, receives the
// flight's summary. `tolerance` is CVODE's relative and absolute tolerance.
inline constexpr double kGuessFlightTolerance = 1e-8;
NodeTrajectory FlyOnGrid(const models::EntryModel& model, const ScpProblem& problem, int intervals,
                         const plant::BankCommand& command, plant::FlightSummary* summary = nullptr,
                         double tolerance = kGuessFlightTolerance);

// The initial guess of every algorithm: the nominal flight from the initial
// state (FlyOnGrid) under the bank command that ScpSettings chooses: the
// linear ramp initial_guess_bank_deg when set, otherwise the best ramp of the
// grid (kRampGrid) or the constant bank rate (kConstantControl).
NodeTrajectory InitialGuess(const models::EntryModel& model, const ScpProblem& problem,
                            const ScpSettings& settings);

// One SCP run as an explicit iteration, for callers that drive it (online
// guidance runs one iteration per cycle):
//
//   ScpOptimizer optimizer(model, problem, settings);  // validates (ApiError)
//   optimizer.Start(&guess);                           // or Start() for InitialGuess()
//   while (optimizer.Step()) {}                        // or as many steps as wanted
//   ScpResult result = optimizer.Result();
//
// Each Step() is one iteration of the chosen algorithm: the subproblem about
// the current reference with its infeasibility retries, the algorithm's
// acceptance rule (Algorithm 5.1's step with the step acceleration, 5.2's
// Goldstein line search, 5.3's ratio test), and the convergence test (5.74,
// 5.81). The run ends at convergence, at a subproblem that is not usable
// (kSolverFailure), when the line search finds no step (kLineSearchFailure) or
// at max_iterations; Step() then returns false. The optimizer keeps copies of
// the problem and settings; the model must outlive it.
class ScpOptimizer {
 public:
  ScpOptimizer(const models::EntryModel& model, const ScpProblem& problem,
               const ScpSettings& settings);
  ~ScpOptimizer();
  ScpOptimizer(const ScpOptimizer&) = delete;
  ScpOptimizer& operator=(const ScpOptimizer&) = delete;

  // (Re)starts from `initial_guess` (its first node replaced by the problem's
  // initial state), or InitialGuess() when null; clears the history. Throws
  // ApiError when the guess is not on the grid.
  void Start(const NodeTrajectory* initial_guess = nullptr);
  // Runs one iteration; returns whether the run goes on. Throws ApiError
  // before Start() or after the run has ended.
  bool Step();

  bool finished() const;
  // The final status once finished(); kMaxIterations while running.
  ScpStatus status() const;
  int iterations() const;  // iterations run since Start()
  // The current reference: the last accepted iterate (the converged
  // subproblem solution after convergence).
  NodeTrajectory Current() const;
  const std::vector<IterationRecord>& history() const;
  // The result so far: Current(), its objective, the history and timing. Before
  // the run has ended the status is kMaxIterations with a message saying so.
  ScpResult Result() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Runs the chosen algorithm from `initial_guess` (InitialGuess() when empty)
// to its end: ScpOptimizer's Start(), Step() until it returns false, Result().
ScpResult Optimize(const models::EntryModel& model, const ScpProblem& problem,
                   const ScpSettings& settings, const NodeTrajectory* initial_guess = nullptr);

// The mission's problem from its entry interface.
ScpProblem ProblemFromMission(const mission::Mission& mission, const models::Scaling& scaling);

}  // namespace corridor::scp
