// An example Corridor guidance plug-in: a numerical predictor-corrector in
// the FNPEG family (Lu, "Entry Guidance: A Unified Method", J. Guidance,
// Control, and Dynamics 37(3), 2014), written against the installed
// interface (corridor/guidance_plugin.hpp) and the host's nominal model.
//
// Longitudinal channel. The bank magnitude is linear in specific energy
// E = V^2/2 + g0 R0 (1 - R0/r) from the current cycle to the terminal one,
//   |sigma|(E) = sigma_0 + (sigma_f - sigma_0) (E_0 - E) / (E_0 - E_f),
// with sigma_f fixed (final_bank_deg) and E_f the energy at the target
// altitude and final_speed_m_s (or the mission's terminal energy). Each
// cycle corrects sigma_0 by secant iteration so that the predicted range at
// the terminal condition equals the range to the target. The terminal
// condition is the mission's: its terminal event (altitude, speed or energy)
// when it has one, else its fixed final time. The prediction integrates the
// host's 3-DOF equations of motion over the rotating planet (nominal
// vehicle and atmosphere) with fourth-order Runge-Kutta, bank reversals
// included, actuator dynamics neglected.
//
// Initial descent phase. Until the heat rate has fallen initial_phase_heat_drop
// below its running peak (the first heat pulse is past), the bank magnitude
// is initial_bank_deg (default 0: full lift up, the lowest first heat pulse).
//
// Lateral channel. The bank sign reverses when the heading error to the
// line of sight to the target leaves a corridor whose half-width is linear
// in speed, from corridor_entry_deg at the entry speed to corridor_final_deg
// at final_speed_m_s.
//
// The command of a cycle is the predicted bank history from the cycle's
// start to its end, sampled every command_step_s.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "corridor/guidance_plugin.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

struct Settings {
  double final_bank_deg = 40.0;
  double final_speed_m_s = 900.0;
  double initial_bank_deg = 0.0;
  double initial_phase_heat_drop = 0.02;
  double corridor_entry_deg = 12.0;
  double corridor_final_deg = 4.0;
  double step_s = 2.0;
  double command_step_s = 2.0;
  int max_iterations = 6;
  double tolerance_m = 500.0;
};

double Get(const nlohmann::json& j, const char* key, double value, double lo, double hi) {
  if (!j.contains(key)) return value;
  if (!j.at(key).is_number()) throw std::invalid_argument(std::string(key) + " must be a number");
  const double v = j.at(key).get<double>();
  if (!(v >= lo && v <= hi)) {
    throw std::invalid_argument(std::string(key) + " must lie in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  }
  return v;
}

Settings ParseSettings(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  static const char* known[] = {
      "final_bank_deg",     "final_speed_m_s",    "initial_bank_deg", "initial_phase_heat_drop",
      "corridor_entry_deg", "corridor_final_deg", "step_s",           "command_step_s",
      "max_iterations",     "tolerance_m"};
  for (const auto& item : j.items()) {
    if (std::none_of(std::begin(known), std::end(known),
                     [&](const char* k) { return item.key() == k; })) {
      throw std::invalid_argument("unknown setting '" + item.key() + "'");
    }
  }
  Settings s;
  s.final_bank_deg = Get(j, "final_bank_deg", s.final_bank_deg, 0.0, 90.0);
  s.final_speed_m_s = Get(j, "final_speed_m_s", s.final_speed_m_s, 1.0, 1e5);
  s.initial_bank_deg = Get(j, "initial_bank_deg", s.initial_bank_deg, 0.0, 90.0);
  s.initial_phase_heat_drop =
      Get(j, "initial_phase_heat_drop", s.initial_phase_heat_drop, 0.0, 1.0);
  s.corridor_entry_deg = Get(j, "corridor_entry_deg", s.corridor_entry_deg, 0.0, 90.0);
  s.corridor_final_deg = Get(j, "corridor_final_deg", s.corridor_final_deg, 0.0, 90.0);
  s.step_s = Get(j, "step_s", s.step_s, 0.01, 60.0);
  s.command_step_s = Get(j, "command_step_s", s.command_step_s, 0.1, 600.0);
  s.max_iterations = static_cast<int>(Get(j, "max_iterations", s.max_iterations, 1, 50));
  s.tolerance_m = Get(j, "tolerance_m", s.tolerance_m, 1.0, 1e7);
  return s;
}

double Wrap180(double deg) { return std::remainder(deg, 360.0); }

// Great-circle central angle (rad) and initial azimuth (deg, clockwise from
// north) from point 1 to point 2.
double CentralAngle(double lon1, double lat1, double lon2, double lat2) {
  const double p1 = lat1 * kDeg, p2 = lat2 * kDeg, dl = (lon2 - lon1) * kDeg;
  const double a = std::sin((p2 - p1) / 2), b = std::sin(dl / 2);
  return 2.0 * std::asin(std::min(1.0, std::sqrt(a * a + std::cos(p1) * std::cos(p2) * b * b)));
}
double Azimuth(double lon1, double lat1, double lon2, double lat2) {
  const double p1 = lat1 * kDeg, p2 = lat2 * kDeg, dl = (lon2 - lon1) * kDeg;
  return std::atan2(std::sin(dl) * std::cos(p2),
                    std::cos(p1) * std::sin(p2) - std::sin(p1) * std::cos(p2) * std::cos(dl)) /
         kDeg;
}

// The law's memory that the bank profile depends on besides the state.
struct Mode {
  double sign = 1.0;          // the bank sign in force
  bool descent_done = false;  // the initial descent phase is over
  double peak_heat_W_m2 = 0.0;
};

class Fnpeg final : public corridor::plugin::Law {
 public:
  Fnpeg(const Settings& s, const corridor_host& host) : s_(s), host_(host) {
    const corridor_mission_info& m = host_.mission();
    energy_f_ = Energy(m.target.altitude_m, s_.final_speed_m_s);
    if (m.terminal_quantity == CORRIDOR_TERMINAL_ENERGY) energy_f_ = m.terminal_level;
    speed_entry_ = m.entry.speed_m_s;
    sigma0_ = s_.final_bank_deg;
  }

  void Cycle(const corridor_cycle_input& in, corridor_cycle_output& out) override {
    const corridor_state& x = in.navigated;
    if (in.cycle == 0) {
      mode_.sign = 1.0;
      UpdateSign(x, in.target, mode_);
    }
    // The initial descent phase ends when the heat pulse is past.
    const double heat = host_.Aero(x).heat_rate_W_m2;
    ObserveHeat(heat, mode_);
    const double e0 = Energy(x.altitude_m, x.speed_m_s);
    const double range_to_target = CentralAngle(x.longitude_deg, x.latitude_deg,
                                                in.target.longitude_deg, in.target.latitude_deg);
    auto miss = [&](double sigma0) {
      const corridor_state end = Predict(x, in, sigma0, e0, nullptr);
      const double flown =
          CentralAngle(x.longitude_deg, x.latitude_deg, end.longitude_deg, end.latitude_deg);
      return (flown - range_to_target) * host_.mission().planet_radius_m;
    };
    // Secant iteration on sigma_0, from the last cycle's solution.
    const double hi = host_.mission().bank_max_deg;
    double a = std::clamp(sigma0_, 0.0, hi);
    double fa = miss(a);
    double b = std::clamp(a + (fa > 0 ? 2.0 : -2.0), 0.0, hi);
    if (b == a) b = a > hi / 2 ? a - 2.0 : a + 2.0;
    double fb = miss(b);
    int iterations = 2;
    while (std::abs(fb) > s_.tolerance_m && iterations < s_.max_iterations && fb != fa) {
      const double c = std::clamp(b - fb * (b - a) / (fb - fa), 0.0, hi);
      a = b;
      fa = fb;
      b = c;
      fb = miss(b);
      ++iterations;
      if (a == b) break;  // pinned at a bound
    }
    if (std::abs(fa) < std::abs(fb)) std::swap(fa, fb), std::swap(a, b);
    sigma0_ = b;
    out.iterations = iterations;
    const char* status = std::abs(fb) <= s_.tolerance_m ? "ok"
                         : (b == 0.0 || b == hi)        ? "saturated"
                                                        : "not_converged";
    std::snprintf(out.status, sizeof out.status, "%s", status);
    // The command: the predicted bank history over this cycle.
    Sampler sampler{&out, in.time_s, in.cycle + 1 == in.cycles ? 1e300 : in.end_time_s,
                    s_.command_step_s};
    Predict(x, in, sigma0_, e0, &sampler);
    if (out.points == 0) {
      out.points = 1;
      out.time_s[0] = in.time_s;
      out.bank_deg[0] = mode_.sign * Magnitude(sigma0_, e0, e0, mode_);
    }
    // The next cycle starts from the sign flown at this cycle's end (the
    // phase and the heat peak are re-observed from the navigated state).
    mode_.sign = sampler.last_sign != 0.0 ? sampler.last_sign : mode_.sign;
  }

 private:
  // Samples the predicted bank into a cycle's command.
  struct Sampler {
    corridor_cycle_output* out;
    double start_s;
    double end_s;
    double step_s;
    double next_s = 0.0;
    double last_sign = 0.0;
    void Offer(double t, double bank_deg, double sign) {
      if (t > end_s + 1e-9) return;
      if (out->points == 0) next_s = start_s;
      if (t + 1e-9 < next_s) return;
      if (out->points >= CORRIDOR_PLUGIN_MAX_COMMAND_POINTS) return;
      if (out->points > 0 && !(t > out->time_s[out->points - 1])) return;
      out->time_s[out->points] = t;
      out->bank_deg[out->points] = bank_deg;
      ++out->points;
      next_s = t + step_s;
      last_sign = sign;
    }
  };

  double Energy(double altitude_m, double speed_m_s) const {
    const corridor_mission_info& m = host_.mission();
    const double r0 = m.planet_radius_m;
    return 0.5 * speed_m_s * speed_m_s + m.gravity_m_s2 * r0 * (1.0 - r0 / (r0 + altitude_m));
  }

  void ObserveHeat(double heat, Mode& mode) const {
    mode.peak_heat_W_m2 = std::max(mode.peak_heat_W_m2, heat);
    if (!mode.descent_done && heat < (1.0 - s_.initial_phase_heat_drop) * mode.peak_heat_W_m2) {
      mode.descent_done = true;
    }
  }

  double Magnitude(double sigma0, double e0, double e, const Mode& mode) const {
    if (!mode.descent_done) return s_.initial_bank_deg;
    const double span = e0 - energy_f_;
    const double w = span > 0 ? std::clamp((e0 - e) / span, 0.0, 1.0) : 1.0;
    return std::clamp(sigma0 + (s_.final_bank_deg - sigma0) * w, 0.0, host_.mission().bank_max_deg);
  }

  void UpdateSign(const corridor_state& x, const corridor_target& target, Mode& mode) const {
    const double los =
        Azimuth(x.longitude_deg, x.latitude_deg, target.longitude_deg, target.latitude_deg);
    const double error = Wrap180(x.heading_deg - los);
    const double w = std::clamp(
        (x.speed_m_s - s_.final_speed_m_s) / std::max(1.0, speed_entry_ - s_.final_speed_m_s), 0.0,
        1.0);
    const double half_width =
        s_.corridor_final_deg + (s_.corridor_entry_deg - s_.corridor_final_deg) * w;
    if (error > half_width) mode.sign = -1.0;
    if (error < -half_width) mode.sign = 1.0;
  }

  // True when the prediction has reached the mission's terminal condition.
  bool Terminal(const corridor_state& x, double final_time_s) const {
    const corridor_mission_info& m = host_.mission();
    if (x.altitude_m <= 0.0) return true;
    switch (m.terminal_quantity) {
      case CORRIDOR_TERMINAL_ALTITUDE:
        return x.altitude_m <= m.terminal_level || x.time_s >= m.plant_end_time_s;
      case CORRIDOR_TERMINAL_SPEED:
        return x.speed_m_s <= m.terminal_level || x.time_s >= m.plant_end_time_s;
      case CORRIDOR_TERMINAL_ENERGY:
        return Energy(x.altitude_m, x.speed_m_s) <= m.terminal_level ||
               x.time_s >= m.plant_end_time_s;
      default:
        return x.time_s >= final_time_s - 1e-9;
    }
  }

  corridor_state Step(const corridor_state& x, double bank_deg, double h) const {
    auto add = [](const corridor_state& s, const std::array<double, 6>& d, double f) {
      corridor_state o = s;
      o.altitude_m += f * d[0];
      o.longitude_deg += f * d[1];
      o.latitude_deg += f * d[2];
      o.speed_m_s += f * d[3];
      o.flight_path_deg += f * d[4];
      o.heading_deg += f * d[5];
      o.time_s += f;
      return o;
    };
    const auto k1 = host_.Derivatives(x, bank_deg);
    const auto k2 = host_.Derivatives(add(x, k1, h / 2), bank_deg);
    const auto k3 = host_.Derivatives(add(x, k2, h / 2), bank_deg);
    const auto k4 = host_.Derivatives(add(x, k3, h), bank_deg);
    corridor_state o = x;
    const double w = h / 6.0;
    o.altitude_m += w * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    o.longitude_deg += w * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    o.latitude_deg += w * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
    o.speed_m_s += w * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
    o.flight_path_deg += w * (k1[4] + 2 * k2[4] + 2 * k3[4] + k4[4]);
    o.heading_deg += w * (k1[5] + 2 * k2[5] + 2 * k3[5] + k4[5]);
    o.time_s += h;
    o.bank_deg = bank_deg;
    return o;
  }

  // Flies the law in the nominal model from `x` to the terminal condition
  // and returns the final state; offers each step's bank to `sampler`.
  corridor_state Predict(const corridor_state& x0, const corridor_cycle_input& in, double sigma0,
                         double e0, Sampler* sampler) const {
    Mode mode = mode_;
    corridor_state x = x0;
    const double final_time_s = in.final_time_s;
    const double t_limit = std::max(final_time_s, host_.mission().plant_end_time_s) + 1.0;
    double e_start = e0;  // the profile starts where the descent phase ends
    for (int n = 0; n < 100000 && !Terminal(x, final_time_s) && x.time_s < t_limit; ++n) {
      UpdateSign(x, in.target, mode);
      const bool was_descending = !mode.descent_done;
      ObserveHeat(host_.Aero(x).heat_rate_W_m2, mode);
      const double e = Energy(x.altitude_m, x.speed_m_s);
      if (was_descending && mode.descent_done) e_start = e;
      const double bank = mode.sign * Magnitude(sigma0, e_start, e, mode);
      if (sampler) {
        sampler->Offer(x.time_s, bank, mode.sign);
        if (x.time_s > sampler->end_s) break;
      }
      double h = s_.step_s;
      if (host_.mission().terminal_quantity == CORRIDOR_TERMINAL_NONE)
        h = std::min(h, final_time_s - x.time_s);
      if (h <= 1e-9) break;
      x = Step(x, bank, h);
    }
    return x;
  }

  Settings s_;
  corridor::plugin::Host host_;
  double energy_f_ = 0.0;
  double speed_entry_ = 0.0;
  double sigma0_ = 0.0;  // the last cycle's solution
  Mode mode_;
};

std::unique_ptr<corridor::plugin::Law> MakeFnpeg(const std::string& settings_json,
                                                 const corridor_host& host) {
  return std::make_unique<Fnpeg>(ParseSettings(settings_json), host);
}

}  // namespace

CORRIDOR_GUIDANCE_PLUGIN(MakeFnpeg)
