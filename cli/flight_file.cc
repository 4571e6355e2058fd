#include <fmt/format.h>

#include <chrono>
#include <ctime>

#include "cli/output.h"
#include "core/h5/h5.h"
#include "core/io/trajectory_io.h"
#include "corridor/version.h"

namespace corridor::cli {

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

void WriteFlightFile(const std::string& path, const mission::Mission& mission,
                     const std::string& guidance, const plant::Trajectory& trajectory) {
  h5::File file = h5::File::Create(path);
  file.SetAttribute("corridor_version", kVersion);
  file.SetAttribute("created_utc", UtcNow());
  file.SetAttribute("guidance", guidance);
  file.SetAttribute("mission_yaml", mission.text);
  io::WriteTrajectory(file, "/trajectory", trajectory);
  file.Flush();
}

}  // namespace corridor::cli
