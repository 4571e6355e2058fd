#include "core/plant/plant.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.h"
#include "core/plant/settings_ranges.h"

namespace corridor::plant {

using models::kDegToRad;
using models::kRadToDeg;

namespace {

constexpr int kStates = 8;
constexpr int kSigmaIndex = 6;
constexpr int kHeatLoadIndex = 7;
constexpr double kHeatLoadUnit_J_m2 = 1e6;

enum Root : int {
  kRootFloor = 0,
  kRootTarget,
  kRootTerminal,
  kRootHeatPeak,
  kRootPressurePeak,
  kRootLoadPeak,
  kRoots
};

}  // namespace

const char* ToString(Termination t) {
  switch (t) {
    case Termination::kRunning:
      return "running";
    case Termination::kFinalTime:
      return "final_time";
    case Termination::kAltitudeFloor:
      return "altitude_floor";
    case Termination::kTargetAltitude:
      return "target_altitude";
    case Termination::kFailed:
      return "integrator_failure";
    case Termination::kTerminalAltitude:
      return "terminal_altitude";
    case Termination::kTerminalSpeed:
      return "terminal_speed";
    case Termination::kTerminalEnergy:
      return "terminal_energy";
  }
  return "unknown";
}

const char* ToString(TerminalQuantity q) {
  switch (q) {
    case TerminalQuantity::kNone:
      return "none";
    case TerminalQuantity::kAltitude:
      return "altitude";
    case TerminalQuantity::kSpeed:
      return "speed";
    case TerminalQuantity::kEnergy:
      return "energy";
  }
  return "unknown";
}

double SpecificEnergy_J_kg(const models::Scaling& scaling, const FlightState& state) {
  const double r = scaling.RadiusFromAltitude(state.altitude_m);
  const double v = scaling.SpeedToScaled(state.speed_m_s);
  return (0.5 * v * v + 1.0 - 1.0 / r) * (scaling.speed_m_s() * scaling.speed_m_s());
}

namespace {

constexpr PlantRealSetting kRealSettings[] = {
    {"relative_tolerance", &PlantOptions::relative_tolerance, 1e-14, 1e-3},
    {"absolute_tolerance", &PlantOptions::absolute_tolerance, 1e-14, 1e-3},
    {"max_step_s", &PlantOptions::max_step_s, 0.0, 1e6},
    {"output_step_s", &PlantOptions::output_step_s, 1e-4, 1e5},
    {"altitude_floor_m", &PlantOptions::altitude_floor_m, -1e9, 1e6},
    {"bank_rate_limit_deg_s", &PlantOptions::bank_rate_limit_deg_s, 1e-3, 1e3},
    {"actuator_time_constant_s", &PlantOptions::actuator_time_constant_s, 1e-3, 100.0},
};

constexpr PlantIntegerSetting kIntegerSettings[] = {
    {"max_steps", &PlantOptions::max_steps, 10, 100000000},
};

constexpr PlantOptionalSetting kOptionalSettings[] = {
    {"target_altitude_m", &PlantOptions::target_altitude_m, 0.0, 1e6},
};

}  // namespace

std::span<const PlantRealSetting> PlantRealSettings() { return kRealSettings; }
std::span<const PlantIntegerSetting> PlantIntegerSettings() { return kIntegerSettings; }
std::span<const PlantOptionalSetting> PlantOptionalSettings() { return kOptionalSettings; }

void PlantOptions::Validate() const {
  for (const PlantRealSetting& d : kRealSettings) CheckSetting("PlantOptions", *this, d);
  for (const PlantIntegerSetting& d : kIntegerSettings) CheckSetting("PlantOptions", *this, d);
  for (const PlantOptionalSetting& d : kOptionalSettings) CheckSetting("PlantOptions", *this, d);
  if (terminal.active() && !std::isfinite(terminal.level)) {
    throw ApiError("PlantOptions: terminal.level must be finite");
  }
}

// CVODE state owned by one Plant: context, vector, solver memory and the
// command being flown. Everything is allocated once in the constructor.
struct Plant::Impl {
  const models::EntryModel* model = nullptr;
  const models::EnvironmentDispersion* env = nullptr;
  const PlantOptions* options = nullptr;
  const BankCommand* command = nullptr;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;
  void* cvode = nullptr;
  double t = 0.0;  // dimensionless time of y
  bool initialized = false;
  std::string last_error;
  double time_scale_s = 1.0;
  double rate_limit = 0.0;        // rad per dimensionless time
  double tau = 1.0;               // dimensionless
  long steps_before_restart = 0;  // CVODE's counters restart with CVodeReInit
  long rhs_before_restart = 0;

  // Restarts CVODE at (t, y), keeping the step counters.
  void Restart() {
    long steps = 0, rhs = 0;
    CVodeGetNumSteps(cvode, &steps);
    CVodeGetNumRhsEvals(cvode, &rhs);
    steps_before_restart += steps;
    rhs_before_restart += rhs;
    CVodeReInit(cvode, t, y);
  }

  ~Impl() {
    if (cvode) CVodeFree(&cvode);
    if (nonlinear_solver) SUNNonlinSolFree(nonlinear_solver);
    if (linear_solver) SUNLinSolFree(linear_solver);
    if (matrix) SUNMatDestroy(matrix);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }

  // Actuator bank rate (rad per dimensionless time) at time t with bank sigma.
  double BankRate(double t_scaled, double sigma) const {
    const BankCommand::Value c = command->Evaluate(t_scaled * time_scale_s);
    const double cmd = c.bank_deg * kDegToRad;
    const double cmd_rate = c.rate_deg_s * kDegToRad * time_scale_s;
    return std::clamp(cmd_rate + (cmd - sigma) / tau, -rate_limit, rate_limit);
  }

  void Derivatives(double t_scaled, const double* x, double* dx) const {
    models::Vector6 s;
    for (int i = 0; i < 6; ++i) s[i] = x[i];
    const models::Vector6 f = model->PlantDerivatives(s, x[kSigmaIndex], *env);
    for (int i = 0; i < 6; ++i) dx[i] = f[i];
    dx[kSigmaIndex] = BankRate(t_scaled, x[kSigmaIndex]);
    models::Vector7 x7;
    for (int i = 0; i < 7; ++i) x7[i] = x[i];
    const models::PathValues p = model->Path(x7, *env);
    dx[kHeatLoadIndex] = p.heat_rate_W_m2 * time_scale_s / kHeatLoadUnit_J_m2;
  }

  // Root functions: altitude events and the time derivatives of the three
  // path quantities (a root crossed downward is a local maximum).
  void Roots(double t_scaled, const double* x, double* g) const {
    const models::Scaling& sc = model->scaling();
    const double altitude_m = sc.AltitudeFromRadius(x[models::kR]);
    g[kRootFloor] = altitude_m - options->altitude_floor_m;
    g[kRootTarget] = options->target_altitude_m ? altitude_m - *options->target_altitude_m : 1.0;
    switch (options->terminal.quantity) {
      case TerminalQuantity::kNone:
        g[kRootTerminal] = 1.0;
        break;
      case TerminalQuantity::kAltitude:
        g[kRootTerminal] = altitude_m - options->terminal.level;
        break;
      case TerminalQuantity::kSpeed:
        g[kRootTerminal] = sc.SpeedToSi(x[models::kV]) - options->terminal.level;
        break;
      case TerminalQuantity::kEnergy:
        g[kRootTerminal] = (0.5 * x[models::kV] * x[models::kV] + 1.0 - 1.0 / x[models::kR]) -
                           options->terminal.level / (sc.speed_m_s() * sc.speed_m_s());
        break;
    }
    double dx[kStates];
    Derivatives(t_scaled, x, dx);
    models::Vector7 x7;
    for (int i = 0; i < 7; ++i) x7[i] = x[i];
    const models::PathValues p = model->Path(x7, *env);
    // d/dt of each path value = gradient . x' (only r and V enter).
    g[kRootHeatPeak] = p.heat_rate_gradient[models::kR] * dx[models::kR] +
                       p.heat_rate_gradient[models::kV] * dx[models::kV];
    g[kRootPressurePeak] = p.dynamic_pressure_gradient[models::kR] * dx[models::kR] +
                           p.dynamic_pressure_gradient[models::kV] * dx[models::kV];
    g[kRootLoadPeak] = p.normal_load_gradient[models::kR] * dx[models::kR] +
                       p.normal_load_gradient[models::kV] * dx[models::kV];
  }
};

namespace {

int RhsCallback(double t, N_Vector y, N_Vector ydot, void* user_data) {
  const auto* impl = static_cast<const Plant::Impl*>(user_data);
  const double* x = N_VGetArrayPointer(y);
  for (int i = 0; i < kStates; ++i) {
    if (!std::isfinite(x[i])) return 1;  // recoverable: CVODE retries a smaller step
  }
  if (x[models::kR] <= 0.5 || x[models::kV] <= 1e-6) return -1;  // unrecoverable state
  impl->Derivatives(t, x, N_VGetArrayPointer(ydot));
  return 0;
}

int RootCallback(double t, N_Vector y, double* g, void* user_data) {
  const auto* impl = static_cast<const Plant::Impl*>(user_data);
  impl->Roots(t, N_VGetArrayPointer(y), g);
  return 0;
}

void ErrorCallback(int error_code, const char* module, const char* function, char* msg,
                   void* user_data) {
  auto* impl = static_cast<Plant::Impl*>(user_data);
  impl->last_error = fmt::format("{} in {} (code {}): {}", module ? module : "CVODE",
                                 function ? function : "?", error_code, msg ? msg : "");
}

void Check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(fmt::format("CVODE setup failed in {} (flag {})", what, flag));
}

}  // namespace

Plant::Plant(const models::EntryModel& model, const models::EnvironmentDispersion& environment,
             const PlantOptions& options)
    : model_(model), env_(environment), options_(options), impl_(std::make_unique<Impl>()) {
  options_.Validate();
  env_.Validate();
  Impl& m = *impl_;
  m.model = &model_;
  m.env = &env_;
  m.options = &options_;
  m.time_scale_s = model_.scaling().time_s();
  m.rate_limit = options_.bank_rate_limit_deg_s * kDegToRad * m.time_scale_s;
  m.tau =
      options_.actuator_time_constant_s * env_.actuator_time_constant_multiplier / m.time_scale_s;
  Check(SUNContext_Create(nullptr, &m.context), "SUNContext_Create");
  m.y = N_VNew_Serial(kStates, m.context);
  m.abstol = N_VNew_Serial(kStates, m.context);
  if (!m.y || !m.abstol) throw std::runtime_error("CVODE: cannot allocate vectors");
  N_VConst(0.0, m.y);
  N_VConst(options_.absolute_tolerance, m.abstol);
  // The heat load (MJ/m^2, up to ~1e3) gets a tolerance on its own scale.
  N_VGetArrayPointer(m.abstol)[kHeatLoadIndex] = options_.absolute_tolerance * 1e3;
  const int lmm = options_.method == IntegrationMethod::kBdf ? CV_BDF : CV_ADAMS;
  m.cvode = CVodeCreate(lmm, m.context);
  if (!m.cvode) throw std::runtime_error("CVODE: CVodeCreate failed");
  Check(CVodeInit(m.cvode, RhsCallback, 0.0, m.y), "CVodeInit");
  Check(CVodeSetUserData(m.cvode, &m), "CVodeSetUserData");
  Check(CVodeSetErrHandlerFn(m.cvode, ErrorCallback, &m), "CVodeSetErrHandlerFn");
  Check(CVodeSVtolerances(m.cvode, options_.relative_tolerance, m.abstol), "CVodeSVtolerances");
  Check(CVodeSetMaxNumSteps(m.cvode, options_.max_steps), "CVodeSetMaxNumSteps");
  if (options_.max_step_s > 0.0) {
    Check(CVodeSetMaxStep(m.cvode, options_.max_step_s / m.time_scale_s), "CVodeSetMaxStep");
  }
  if (options_.method == IntegrationMethod::kBdf) {
    m.matrix = SUNDenseMatrix(kStates, kStates, m.context);
    m.linear_solver = SUNLinSol_Dense(m.y, m.matrix, m.context);
    if (!m.matrix || !m.linear_solver)
      throw std::runtime_error("CVODE: dense solver allocation failed");
    Check(CVodeSetLinearSolver(m.cvode, m.linear_solver, m.matrix), "CVodeSetLinearSolver");
  } else {
    m.nonlinear_solver = SUNNonlinSol_FixedPoint(m.y, 0, m.context);
    if (!m.nonlinear_solver)
      throw std::runtime_error("CVODE: fixed-point solver allocation failed");
    Check(CVodeSetNonlinearSolver(m.cvode, m.nonlinear_solver), "CVodeSetNonlinearSolver");
  }
  Check(CVodeRootInit(m.cvode, kRoots, RootCallback), "CVodeRootInit");
  int directions[kRoots] = {-1, -1, -1, -1, -1, -1};
  Check(CVodeSetRootDirection(m.cvode, directions), "CVodeSetRootDirection");
}

Plant::~Plant() = default;

void Plant::Start(const FlightState& initial) {
  Impl& m = *impl_;
  const models::Vector7 x7 = initial.ToScaled(model_.scaling());
  double* y = N_VGetArrayPointer(m.y);
  for (int i = 0; i < 7; ++i) y[i] = x7[i];
  y[kHeatLoadIndex] = 0.0;
  m.t = model_.scaling().TimeToScaled(initial.time_s);
  Check(CVodeReInit(m.cvode, m.t, m.y), "CVodeReInit");
  m.steps_before_restart = 0;
  m.rhs_before_restart = 0;
  m.initialized = true;
  m.last_error.clear();
  trajectory_.Clear();
  termination_ = Termination::kRunning;
  message_.clear();
  const models::PathValues p = model_.Path(x7, env_);
  peak_heat_ = {p.heat_rate_W_m2, initial.time_s};
  peak_q_ = {p.dynamic_pressure_Pa, initial.time_s};
  peak_load_ = {p.normal_load_g, initial.time_s};
  // Sample the initial state (rate 0 until a command is flown).
  trajectory_.Append(initial, 0.0, p);
  next_output_time_s_ = initial.time_s + options_.output_step_s;
}

FlightState Plant::state() const {
  const double* y = N_VGetArrayPointer(impl_->y);
  models::Vector7 x7;
  for (int i = 0; i < 7; ++i) x7[i] = y[i];
  return FlightState::FromScaled(x7, model_.scaling().TimeToSi(impl_->t), model_.scaling());
}

double Plant::bank_rate_deg_s() const {
  if (!impl_->command) return 0.0;
  const double* y = N_VGetArrayPointer(impl_->y);
  return impl_->BankRate(impl_->t, y[kSigmaIndex]) * kRadToDeg / impl_->time_scale_s;
}

Termination Plant::Advance(double end_time_s, const BankCommand& command, bool is_final) {
  if (!impl_->initialized) throw ApiError("Plant::Advance called before Start");
  if (finished()) return termination_;
  Impl& m = *impl_;
  m.command = &command;
  const models::Scaling& sc = model_.scaling();
  const double end_scaled = sc.TimeToScaled(end_time_s);
  auto sample = [&](double t_scaled, const double* y) {
    models::Vector7 x7;
    for (int i = 0; i < 7; ++i) x7[i] = y[i];
    const FlightState s = FlightState::FromScaled(x7, sc.TimeToSi(t_scaled), sc);
    const double rate = m.BankRate(t_scaled, y[kSigmaIndex]) * kRadToDeg / m.time_scale_s;
    trajectory_.Append(s, rate, model_.Path(x7, env_));
  };
  auto record_peak = [&](Peak& peak, double value, double t_s) {
    if (value > peak.value) peak = {value, t_s};
  };
  auto update_peaks_at = [&](double t_scaled, const double* y) {
    models::Vector7 x7;
    for (int i = 0; i < 7; ++i) x7[i] = y[i];
    const models::PathValues p = model_.Path(x7, env_);
    const double t_s = sc.TimeToSi(t_scaled);
    record_peak(peak_heat_, p.heat_rate_W_m2, t_s);
    record_peak(peak_q_, p.dynamic_pressure_Pa, t_s);
    record_peak(peak_load_, p.normal_load_g, t_s);
  };

  while (m.t < end_scaled * (1.0 - 1e-15) && termination_ == Termination::kRunning) {
    // Integrate in segments between command breakpoints, restarting CVODE at
    // each so that its history never spans a kink in the command.
    const double t_now_s = sc.TimeToSi(m.t);
    const double breakpoint_s = command.NextBreakpointAfter(t_now_s + 1e-9);
    const double segment_end = std::min(end_scaled, sc.TimeToScaled(breakpoint_s));
    CVodeSetStopTime(m.cvode, segment_end);
    bool segment_done = false;
    while (!segment_done) {
      const double next_out = std::min(sc.TimeToScaled(next_output_time_s_), segment_end);
      double t_reached = m.t;
      const int flag = CVode(m.cvode, next_out, m.y, &t_reached, CV_NORMAL);
      m.t = t_reached;
      const double* y = N_VGetArrayPointer(m.y);
      if (flag < 0) {
        termination_ = Termination::kFailed;
        message_ =
            m.last_error.empty() ? fmt::format("CVODE failed with flag {}", flag) : m.last_error;
        message_ += fmt::format(" at t = {:.3f} s", sc.TimeToSi(m.t));
        sample(m.t, y);
        return termination_;
      }
      if (flag == CV_ROOT_RETURN) {
        int found[kRoots] = {0, 0, 0, 0, 0, 0};
        CVodeGetRootInfo(m.cvode, found);
        update_peaks_at(m.t, y);
        if (found[kRootFloor] != 0) {
          termination_ = Termination::kAltitudeFloor;
        } else if (found[kRootTarget] != 0) {
          termination_ = Termination::kTargetAltitude;
        } else if (found[kRootTerminal] != 0) {
          switch (options_.terminal.quantity) {
            case TerminalQuantity::kAltitude:
              termination_ = Termination::kTerminalAltitude;
              break;
            case TerminalQuantity::kSpeed:
              termination_ = Termination::kTerminalSpeed;
              break;
            case TerminalQuantity::kEnergy:
              termination_ = Termination::kTerminalEnergy;
              break;
            case TerminalQuantity::kNone:
              break;
          }
        }
        if (termination_ != Termination::kRunning) {
          sample(m.t, y);
          return termination_;
        }
        continue;
      }
      // Reached an output time or the segment end.
      if (std::abs(m.t - sc.TimeToScaled(next_output_time_s_)) <= 1e-12 * std::max(1.0, m.t)) {
        sample(m.t, y);
        update_peaks_at(m.t, y);
        next_output_time_s_ += options_.output_step_s;
      }
      if (m.t >= segment_end * (1.0 - 1e-15)) {
        segment_done = true;
        if (segment_end < end_scaled) m.Restart();
      }
    }
  }
  const double* y = N_VGetArrayPointer(m.y);
  update_peaks_at(m.t, y);
  if (is_final) {
    termination_ = Termination::kFinalTime;
    if (trajectory_.time_s.empty() || trajectory_.time_s.back() < sc.TimeToSi(m.t) - 1e-9) {
      sample(m.t, y);
    }
  } else {
    // Restart at the next Advance: the next command may differ.
    m.Restart();
  }
  return termination_;
}

FlightSummary Plant::Summary() const {
  FlightSummary s;
  s.termination = termination_;
  s.message = message_;
  s.final_state = state();
  s.heat_rate_W_m2 = peak_heat_;
  s.dynamic_pressure_Pa = peak_q_;
  s.normal_load_g = peak_load_;
  s.heat_load_J_m2 = N_VGetArrayPointer(impl_->y)[kHeatLoadIndex] * kHeatLoadUnit_J_m2;
  long steps = 0, rhs = 0;
  CVodeGetNumSteps(impl_->cvode, &steps);
  CVodeGetNumRhsEvals(impl_->cvode, &rhs);
  s.steps = steps + impl_->steps_before_restart;
  s.rhs_evaluations = rhs + impl_->rhs_before_restart;
  return s;
}

FlightSummary Fly(const models::EntryModel& model, const models::EnvironmentDispersion& environment,
                  const PlantOptions& options, const FlightState& initial,
                  const BankCommand& command, double final_time_s, Trajectory* trajectory) {
  Plant plant(model, environment, options);
  plant.Start(initial);
  plant.Advance(final_time_s, command, /*is_final=*/true);
  if (trajectory) *trajectory = plant.trajectory();
  return plant.Summary();
}

}  // namespace corridor::plant
