// A guidance plug-in for the tests of core/guidance/plugin_law.cc, written
// with the C++ shim (corridor/guidance_plugin.hpp). Settings (JSON):
//   bank_deg        the constant bank it commands (default 40)
//   fail_at_cycle   from this cycle on, throw (the shim turns it into an error)
//   fail_above_speed_m_s  at cycle 0, return an error (through the C return
//                   code, not an exception) when the navigated speed is above
//   refuse          true: refuse to be created ("settings refused")
//   bad_command     true: return a command whose times decrease
//   probe_host      true: each cycle, call the host's aero, derivatives and
//                   propagate services and report the drag in the status
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "corridor/guidance_plugin.hpp"

namespace {

class TestLaw final : public corridor::plugin::Law {
 public:
  TestLaw(const nlohmann::json& s, const corridor_host& host)
      : host_(host),
        bank_deg_(s.value("bank_deg", 40.0)),
        fail_at_cycle_(s.value("fail_at_cycle", -1)),
        fail_above_speed_m_s_(s.value("fail_above_speed_m_s", 1e300)),
        bad_command_(s.value("bad_command", false)),
        probe_host_(s.value("probe_host", false)) {}

  void Cycle(const corridor_cycle_input& in, corridor_cycle_output& out) override {
    if (in.cycle == 0 && in.navigated.speed_m_s > fail_above_speed_m_s_) {
      throw std::runtime_error("entry speed above the test law's limit");
    }
    if (fail_at_cycle_ >= 0 && in.cycle >= fail_at_cycle_) {
      throw std::runtime_error("test law failing on purpose at cycle " + std::to_string(in.cycle));
    }
    out.points = 1;
    out.time_s[0] = in.time_s;
    out.bank_deg[0] = bank_deg_;
    if (bad_command_) {
      out.points = 2;
      out.time_s[1] = in.time_s - 1.0;
      out.bank_deg[1] = bank_deg_;
    }
    out.iterations = in.cycle;
    if (probe_host_) {
      const corridor_aero a = host_.Aero(in.navigated);
      host_.Derivatives(in.navigated, bank_deg_);
      host_.Propagate(in.navigated, out.time_s, out.bank_deg, 1, in.time_s + 1.0);
      std::snprintf(out.status, sizeof out.status, "drag %.3f", a.drag_m_s2);
    }
  }

 private:
  corridor::plugin::Host host_;
  double bank_deg_;
  int fail_at_cycle_;
  double fail_above_speed_m_s_;
  bool bad_command_;
  bool probe_host_;
};

std::unique_ptr<corridor::plugin::Law> MakeTestLaw(const std::string& settings_json,
                                                   const corridor_host& host) {
  const nlohmann::json s = nlohmann::json::parse(settings_json);
  if (s.value("refuse", false)) throw std::invalid_argument("settings refused");
  return std::make_unique<TestLaw>(s, host);
}

}  // namespace

CORRIDOR_GUIDANCE_PLUGIN(MakeTestLaw)
