#include "core/common/files.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <system_error>

#include "core/common/error.h"

namespace corridor {

namespace fs = std::filesystem;

void CheckWritableOutputPath(const std::string& path, const std::string& field) {
  const fs::path target(path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError("command line", 0, field,
                     fmt::format("the directory '{}' does not exist", dir.string()));
  }
  if (fs::is_directory(target, ec)) {
    throw InputError("command line", 0, field, fmt::format("'{}' is a directory", path));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError("command line", 0, field,
                     fmt::format("the directory '{}' is not writable", dir.string()));
  }
}

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

}  // namespace corridor
