#include <fmt/format.h>

#include "cli/output.h"
#include "core/common/files.h"
#include "core/h5/h5.h"
#include "core/io/mission_files.h"
#include "core/io/trajectory_io.h"
#include "corridor/version.h"

namespace corridor::cli {

void WriteFlightFile(const std::string& path, const mission::Mission& mission,
                     const std::string& guidance, const plant::Trajectory& trajectory) {
  h5::File file = h5::File::Create(path);
  file.SetAttribute("corridor_version", kVersion);
  file.SetAttribute("created_utc", UtcNow());
  file.SetAttribute("guidance", guidance);
  file.SetAttribute("mission_yaml", mission.text);
  io::WriteMissionFiles(file, mission.data_files);
  io::WriteTrajectory(file, "/trajectory", trajectory);
  file.Flush();
}

}  // namespace corridor::cli
