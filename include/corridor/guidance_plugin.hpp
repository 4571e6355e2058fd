// C++ helpers for writing a Corridor guidance plug-in (header only, on top of
// the C interface in corridor/guidance_plugin.h).
//
// Derive a law from corridor::plugin::Law, write a factory
//
//   std::unique_ptr<corridor::plugin::Law> MakeLaw(const std::string& settings_json,
//                                                  const corridor_host& host);
//
// and put CORRIDOR_GUIDANCE_PLUGIN(MakeLaw) in one source file: it defines
// the four exported C functions, and turns every exception thrown by the
// factory or by Law::Cycle into the interface's error code and message, so
// no C++ exception crosses the C interface.
#ifndef CORRIDOR_GUIDANCE_PLUGIN_HPP
#define CORRIDOR_GUIDANCE_PLUGIN_HPP

#include <algorithm>
#include <array>
#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include "corridor/guidance_plugin.h"

namespace corridor::plugin {

class Law {
 public:
  virtual ~Law() = default;
  // One guidance cycle; throws std::exception to report an error (the trial
  // is then recorded as a guidance failure with the exception's message).
  virtual void Cycle(const corridor_cycle_input& input, corridor_cycle_output& output) = 0;
};

// Copies `text` into a message buffer, truncated and NUL-terminated.
inline void WriteMessage(const char* text, char* message, size_t message_size) {
  if (!message || message_size == 0) return;
  const size_t n = std::min(std::strlen(text), message_size - 1);
  std::memcpy(message, text, n);
  message[n] = '\0';
}

// Runs `body` and returns 0, or, when it throws, writes the exception's
// message into the buffer and returns 1: the C interface's error convention.
template <typename Body>
int ReturnCodeOf(Body&& body, char* message, size_t message_size) noexcept {
  try {
    body();
    return 0;
  } catch (const std::exception& e) {
    WriteMessage(e.what(), message, message_size);
  } catch (...) {
    WriteMessage("an unknown exception", message, message_size);
  }
  return 1;
}

// The host services with exceptions instead of return codes.
class Host {
 public:
  explicit Host(const corridor_host& host) : host_(host) {}
  const corridor_mission_info& mission() const { return *host_.mission; }

  corridor_aero Aero(const corridor_state& state) const {
    corridor_aero out{};
    Check(host_.aero(host_.context, &state, &out, message_, sizeof message_));
    return out;
  }
  std::array<double, 6> Derivatives(const corridor_state& state, double bank_deg) const {
    std::array<double, 6> out{};
    Check(
        host_.derivatives(host_.context, &state, bank_deg, out.data(), message_, sizeof message_));
    return out;
  }
  corridor_state Propagate(const corridor_state& state, const double* time_s,
                           const double* bank_deg, int points, double end_time_s) const {
    corridor_state out{};
    Check(host_.propagate(host_.context, &state, time_s, bank_deg, points, end_time_s, &out,
                          message_, sizeof message_));
    return out;
  }

 private:
  void Check(int code) const {
    if (code != 0) throw std::runtime_error(std::string("host service: ") + message_);
  }
  corridor_host host_;
  mutable char message_[512] = {};
};

}  // namespace corridor::plugin

#define CORRIDOR_GUIDANCE_PLUGIN(FACTORY)                                                         \
  extern "C" CORRIDOR_PLUGIN_EXPORT int corridor_guidance_plugin_version(void) {                  \
    return CORRIDOR_GUIDANCE_PLUGIN_VERSION;                                                      \
  }                                                                                               \
  extern "C" CORRIDOR_PLUGIN_EXPORT int corridor_guidance_create(                                 \
      const char* settings_json, const corridor_host* host, void** law, char* message,            \
      size_t message_size) {                                                                      \
    return ::corridor::plugin::ReturnCodeOf(                                                      \
        [&] {                                                                                     \
          std::unique_ptr<::corridor::plugin::Law> made =                                         \
              FACTORY(std::string(settings_json ? settings_json : "{}"), *host);                  \
          *law = made.release();                                                                  \
        },                                                                                        \
        message, message_size);                                                                   \
  }                                                                                               \
  extern "C" CORRIDOR_PLUGIN_EXPORT int corridor_guidance_cycle(                                  \
      void* law, const corridor_cycle_input* input, corridor_cycle_output* output, char* message, \
      size_t message_size) {                                                                      \
    return ::corridor::plugin::ReturnCodeOf(                                                      \
        [&] { static_cast<::corridor::plugin::Law*>(law)->Cycle(*input, *output); }, message,     \
        message_size);                                                                            \
  }                                                                                               \
  extern "C" CORRIDOR_PLUGIN_EXPORT void corridor_guidance_destroy(void* law) {                   \
    delete static_cast<::corridor::plugin::Law*>(law);                                            \
  }

#endif  // CORRIDOR_GUIDANCE_PLUGIN_HPP
