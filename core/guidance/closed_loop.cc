#include "core/guidance/closed_loop.h"

#include <fmt/format.h>
#include <algorithm>

#include <chrono>
#include <exception>
#include <optional>
#include <utility>

#include "core/common/error.h"
#include "core/guidance/settings_ranges.h"
#include "core/scp/free_time.h"
#include "core/scp/verification.h"

namespace corridor::guidance {

namespace {

constexpr ClosedLoopIntegerSetting kIntegerSettings[] = {
    {"cycles", &ClosedLoopSettings::cycles, 1, 1000},
    {"intervals_per_cycle", &ClosedLoopSettings::intervals_per_cycle, 1, 1000},
    {"recovery_iterations", &ClosedLoopSettings::recovery_iterations, 0, 100},
};

constexpr ClosedLoopRealSetting kRealSettings[] = {
    {"reference_elastic_weight", &ClosedLoopSettings::reference_elastic_weight, 0.0, 1e9},
};

constexpr ClosedLoopOptionalSetting kOptionalSettings[] = {
    {"reference_proximal_weight", &ClosedLoopSettings::reference_proximal_weight, 0.0, 1e6},
    {"aero_estimate_gain", &ClosedLoopSettings::aero_estimate_gain, 0.0, 1.0},
};

}  // namespace

std::span<const ClosedLoopIntegerSetting> ClosedLoopIntegerSettings() { return kIntegerSettings; }
std::span<const ClosedLoopRealSetting> ClosedLoopRealSettings() { return kRealSettings; }
std::span<const ClosedLoopOptionalSetting> ClosedLoopOptionalSettings() {
  return kOptionalSettings;
}

void ClosedLoopSettings::Validate() const {
  for (const ClosedLoopIntegerSetting& d : kIntegerSettings)
    CheckSetting("ClosedLoopSettings", *this, d);
  for (const ClosedLoopRealSetting& d : kRealSettings) CheckSetting("ClosedLoopSettings", *this, d);
  for (const ClosedLoopOptionalSetting& d : kOptionalSettings)
    CheckSetting("ClosedLoopSettings", *this, d);
  tracking.Validate();
  reference.Validate();
}

const char* ToString(GuidanceMethod method) {
  return method == GuidanceMethod::kSeed ? "seed" : "corridor";
}

void ApplySeedMethod(ClosedLoopSettings& s) {
  s.method = GuidanceMethod::kSeed;
  ApplyTrackingLaw(s.tracking, TrackingLaw::kPrinted);
  s.online_start = ClosedLoopSettings::OnlineStart::kInitialGuess;
  s.reference_proximal_weight = 0.0;
  s.tracking.path_margin = {0.0, 0.0, 0.0};
  s.tracking.keep_reference_bank_sign = false;
  s.reference_elastic_weight = 0.0;
  s.reference_infeasibility_retries = false;
  s.recovery_iterations = 0;
  s.linearize_about_plan = false;
  s.aero_estimate_gain = 0.0;
}

ClosedLoopSettings ParseClosedLoopSettings(const ConfigNode& node, const scp::ScpSettings& base) {
  std::vector<std::string> keys = {"mode",
                                   "method",
                                   "tracking_law",
                                   "error_tolerance",
                                   "export_directory",
                                   "objective",
                                   "bank_deg",
                                   "linearize_about_plan",
                                   "keep_reference_bank_sign",
                                   "reference_infeasibility_retries",
                                   "path_margin",
                                   "online_start"};
  for (const ClosedLoopIntegerSetting& d : kIntegerSettings) keys.emplace_back(d.key);
  for (const ClosedLoopRealSetting& d : kRealSettings) keys.emplace_back(d.key);
  for (const ClosedLoopOptionalSetting& d : kOptionalSettings) keys.emplace_back(d.key);
  for (const TrackingRealSetting& d : TrackingRealSettings()) keys.emplace_back(d.key);
  for (const TrackingOptionalSetting& d : TrackingOptionalSettings()) keys.emplace_back(d.key);
  node.ExpectOnly(keys);
  ClosedLoopSettings s;
  s.reference = base;
  if (node.Has("method") && node.GetEnum("method", {"corridor", "seed"}) == "seed") {
    ApplySeedMethod(s);
  }
  if (node.Has("tracking_law")) {
    ApplyTrackingLaw(s.tracking, node.GetEnum("tracking_law", {"corridor", "printed"}) == "printed"
                                     ? TrackingLaw::kPrinted
                                     : TrackingLaw::kCorridor);
  }
  for (const ClosedLoopIntegerSetting& d : kIntegerSettings) ReadSetting(node, d, s);
  for (const ClosedLoopRealSetting& d : kRealSettings) ReadSetting(node, d, s);
  for (const ClosedLoopOptionalSetting& d : kOptionalSettings) ReadSetting(node, d, s);
  if (node.Has("bank_state_weight") && s.tracking.law == TrackingLaw::kPrinted) {
    node.FailAt("bank_state_weight",
                "no bank_state_weight under the printed tracking law (the bank is its control: "
                "control_weight is R on the bank error)");
  }
  for (const TrackingRealSetting& d : TrackingRealSettings()) ReadSetting(node, d, s.tracking);
  for (const TrackingOptionalSetting& d : TrackingOptionalSettings())
    ReadSetting(node, d, s.tracking);
  s.tracking.export_directory = node.GetString("export_directory", "");
  s.linearize_about_plan = node.GetBool("linearize_about_plan", s.linearize_about_plan);
  s.reference_infeasibility_retries =
      node.GetBool("reference_infeasibility_retries", s.reference_infeasibility_retries);
  if (node.Has("online_start")) {
    s.online_start = node.GetEnum("online_start", {"optimum", "initial-guess"}) == "optimum"
                         ? ClosedLoopSettings::OnlineStart::kOptimum
                         : ClosedLoopSettings::OnlineStart::kInitialGuess;
  }
  if (node.Has("path_margin")) {
    const ConfigNode pm = node.Child("path_margin");
    std::vector<std::string> margin_keys;
    for (const PathMarginSetting& d : PathMarginSettings()) margin_keys.emplace_back(d.key);
    pm.ExpectOnly(margin_keys);
    for (const PathMarginSetting& d : PathMarginSettings())
      ReadSetting(pm, d, s.tracking.path_margin);
  }
  s.tracking.keep_reference_bank_sign =
      node.GetBool("keep_reference_bank_sign", s.tracking.keep_reference_bank_sign);
  if (node.Has("error_tolerance")) {
    const ConfigNode e = node.Child("error_tolerance");
    e.ExpectOnly({"altitude_m", "longitude_deg", "latitude_deg", "speed_m_s", "flight_path_deg",
                  "heading_deg", "bank_deg"});
    const char* names[7] = {"altitude_m",      "longitude_deg", "latitude_deg", "speed_m_s",
                            "flight_path_deg", "heading_deg",   "bank_deg"};
    for (std::size_t j = 0; j < 7; ++j) {
      s.tracking.error_tolerance[j] = e.GetDoubleIn(
          names[j], kErrorToleranceMin, kErrorToleranceMax, s.tracking.error_tolerance[j]);
    }
  }
  if (node.Has("objective")) {
    s.reference.objective =
        scp::ParseObjective(node.GetString("objective"), node.source(), "guidance.objective");
  }
  return s;
}

scp::NodeTrajectory OptimizeReference(const mission::Mission& mission,
                                      const models::EntryModel& model,
                                      const scp::ScpSettings& settings) {
  // A free-final-time mission's reference chooses its flight time (issue 18).
  const scp::ScpResult r = scp::OptimizeMission(mission, model, settings);
  if (r.status == scp::ScpStatus::kSolverFailure || r.trajectory.size() < 2) {
    throw std::runtime_error(fmt::format("reference optimization failed: {}", r.message));
  }
  return r.trajectory;
}

ClosedLoopGuidance::ClosedLoopGuidance(const mission::Mission& mission,
                                       std::shared_ptr<const models::EntryModel> model,
                                       ClosedLoopSettings settings, bool online,
                                       scp::NodeTrajectory reference)
    : Guidance(mission, std::move(model)),
      settings_(std::move(settings)),
      online_(online),
      reference_(std::move(reference)) {
  if (!settings_.aero_estimate_gain) {
    settings_.aero_estimate_gain = online_ ? kOnlineAeroEstimateGain : kOfflineAeroEstimateGain;
  }
  // The tracking law discretizes its error dynamics like the reference.
  settings_.tracking.discretization = settings_.reference.discretization;
  if (!settings_.tracking.bank_error_max_deg) {
    settings_.tracking.bank_error_max_deg =
        online_ ? kOnlineBankErrorMaxDeg : kOfflineBankErrorMaxDeg;
  }
  settings_.Validate();
}

CycleSchedule ClosedLoopGuidance::Schedule(const TrialSetup& /*setup*/) const {
  // The horizon ends at the reference's end: the mission's flight time, or
  // the optimized one of a free-final-time reference (issue 18).
  const double tf =
      mission().free_final_time() ? reference_.time_s.back() : mission().flight_time_s;
  return {settings_.cycles, tf};
}

namespace {

// The solver iterations summed over an SCP run, and its last subproblem's
// status.
int IterationsOf(const scp::ScpResult& r) {
  int n = 0;
  for (const auto& h : r.history) n += h.solver_iterations;
  return n;
}
std::string StatusOf(const scp::ScpResult& r) {
  return r.history.empty() ? std::string("none") : r.history.back().solver_status;
}

// One trial of offline or online tracking: the reference it tracks (online:
// updated every cycle), the last good command and the last good plan.
class ClosedLoopTrial final : public TrialLaw {
 public:
  ClosedLoopTrial(const models::EntryModel& model, const mission::Limits& limits,
                  const ClosedLoopSettings& settings, bool online,
                  const scp::NodeTrajectory& reference)
      : model_(model),
        limits_(limits),
        settings_(settings),
        online_(online),
        reference_(reference),
        command_(scp::BankCommandOf(reference)) {}

  CycleOutput Cycle(const CycleInput& in) override;

 private:
  // The model this cycle's convex problems predict with: the nominal model,
  // or with the aerodynamic estimate updated from `in` (see
  // ClosedLoopSettings::aero_estimate_gain).
  const models::EntryModel& CycleModel(const CycleInput& in);

  const models::EntryModel& model_;
  const mission::Limits& limits_;
  const ClosedLoopSettings& settings_;
  const bool online_;
  scp::NodeTrajectory reference_;  // the reference in force
  plant::BankCommand command_;     // the last good command
  scp::NodeTrajectory last_plan_;  // the last good tracking plan
  // model_ with its lift and drag scaled by the filtered sensed-to-model
  // ratios (EntryModel::lift_scale(), drag_scale()); unset until the first
  // update.
  std::optional<models::EntryModel> estimated_;
};

const models::EntryModel& ClosedLoopTrial::CycleModel(const CycleInput& in) {
  const models::EntryModel& current = estimated_ ? *estimated_ : model_;
  const double gain = settings_.aero_estimate_gain.value_or(0.0);
  if (gain <= 0.0 || !(in.sensed_aero.drag_g >= kAeroEstimateMinDrag_g)) return current;
  const models::Vector7 x = in.navigated.ToScaled(model_.scaling());
  const models::AeroAccelerations predicted = model_.Aero(x[models::kR], x[models::kV]);
  if (!(predicted.lift_g > 0.0) || !(predicted.drag_g > 0.0) || !(in.sensed_aero.lift_g > 0.0)) {
    return current;
  }
  auto filter = [gain](double estimate, double ratio) {
    return estimate + gain * (std::clamp(ratio, kAeroEstimateMin, kAeroEstimateMax) - estimate);
  };
  estimated_ =
      model_.WithAeroScale(filter(current.lift_scale(), in.sensed_aero.lift_g / predicted.lift_g),
                           filter(current.drag_scale(), in.sensed_aero.drag_g / predicted.drag_g));
  return *estimated_;
}

CycleOutput ClosedLoopTrial::Cycle(const CycleInput& in) {
  const models::EntryModel& model = CycleModel(in);
  const int k = in.cycle;
  const double tk = in.time_s;
  const double tf = in.final_time_s;
  const scp::Discretization discretization = settings_.reference.discretization;
  const models::Vector7 x_nav = in.navigated.ToScaled(model.scaling());
  const int intervals = settings_.intervals_per_cycle * (in.cycles - k);
  CycleOutput out;
  SolverUse& use = out.solver;
  CycleRecord rec;
  rec.cycle = k;
  rec.time_s = tk;
  rec.lift_estimate = model.lift_scale();
  rec.drag_estimate = model.drag_scale();
  // The per-cycle reference problem of online guidance: from the current
  // state to the (current) target over the remaining horizon.
  scp::ScpProblem problem;
  problem.initial_state = x_nav;
  problem.initial_time_s = tk;
  problem.final_time_s = tf;
  problem.target = in.target;
  problem.limits = limits_;
  scp::ScpSettings rs = settings_.reference;
  rs.intervals = intervals;
  rs.initial_guess_bank_deg.reset();
  rs.infeasibility_retries = settings_.reference_infeasibility_retries;
  if (settings_.reference_proximal_weight) {
    rs.proximal_weight = *settings_.reference_proximal_weight;
  }
  // One SCP iteration (one reference SOCP) from `guess`.
  auto one_iteration = [&model, &rs](const scp::ScpProblem& p, const scp::NodeTrajectory& guess) {
    scp::ScpOptimizer optimizer(model, p, rs);
    optimizer.Start(&guess);
    optimizer.Step();
    return optimizer.Result();
  };
  if (online_) {
    // One reference SOCP, linearized about the previous reference.
    scp::NodeTrajectory guess = Resample(reference_, tk, tf, intervals, discretization);
    guess.x.front() = x_nav;
    scp::ScpResult r = one_iteration(problem, guess);
    ++use.calls;
    rec.reference_iterations = IterationsOf(r);
    rec.reference_status = StatusOf(r);
    // An infeasible exact problem (the target or a limit is out of the
    // linearization's reach from the current state, typically in the
    // last cycles) is retried elastic: the best reference toward the
    // target within the limits, recorded as "elastic_<status>".
    if (r.status == scp::ScpStatus::kSolverFailure && settings_.reference_elastic_weight > 0.0) {
      scp::ScpProblem elastic_problem = problem;
      elastic_problem.elastic_weight = settings_.reference_elastic_weight;
      scp::ScpResult elastic = one_iteration(elastic_problem, guess);
      ++use.calls;
      rec.reference_iterations += IterationsOf(elastic);
      rec.reference_status = "elastic_" + StatusOf(elastic);
      elastic.solver_time_s += r.solver_time_s;  // both solves count
      if (elastic.status != scp::ScpStatus::kSolverFailure) {
        r = std::move(elastic);
      } else {
        r.solver_time_s = elastic.solver_time_s;
      }
    }
    rec.reference_solve_s = r.solver_time_s;
    use.time_total_s += r.solver_time_s;
    use.time_max_s = std::max(use.time_max_s, r.solver_time_s);
    if (r.status != scp::ScpStatus::kSolverFailure && r.trajectory.size() == guess.size()) {
      reference_ = r.trajectory;
    } else {
      ++use.failures;
      rec.fallback = true;
    }
  }
  const scp::NodeTrajectory grid = Resample(reference_, tk, tf, intervals, discretization);
  std::optional<scp::NodeTrajectory> about;
  if (!online_ && settings_.linearize_about_plan && last_plan_.size() >= 2) {
    about = Resample(last_plan_, tk, tf, intervals, discretization);
  }
  TrackingResult tr =
      SolveTracking(model, grid, x_nav, limits_, settings_.tracking, about ? &*about : nullptr);
  ++use.calls;
  rec.tracking_solve_s = tr.solve_time_s;
  rec.tracking_iterations = tr.iterations;
  use.time_total_s += tr.solve_time_s;
  use.time_max_s = std::max(use.time_max_s, tr.solve_time_s);
  // Online re-plan after a failed tracking QCQP (see
  // ClosedLoopSettings::recovery_iterations): an elastic reference SCP
  // from the nominal flight under the reference's bank history, then the
  // tracking QCQP about it. The cycle's times and iterations include both
  // attempts; its statuses are the re-plan's.
  if (online_ && !tr.usable && settings_.recovery_iterations > 0) {
    scp::ScpProblem recovery_problem = problem;
    recovery_problem.elastic_weight = settings_.reference_elastic_weight;
    scp::ScpSettings recovery_settings = rs;
    recovery_settings.max_iterations = settings_.recovery_iterations;
    const scp::NodeTrajectory flown =
        scp::FlyOnGrid(model, recovery_problem, intervals, scp::BankCommandOf(grid));
    const scp::ScpResult r = scp::Optimize(model, recovery_problem, recovery_settings, &flown);
    use.calls += std::max(1, r.iterations);
    rec.reference_iterations += IterationsOf(r);
    rec.reference_status = "recovery_" + StatusOf(r);
    rec.reference_solve_s += r.solver_time_s;
    use.time_total_s += r.solver_time_s;
    use.time_max_s = std::max(use.time_max_s, r.solver_time_s);
    if (r.status != scp::ScpStatus::kSolverFailure && r.trajectory.size() == grid.size()) {
      const scp::NodeTrajectory replanned =
          Resample(r.trajectory, tk, tf, intervals, discretization);
      TrackingResult retry = SolveTracking(model, replanned, x_nav, limits_, settings_.tracking);
      ++use.calls;
      rec.tracking_solve_s += retry.solve_time_s;
      rec.tracking_iterations += retry.iterations;
      use.time_total_s += retry.solve_time_s;
      use.time_max_s = std::max(use.time_max_s, retry.solve_time_s);
      tr.status = retry.status;
      if (retry.usable) {
        tr = std::move(retry);
        reference_ = r.trajectory;
        if (rec.fallback) {  // the cycle's first reference had failed
          rec.fallback = false;
          --use.failures;
        }
      }
    }
  }
  rec.tracking_status = socp::ToString(tr.status);
  if (tr.usable) {
    command_ = scp::BankCommandOf(tr.plan);
    last_plan_ = tr.plan;
  } else {
    ++use.failures;
    rec.fallback = true;
  }
  out.command = command_;
  out.record = std::move(rec);
  return out;
}

}  // namespace

std::unique_ptr<TrialLaw> ClosedLoopGuidance::Start(const TrialSetup& /*setup*/) const {
  return std::make_unique<ClosedLoopTrial>(model(), mission().limits, settings_, online_,
                                           reference_);
}

namespace {

LawRegistration ClosedLoopLaw(bool online) {
  LawRegistration r;
  r.mode = online ? "online" : "offline";
  r.parse = [](const ConfigNode& block, const GuidanceContext& context) {
    auto s = std::make_shared<ClosedLoopLawSettings>();
    s->loop = ParseClosedLoopSettings(block, context.optimizer);
    return std::shared_ptr<const LawSettings>(std::move(s));
  };
  // The reference is optimized once, here, with the nominal models and
  // shared read-only by every trial.
  r.make = [online](const LawSettings& settings,
                    const mission::Mission& mission) -> std::unique_ptr<Guidance> {
    const ClosedLoopSettings& loop = SettingsAs<ClosedLoopLawSettings>(settings).loop;
    auto model = std::make_shared<const models::EntryModel>(mission.model);
    scp::NodeTrajectory reference =
        online && loop.online_start == ClosedLoopSettings::OnlineStart::kInitialGuess
            ? scp::InitialGuess(*model, scp::ProblemFromMission(mission, model->scaling()),
                                loop.reference)
            : OptimizeReference(mission, *model, loop.reference);
    return std::make_unique<ClosedLoopGuidance>(mission, std::move(model), loop, online,
                                                std::move(reference));
  };
  return r;
}

}  // namespace

LawRegistration OfflineLaw() { return ClosedLoopLaw(false); }
LawRegistration OnlineLaw() { return ClosedLoopLaw(true); }

}  // namespace corridor::guidance
