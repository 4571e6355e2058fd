#pragma once
// Output files that are never left half-written.
//
// OutputFile checks the destination up front (its directory exists and is
// writable) so that bad paths fail before any work, hands out a temporary
// path beside the destination, and renames it into place on Commit(). If
// Commit() is never reached (an error, an exception), the temporary file is
// removed and the destination is untouched.

#include <string>
#include <vector>

#include "core/common/files.h"
#include "core/mission/mission.h"
#include "core/plant/trajectory.h"

namespace corridor::cli {

class OutputFile {
 public:
  // An empty `path` disables output. Throws InputError (naming the flag
  // `field`) when the directory does not exist or is not writable, the path
  // is a directory, or it names one of `inputs` (the files the command reads).
  explicit OutputFile(std::string path, const std::string& field = "--out",
                      const std::vector<NamedInput>& inputs = {});
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  bool enabled() const { return !path_.empty(); }
  const std::string& path() const { return path_; }
  const std::string& temporary_path() const { return temporary_; }
  // Atomically moves the temporary file to the destination. Throws
  // std::runtime_error naming the file when it cannot (the temporary file is
  // then removed by the destructor).
  void Commit();

 private:
  std::string path_;
  std::string temporary_;
  bool committed_ = false;
};

// Writes an HDF5 file holding `trajectory` as the contract's /trajectory group,
// with the mission text and guidance mode as root attributes.
void WriteFlightFile(const std::string& path, const mission::Mission& mission,
                     const std::string& guidance, const plant::Trajectory& trajectory);

}  // namespace corridor::cli
