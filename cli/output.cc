#include "cli/output.h"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "core/common/error.h"

namespace corridor::cli {

namespace fs = std::filesystem;

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) return;
  const fs::path target(path_);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError("command line", 0, "--out",
                     fmt::format("the directory '{}' does not exist", dir.string()));
  }
  if (fs::is_directory(target, ec)) {
    throw InputError("command line", 0, "--out", fmt::format("'{}' is a directory", path_));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError("command line", 0, "--out",
                     fmt::format("the directory '{}' is not writable", dir.string()));
  }
  temporary_ = (dir / fmt::format(".{}.tmp-{}", target.filename().string(), ::getpid())).string();
}

OutputFile::~OutputFile() {
  if (!temporary_.empty() && !committed_) {
    std::error_code ec;
    fs::remove(temporary_, ec);
  }
}

void OutputFile::Commit() {
  if (!enabled()) return;
  std::error_code ec;
  fs::rename(temporary_, path_, ec);
  if (ec) {
    throw std::runtime_error(
        fmt::format("cannot move '{}' into place as '{}': {}", temporary_, path_, ec.message()));
  }
  committed_ = true;
}

}  // namespace corridor::cli
