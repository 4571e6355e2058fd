#include "cli/output.h"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "core/common/error.h"
#include "core/common/files.h"

namespace corridor::cli {

namespace fs = std::filesystem;

OutputFile::OutputFile(std::string path, const std::string& field,
                       const std::vector<NamedInput>& inputs)
    : path_(std::move(path)) {
  if (path_.empty()) return;
  CheckWritableOutputPath(path_, field);
  CheckOutputIsNotInput(path_, field, inputs);
  const fs::path target(path_);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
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
