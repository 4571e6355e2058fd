#pragma once
// Plug-in guidance: a user's law in a shared library behind the C interface
// of include/corridor/guidance_plugin.h, loaded with dlopen.
//
//   guidance:
//     mode: plugin
//     library: path/to/libfoo.so   # relative to the file that names it
//     cycles: 20                   # guidance cycles over [t0, flight_time_s]
//     settings: {...}              # passed to the plug-in as JSON
//
// The library is loaded, its interface version checked and its settings
// tried (one instance created and destroyed at the nominal entry) when the
// law is built, before any trial flies: a missing library, a missing symbol,
// a wrong interface version or refused settings are InputErrors naming the
// file and the field. An error returned by the plug-in during a trial ends
// that trial as a guidance failure with the plug-in's message.

#include <memory>
#include <string>

#include "core/guidance/guidance.h"
#include "core/guidance/registry.h"
#include "corridor/guidance_plugin.h"

namespace corridor::guidance {

struct PluginSettings final : LawSettings {
  std::string library;       // as written in the file
  std::string library_path;  // resolved against the file's directory
  int cycles = 20;           // guidance cycles; its range is checked where the block is read
  std::string settings_json = "{}";
  // Where the block is, for errors: the file, the line of `library` and
  // the block's dotted path ("guidance").
  std::string source;
  int line = 0;
  std::string block_path = "guidance";
};

// A loaded plug-in library (dlclose'd when the last user lets go).
struct PluginLibrary;

class PluginGuidance final : public Guidance {
 public:
  // Loads the library and checks it; throws InputError as described above.
  PluginGuidance(const mission::Mission& mission, std::shared_ptr<const models::EntryModel> model,
                 PluginSettings settings);
  ~PluginGuidance() override;
  std::string Name() const override { return "plugin"; }
  // settings.cycles cycles over [t0, mission.flight_time_s]; the last one
  // flies on to the plant's end time.
  CycleSchedule Schedule(const TrialSetup& setup) const override;
  // Creates the plug-in's instance; a refusal throws LawFailure.
  std::unique_ptr<TrialLaw> Start(const TrialSetup& setup) const override;

 private:
  PluginSettings settings_;
  std::shared_ptr<const PluginLibrary> library_;
  corridor_mission_info info_{};
};

// The host services of include/corridor/guidance_plugin.h for one mission's
// nominal models (public for the tests). Thread-safe; never throws through
// the C interface (errors are return codes with messages).
class PluginHost {
 public:
  PluginHost(const mission::Mission& mission, const models::EntryModel& model,
             const corridor_mission_info& info);
  const corridor_host& host() const { return host_; }

 private:
  const mission::Mission& mission_;
  const models::EntryModel& model_;
  corridor_host host_{};
  static int Aero(void* context, const corridor_state* state, corridor_aero* out, char* message,
                  size_t message_size);
  static int Derivatives(void* context, const corridor_state* state, double bank_deg, double out[6],
                         char* message, size_t message_size);
  static int Propagate(void* context, const corridor_state* state, const double* time_s,
                       const double* bank_deg, int points, double end_time_s,
                       corridor_state* final_state, char* message, size_t message_size);
};

// The mission as the plug-in interface describes it.
corridor_mission_info MissionInfo(const mission::Mission& mission);

// A YAML node as JSON text (mappings, sequences, and scalars as numbers,
// booleans, null or strings). Public for the tests.
std::string YamlToJson(const YAML::Node& node);

}  // namespace corridor::guidance
