#include "core/guidance/plugin_law.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <utility>
#include <vector>

#include "core/common/error.h"

namespace corridor::guidance {

struct PluginLibrary {
  void* handle = nullptr;
  corridor_guidance_create_fn create = nullptr;
  corridor_guidance_cycle_fn cycle = nullptr;
  corridor_guidance_destroy_fn destroy = nullptr;
  ~PluginLibrary() {
    if (handle) dlclose(handle);
  }
};

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr std::size_t kMessageSize = 1024;

// Copies `text` into a C message buffer, truncated and NUL-terminated.
void WriteMessage(const std::string& text, char* message, size_t message_size) {
  if (!message || message_size == 0) return;
  const std::size_t n = std::min(text.size(), message_size - 1);
  std::memcpy(message, text.data(), n);
  message[n] = '\0';
}

// The message a plug-in left in `buffer`, or a default when it left none.
std::string MessageOf(const char* buffer, int code) {
  const std::string text(buffer, strnlen(buffer, kMessageSize));
  return text.empty() ? fmt::format("error code {} (no message)", code) : text;
}

corridor_state ToC(const plant::FlightState& s) {
  return {s.time_s,    s.altitude_m,      s.longitude_deg, s.latitude_deg,
          s.speed_m_s, s.flight_path_deg, s.heading_deg,   s.bank_deg};
}
plant::FlightState FromC(const corridor_state& s) {
  return {s.time_s,    s.altitude_m,      s.longitude_deg, s.latitude_deg,
          s.speed_m_s, s.flight_path_deg, s.heading_deg,   s.bank_deg};
}
corridor_target ToC(const mission::Target& t) {
  return {t.altitude_m, t.longitude_deg, t.latitude_deg, t.flight_path_deg, t.heading_deg};
}

bool Finite(const corridor_state& s) {
  for (double v : {s.time_s, s.altitude_m, s.longitude_deg, s.latitude_deg, s.speed_m_s,
                   s.flight_path_deg, s.heading_deg, s.bank_deg}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// Checks a command the plug-in returned; throws LawFailure when unusable.
plant::BankCommand CommandOf(const double* time_s, const double* bank_deg, int points) {
  if (points < 1 || points > CORRIDOR_PLUGIN_MAX_COMMAND_POINTS) {
    throw LawFailure(
        fmt::format("the plug-in returned a bank command of {} points (expected 1 to {})", points,
                    CORRIDOR_PLUGIN_MAX_COMMAND_POINTS));
  }
  const auto n = static_cast<std::size_t>(points);
  std::vector<double> t(time_s, time_s + n), b(bank_deg, bank_deg + n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(b[i])) {
      throw LawFailure(
          fmt::format("the plug-in's bank command has a non-finite value at point {}", i));
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw LawFailure(
          fmt::format("the plug-in's bank command times do not increase at point {}", i));
    }
  }
  return plant::BankCommand(std::move(t), std::move(b));
}

std::string Quoted(const std::string& s) { return nlohmann::json(s).dump(); }

}  // namespace

std::string YamlToJson(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "null";
    case YAML::NodeType::Sequence: {
      std::string out = "[";
      for (std::size_t i = 0; i < node.size(); ++i) {
        if (i) out += ",";
        out += YamlToJson(node[i]);
      }
      return out + "]";
    }
    case YAML::NodeType::Map: {
      std::string out = "{";
      bool first = true;
      for (const auto& kv : node) {
        if (!first) out += ",";
        first = false;
        out += Quoted(kv.first.as<std::string>()) + ":" + YamlToJson(kv.second);
      }
      return out + "}";
    }
    case YAML::NodeType::Scalar: {
      const std::string text = node.Scalar();
      if (node.Tag() != "!") {  // not quoted: a number, boolean or null when it reads as one
        if (text == "true" || text == "false") return text;
        if (text == "null" || text == "~") return "null";
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v)) {
            return nlohmann::json(v).dump();
          }
        } catch (const std::exception&) {
        }
      }
      return Quoted(text);
    }
  }
  return "null";
}

corridor_mission_info MissionInfo(const mission::Mission& m) {
  corridor_mission_info info{};
  info.planet_radius_m = m.model.planet.radius_m;
  info.gravity_m_s2 = m.model.planet.gravity_m_s2;
  info.rotation_rate_rad_s = m.model.planet.rotation_rate_rad_s;
  info.entry = ToC(m.entry);
  info.target = ToC(m.target);
  info.flight_time_s = m.flight_time_s;
  info.plant_end_time_s = m.PlantEndTime_s();
  info.terminal_quantity = CORRIDOR_TERMINAL_NONE;
  if (m.terminal) {
    switch (m.terminal->condition.quantity) {
      case plant::TerminalQuantity::kNone:
        break;
      case plant::TerminalQuantity::kAltitude:
        info.terminal_quantity = CORRIDOR_TERMINAL_ALTITUDE;
        break;
      case plant::TerminalQuantity::kSpeed:
        info.terminal_quantity = CORRIDOR_TERMINAL_SPEED;
        break;
      case plant::TerminalQuantity::kEnergy:
        info.terminal_quantity = CORRIDOR_TERMINAL_ENERGY;
        break;
    }
    info.terminal_level = m.terminal->condition.level;
  }
  info.heat_rate_max_W_m2 = m.limits.heat_rate_W_m2;
  info.dynamic_pressure_max_Pa = m.limits.dynamic_pressure_Pa;
  info.normal_load_max_g = m.limits.normal_load_g;
  info.bank_max_deg = m.limits.bank_max_deg;
  info.bank_rate_max_deg_s = m.limits.bank_rate_max_deg_s;
  return info;
}

// --- host services ---------------------------------------------------------

PluginHost::PluginHost(const mission::Mission& mission, const models::EntryModel& model,
                       const corridor_mission_info& info)
    : mission_(mission), model_(model) {
  host_.context = this;
  host_.mission = &info;
  host_.aero = &PluginHost::Aero;
  host_.derivatives = &PluginHost::Derivatives;
  host_.propagate = &PluginHost::Propagate;
}

int PluginHost::Aero(void* context, const corridor_state* state, corridor_aero* out, char* message,
                     size_t message_size) {
  try {
    if (!context || !state || !out) throw ApiError("aero: a null argument");
    if (!Finite(*state)) throw ApiError("aero: a non-finite state");
    const auto& self = *static_cast<const PluginHost*>(context);
    const models::Scaling& s = self.model_.scaling();
    const models::Vector7 x = FromC(*state).ToScaled(s);
    const models::AeroAccelerations a = self.model_.Aero(x[models::kR], x[models::kV]);
    const models::PathValues p = self.model_.Path(x);
    out->density_kg_m3 = self.model_.config().atmosphere->Density(state->altitude_m);
    out->lift_m_s2 = a.lift_g * s.acceleration_m_s2();
    out->drag_m_s2 = a.drag_g * s.acceleration_m_s2();
    out->heat_rate_W_m2 = p.heat_rate_W_m2;
    out->dynamic_pressure_Pa = p.dynamic_pressure_Pa;
    out->normal_load_g = p.normal_load_g;
    return 0;
  } catch (const std::exception& e) {
    WriteMessage(e.what(), message, message_size);
    return 1;
  }
}

int PluginHost::Derivatives(void* context, const corridor_state* state, double bank_deg,
                            double out[6], char* message, size_t message_size) {
  try {
    if (!context || !state || !out) throw ApiError("derivatives: a null argument");
    if (!Finite(*state) || !std::isfinite(bank_deg))
      throw ApiError("derivatives: a non-finite state or bank angle");
    const auto& self = *static_cast<const PluginHost*>(context);
    const models::Scaling& s = self.model_.scaling();
    const models::Vector7 x7 = FromC(*state).ToScaled(s);
    const models::Vector6 d = self.model_.PlantDerivatives(x7.head<6>(), bank_deg * kDeg, {});
    const double per_s = 1.0 / s.time_s();  // d/d(dimensionless time) -> d/dt
    out[0] = d[models::kR] * s.length_m() * per_s;
    out[1] = d[models::kTheta] / kDeg * per_s;
    out[2] = d[models::kPhi] / kDeg * per_s;
    out[3] = d[models::kV] * s.speed_m_s() * per_s;
    out[4] = d[models::kGamma] / kDeg * per_s;
    out[5] = d[models::kPsi] / kDeg * per_s;
    return 0;
  } catch (const std::exception& e) {
    WriteMessage(e.what(), message, message_size);
    return 1;
  }
}

int PluginHost::Propagate(void* context, const corridor_state* state, const double* time_s,
                          const double* bank_deg, int points, double end_time_s,
                          corridor_state* final_state, char* message, size_t message_size) {
  try {
    if (!context || !state || !time_s || !bank_deg || !final_state)
      throw ApiError("propagate: a null argument");
    if (!Finite(*state) || !std::isfinite(end_time_s))
      throw ApiError("propagate: a non-finite state or end time");
    if (!(end_time_s >= state->time_s))
      throw ApiError("propagate: the end time precedes the state's time");
    const auto& self = *static_cast<const PluginHost*>(context);
    const plant::BankCommand command = CommandOf(time_s, bank_deg, points);
    const plant::FlightSummary f = plant::Fly(self.model_, {}, self.mission_.plant, FromC(*state),
                                              command, end_time_s, nullptr);
    if (!f.ok()) throw std::runtime_error("propagate: " + f.message);
    *final_state = ToC(f.final_state);
    return 0;
  } catch (const std::exception& e) {
    WriteMessage(e.what(), message, message_size);
    return 1;
  }
}

// --- the law ---------------------------------------------------------------

namespace {

// One trial's plug-in instance and its host.
class PluginTrial final : public TrialLaw {
 public:
  PluginTrial(std::shared_ptr<const PluginLibrary> library, const mission::Mission& mission,
              const models::EntryModel& model, const corridor_mission_info& info,
              const std::string& settings_json)
      : library_(std::move(library)), host_(mission, model, info) {
    char message[kMessageSize] = {};
    void* law = nullptr;
    const int code =
        library_->create(settings_json.c_str(), &host_.host(), &law, message, sizeof message);
    if (code != 0)
      throw LawFailure("the plug-in refused to create its law: " + MessageOf(message, code));
    if (!law) throw LawFailure("the plug-in's create returned no law");
    law_ = law;
  }
  ~PluginTrial() override { library_->destroy(law_); }
  PluginTrial(const PluginTrial&) = delete;
  PluginTrial& operator=(const PluginTrial&) = delete;

  CycleOutput Cycle(const CycleInput& in) override {
    corridor_cycle_input c{};
    c.cycle = in.cycle;
    c.cycles = in.cycles;
    c.time_s = in.time_s;
    c.end_time_s = in.end_time_s;
    c.final_time_s = in.final_time_s;
    c.navigated = ToC(in.navigated);
    c.target = ToC(in.target);
    auto output = std::make_unique<corridor_cycle_output>();
    std::memset(output.get(), 0, sizeof(corridor_cycle_output));
    char message[kMessageSize] = {};
    const auto start = std::chrono::steady_clock::now();
    const int code = library_->cycle(law_, &c, output.get(), message, sizeof message);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (code != 0) throw LawFailure("the plug-in returned an error: " + MessageOf(message, code));
    CycleOutput out;
    out.command = CommandOf(output->time_s, output->bank_deg, output->points);
    out.solver.AddSolve(seconds);
    CycleRecord rec;
    rec.cycle = in.cycle;
    rec.time_s = in.time_s;
    rec.tracking_solve_s = seconds;
    rec.tracking_iterations = output->iterations;
    output->status[CORRIDOR_PLUGIN_STATUS_SIZE - 1] = '\0';
    rec.tracking_status = output->status[0] ? output->status : "ok";
    rec.fallback = output->fallback != 0;
    if (rec.fallback) ++out.solver.failures;
    out.record = std::move(rec);
    return out;
  }

 private:
  std::shared_ptr<const PluginLibrary> library_;
  PluginHost host_;
  void* law_ = nullptr;
};

std::shared_ptr<const PluginLibrary> Load(const PluginSettings& s) {
  const std::string field = s.block_path + ".library";
  auto lib = std::make_shared<PluginLibrary>();
  dlerror();
  lib->handle = dlopen(s.library_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib->handle) {
    const char* why = dlerror();
    throw InputError(
        s.source, s.line, field,
        fmt::format("a loadable guidance plug-in library; '{}' could not be loaded: {}",
                    s.library_path, why ? why : "unknown error"));
  }
  auto symbol = [&](const char* name) {
    dlerror();
    void* p = dlsym(lib->handle, name);
    if (!p) {
      throw InputError(s.source, s.line, field,
                       fmt::format("a guidance plug-in exporting {} (include/corridor/"
                                   "guidance_plugin.h); '{}' does not",
                                   name, s.library_path));
    }
    return p;
  };
  // Converting a data pointer from dlsym to a function pointer is what POSIX
  // prescribes for dlsym's results.
  const auto version = reinterpret_cast<corridor_guidance_plugin_version_fn>(
      symbol("corridor_guidance_plugin_version"));
  lib->create = reinterpret_cast<corridor_guidance_create_fn>(symbol("corridor_guidance_create"));
  lib->cycle = reinterpret_cast<corridor_guidance_cycle_fn>(symbol("corridor_guidance_cycle"));
  lib->destroy =
      reinterpret_cast<corridor_guidance_destroy_fn>(symbol("corridor_guidance_destroy"));
  const int v = version();
  if (v != CORRIDOR_GUIDANCE_PLUGIN_VERSION) {
    throw InputError(s.source, s.line, field,
                     fmt::format("a guidance plug-in of interface version {}; '{}' implements "
                                 "version {} (rebuild it against this Corridor's "
                                 "corridor/guidance_plugin.h)",
                                 CORRIDOR_GUIDANCE_PLUGIN_VERSION, s.library_path, v));
  }
  return lib;
}

}  // namespace

PluginGuidance::PluginGuidance(const mission::Mission& mission,
                               std::shared_ptr<const models::EntryModel> model,
                               PluginSettings settings)
    : Guidance(mission, std::move(model)),
      settings_(std::move(settings)),
      library_(Load(settings_)),
      info_(MissionInfo(mission)) {
  // Try the settings once at the nominal entry: a refusal is an input error
  // before any trial flies.
  try {
    TrialSetup nominal;
    nominal.initial_state = mission.entry;
    Start(nominal);
  } catch (const LawFailure& e) {
    throw InputError(
        settings_.source, settings_.line, "guidance.settings",
        fmt::format("settings that the plug-in '{}' accepts: {}", settings_.library, e.what()));
  }
}

PluginGuidance::~PluginGuidance() = default;

CycleSchedule PluginGuidance::Schedule(const TrialSetup& /*setup*/) const {
  return {settings_.cycles, mission().flight_time_s};
}

std::unique_ptr<TrialLaw> PluginGuidance::Start(const TrialSetup& /*setup*/) const {
  return std::make_unique<PluginTrial>(library_, mission(), model(), info_,
                                       settings_.settings_json);
}

LawRegistration PluginLaw() {
  LawRegistration r;
  r.mode = "plugin";
  r.parse = [](const ConfigNode& block, const GuidanceContext& context) {
    block.ExpectOnly({"mode", "library", "cycles", "settings"});
    auto s = std::make_shared<PluginSettings>();
    s->source = block.source();
    s->block_path = block.path();
    s->library = block.GetString("library");
    s->line = block.Child("library").line();
    std::filesystem::path p(s->library);
    if (p.is_relative()) p = std::filesystem::path(context.base_dir) / p;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) {
      block.FailAt("library",
                   fmt::format("a guidance plug-in library, relative to the file naming it ('{}' "
                               "does not exist)",
                               p.string()));
    }
    s->library_path = std::filesystem::absolute(p, ec).lexically_normal().string();
    if (ec) s->library_path = p.string();
    s->cycles = static_cast<int>(block.GetIntIn("cycles", 1, 1000, s->cycles));
    if (block.Has("settings")) {
      const ConfigNode settings = block.Child("settings");
      if (!settings.IsMap()) settings.Fail("a mapping of the plug-in's own settings");
      s->settings_json = YamlToJson(settings.raw());
    }
    return std::shared_ptr<const LawSettings>(std::move(s));
  };
  r.make = [](const LawSettings& settings,
              const mission::Mission& mission) -> std::unique_ptr<Guidance> {
    return std::make_unique<PluginGuidance>(
        mission, std::make_shared<const models::EntryModel>(mission.model),
        SettingsAs<PluginSettings>(settings));
  };
  return r;
}

}  // namespace corridor::guidance
