#pragma once
// Closed-loop reference-tracking guidance against the CVODE plant (Wang 2018,
// chapter 6): offline tracking (the reference is optimized once at the entry
// interface, then only tracked) and online tracking (Algorithm 6.3: every
// cycle one reference SOCP from the current state to the target over the
// remaining horizon, linearized about the previous cycle's reference, then
// the tracking QCQP).
//
// Guidance flies kG cycles over [t0, tf]; each cycle spans `intervals per
// cycle` grid steps, so the problem at cycle k (0-based) has
// intervals_per_cycle * (kG - k) intervals. The tracking solution is applied
// on [t_k, t_k+1] as a piecewise-linear bank command through the rate-limited
// actuator. The plant flies the true (dispersed) environment; guidance uses
// the nominal models (online: with lift and drag scaled by its in-flight
// estimate, ClosedLoopSettings::aero_estimate_gain) and the navigated state
// (true state plus the navigation error of the cycle). When an online
// cycle's tracking QCQP fails, the cycle first re-plans its reference from a
// nominal flight (see ClosedLoopSettings::recovery_iterations). When a convex solve still fails,
// guidance keeps flying the last good command (and keeps the last good
// reference) and records a fallback; a trial never crashes.

#include <memory>

#include "core/guidance/guidance.h"
#include "core/guidance/open_loop.h"
#include "core/guidance/registry.h"
#include "core/guidance/tracking.h"
#include "core/scp/scp.h"

namespace corridor::guidance {

// The aerodynamic estimate (ClosedLoopSettings::aero_estimate_gain) is
// updated only when the sensed drag is at least this (g0): above the
// sensible atmosphere the accelerations carry no information. Each ratio is
// clamped to [kAeroEstimateMin, kAeroEstimateMax] before it is filtered.
inline constexpr double kAeroEstimateMinDrag_g = 0.05;
inline constexpr double kAeroEstimateMin = 0.5;
inline constexpr double kAeroEstimateMax = 2.0;
// The filter gains when ClosedLoopSettings::aero_estimate_gain is unset.
inline constexpr double kOnlineAeroEstimateGain = 0.5;
inline constexpr double kOfflineAeroEstimateGain = 0.0;

// Corridor's guidance (the default) or the guidance as printed in Wang (2018),
// Algorithms 6.1-6.3 (ApplySeedMethod()), mirroring scp::Method.
enum class GuidanceMethod { kCorridor, kSeed };
const char* ToString(GuidanceMethod method);

// The range of every numeric field (and of the tracking settings) is
// declared once in core/guidance/settings_ranges.h; Validate() and
// ParseClosedLoopSettings() check it.
struct ClosedLoopSettings {
  // Which preset the settings started from (informational: what acts is the
  // fields below; ApplySeedMethod() sets it to kSeed).
  GuidanceMethod method = GuidanceMethod::kCorridor;
  int cycles = 20;  // kG
  int intervals_per_cycle = 20;
  TrackingSettings tracking;
  // Offline guidance: linearize each cycle's tracking problem about the
  // previous cycle's plan (true) instead of about the fixed reference (false,
  // Problem 6.1 as printed). The cost still measures the distance to the
  // reference; only the model the correction is computed with changes. Off
  // by default (the campaign comparison is in docs/guidance.md).
  // Online guidance always linearizes about its fresh reference.
  bool linearize_about_plan = false;
  // Online guidance: when a cycle's reference SOCP is infeasible with the
  // exact terminal conditions and hard path limits, it is solved once more
  // elastic with this weight (scp::ScpProblem::elastic_weight): the terminal
  // errors and path excesses become penalized variables, so the cycle gets
  // the nearest reference the nominal model can fly instead of falling back
  // to the previous one. 0 disables the retry (the cycle then falls back).
  double reference_elastic_weight = 1.0;
  // Online guidance: whether an infeasible per-cycle reference SOCP is first
  // retried with the trust region widened and the terminal reach halved (the
  // offline optimizer's scp::ScpSettings::infeasibility_retries, up to eight
  // more solves) before the elastic retry. Off by default: on the shipped
  // online campaign the retries cost 47 % of the reference IPM iterations,
  // and without them all three limits held in 108 trials of 200 instead of
  // 102, the targets reached within 10 km in 147 instead of 151 (McNemar
  // p = 0.031 and 0.29; docs/ablation.md). The offline optimizer keeps its
  // own setting.
  bool reference_infeasibility_retries = false;
  // Online guidance: when a cycle's tracking QCQP fails (typically infeasible
  // within the state-error tolerance because the single-iteration reference
  // has drifted away from what the nominal model can fly, which happens when
  // the target is out of reach), the cycle re-plans once before falling
  // back. The reference's bank history is flown from the current state
  // through the plant with nominal models (scp::FlyOnGrid); an elastic
  // reference SCP (weight reference_elastic_weight) runs from that
  // dynamically consistent trajectory for up to this many iterations, and
  // the tracking QCQP is solved again about its result. The cycle's reference_status then reads
  // "recovery_<status>". 0 disables the re-plan (the cycle falls back to the
  // last good command). Measured effect: docs/guidance.md.
  int recovery_iterations = 10;
  // Online guidance: what the first cycle's reference SOCP is linearized
  // about. kOptimum (the default): the reference optimized to convergence at
  // the entry interface. kInitialGuess: the optimizer's initial guess, not
  // optimized (Algorithm 6.3, step 2, as printed; with `optimizer.method:
  // seed` it is the constant-control propagation), so the references
  // converge over the cycles instead. Offline guidance always tracks the
  // optimum.
  enum class OnlineStart { kOptimum, kInitialGuess };
  OnlineStart online_start = OnlineStart::kOptimum;
  // Online guidance: the weight of the proximal term in each cycle's
  // reference SOCP (scp::ScpSettings::proximal_weight, basic algorithm).
  // Unset keeps the optimizer's weight; 0 removes the term, as the printed
  // Algorithm 6.3 has it (one SOCP per cycle never reaches the fixed point
  // at which the term vanishes, so it damps every cycle's update).
  std::optional<double> reference_proximal_weight;
  // In-flight estimate of the vehicle's aerodynamics. Every cycle whose
  // sensed drag (CycleInput::sensed_aero) is at least
  // kAeroEstimateMinDrag_g, the ratios of the sensed lift and drag
  // accelerations to the guidance model's at the navigated state are
  // filtered, estimate += gain (ratio - estimate), starting from 1; the
  // cycle's convex problems (the online reference SOCP, its re-plan and the
  // tracking QCQP) then predict with the model's lift and drag scaled by the
  // estimates (models::EntryModel::WithAeroScale). A ratio lumps density and
  // coefficient, since only their product acts on the trajectory; the
  // heat-rate and dynamic-pressure predictions therefore stay nominal, while
  // the normal load follows the scaled accelerations. 0 switches the
  // estimate off. Unset: kOnlineAeroEstimateGain under online guidance,
  // kOfflineAeroEstimateGain (off) under offline guidance, whose fixed
  // reference was optimized for the nominal vehicle (measured in
  // docs/guidance.md, "In-flight aerodynamic estimate"). The printed method
  // has no estimate (ApplySeedMethod sets 0).
  std::optional<double> aero_estimate_gain;
  // The per-cycle reference SOCP of online guidance (its objective, trust
  // region and solver settings; the grid and iteration count are set per cycle).
  scp::ScpSettings reference;
  void Validate() const;
};

// The guidance as printed (Algorithms 6.1-6.3): the printed tracking law and
// weights (ApplyTrackingLaw(kPrinted)), online_start kInitialGuess,
// reference_proximal_weight 0, no path margins, no bank-sign constraint, no
// in-flight aerodynamic estimate (aero_estimate_gain 0), no
// elastic retry (reference_elastic_weight 0) and no widening retries of the
// reference (reference_infeasibility_retries false), no re-plan after a failed
// tracking solve (recovery_iterations 0), offline linearization about the
// reference (linearize_about_plan false); method becomes kSeed. The
// optimizer's settings (`reference`) are not touched: `optimizer.method`
// selects them.
//
// What the printed method cannot run without, and keeps in seed mode: values
// for the bank-error bound and the state-error tolerance (printed as symbols
// only; Corridor's defaults), a penalized slack on the linearized path
// limits (the QCQP with hard limits is infeasible wherever a dispersion puts
// a limit out of reach), and a rule for a failed convex solve (the last good
// command is flown and a fallback recorded).
void ApplySeedMethod(ClosedLoopSettings& settings);

// Reads a `guidance:` block (mode, cycles, intervals_per_cycle, tracking
// weights, error tolerance, objective). Unknown keys throw InputError. The
// key `method: corridor | seed` selects the preset first (seed:
// ApplySeedMethod()), then `tracking_law: corridor | printed` the law and its
// weights (ApplyTrackingLaw()); every other key present then overrides them.
ClosedLoopSettings ParseClosedLoopSettings(const ConfigNode& node, const scp::ScpSettings& base);

// The typed settings of the `offline` and `online` laws: the block parsed by
// ParseClosedLoopSettings over the mission's optimizer settings.
struct ClosedLoopLawSettings final : LawSettings {
  ClosedLoopSettings loop;
};

class ClosedLoopGuidance final : public Guidance {
 public:
  // `reference` is the trajectory optimized at the entry interface with the
  // nominal models (offline: tracked as is; online: the first linearization).
  ClosedLoopGuidance(const mission::Mission& mission,
                     std::shared_ptr<const models::EntryModel> model, ClosedLoopSettings settings,
                     bool online, scp::NodeTrajectory reference);
  std::string Name() const override { return online_ ? "online" : "offline"; }
  // settings.cycles cycles to the reference's end.
  CycleSchedule Schedule(const TrialSetup& setup) const override;
  std::unique_ptr<TrialLaw> Start(const TrialSetup& setup) const override;
  const scp::NodeTrajectory& reference() const { return reference_; }

 private:
  ClosedLoopSettings settings_;
  bool online_;
  scp::NodeTrajectory reference_;
};

// Optimizes the nominal reference for a mission (the mission's optimizer
// settings, or `settings`), for both guidance modes. Throws std::runtime_error
// when the optimization does not produce a usable trajectory.
scp::NodeTrajectory OptimizeReference(const mission::Mission& mission,
                                      const models::EntryModel& model,
                                      const scp::ScpSettings& settings);

}  // namespace corridor::guidance
