#include "core/io/mission_files.h"

namespace corridor::io {

void WriteMissionFiles(h5::File& file, const std::map<std::string, std::string>& files) {
  h5::Group group = file.CreateGroup("mission_files");
  for (const auto& [name, text] : files) group.SetAttribute(name, text);
}

std::map<std::string, std::string> ReadMissionFiles(const h5::File& file) {
  std::map<std::string, std::string> files;
  if (!file.IsGroup("mission_files")) return files;
  const h5::Group group = file.OpenGroup("mission_files");
  for (const std::string& name : group.AttributeNames()) {
    files[name] = group.GetAttribute<std::string>(name);
  }
  return files;
}

}  // namespace corridor::io
