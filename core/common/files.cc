#include "core/common/files.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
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

void CheckWritableOutputDirectory(const std::string& dir, const std::string& field) {
  std::error_code ec;
  const fs::path target(dir);
  if (fs::exists(target, ec)) {
    if (!fs::is_directory(target, ec)) {
      throw InputError("command line", 0, field,
                       fmt::format("expected a directory; '{}' is a file", dir));
    }
    if (::access(target.c_str(), W_OK | X_OK) != 0) {
      throw InputError("command line", 0, field,
                       fmt::format("the directory '{}' is not writable", dir));
    }
    return;
  }
  fs::path parent = target.parent_path();
  if (parent.empty()) parent = ".";
  if (!fs::is_directory(parent, ec)) {
    throw InputError(
        "command line", 0, field,
        fmt::format("expected a directory whose parent exists; '{}' does not", parent.string()));
  }
  if (::access(parent.c_str(), W_OK | X_OK) != 0) {
    throw InputError("command line", 0, field,
                     fmt::format("cannot create '{}': the directory '{}' is not writable", dir,
                                 parent.string()));
  }
}

namespace {

// The absolute, lexically normal form of `path` with every existing part
// resolved through symbolic links.
fs::path Resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  return p;
}

}  // namespace

void CheckOutputIsNotInput(const std::string& output, const std::string& field,
                           const std::vector<NamedInput>& inputs) {
  if (output.empty()) return;
  const fs::path out = Resolved(output);
  for (const NamedInput& input : inputs) {
    std::error_code ec;
    if (input.path.empty() || !fs::exists(input.path, ec)) continue;
    const bool same = Resolved(input.path) == out || fs::equivalent(output, input.path, ec);
    if (same) {
      throw InputError("command line", 0, field,
                       fmt::format("'{}' is {} ('{}') this command reads; choose another output "
                                   "path (nothing was written)",
                                   output, input.what, input.path));
    }
  }
}

void CheckInputFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError(path, 0, "", fmt::format("expected {}, found a directory", what));
  }
  if (!fs::exists(path, ec)) {
    throw InputError(path, 0, "", fmt::format("expected {}; the file does not exist", what));
  }
}

std::string ReadInputFile(const std::string& path, const std::string& what) {
  CheckInputFile(path, what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", fmt::format("cannot open {} for reading", what));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", fmt::format("cannot read {}", what));
  return text.str();
}

FileLock::FileLock(std::string path, const std::string& owner_hint) : path_(std::move(path)) {
  // A lock file removed by its previous holder between our open() and
  // flock() is a dead inode: retry on the file now at the path.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      throw InputError(
          "command line", 0, "--out",
          fmt::format("cannot create the lock file '{}': {}", path_, std::strerror(errno)));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd);
      if (error == EWOULDBLOCK) {
        throw InputError(path_, 0, "",
                         fmt::format("locked by another process: {} is in use; wait for it to "
                                     "finish (or stop it) and try again",
                                     owner_hint));
      }
      throw InputError(path_, 0, "", fmt::format("cannot lock the file: {}", std::strerror(error)));
    }
    struct stat held {};
    struct stat at_path {};
    if (::fstat(fd, &held) == 0 && ::stat(path_.c_str(), &at_path) == 0 &&
        held.st_dev == at_path.st_dev && held.st_ino == at_path.st_ino) {
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw InputError(path_, 0, "", "cannot lock the file (it keeps being replaced)");
}

FileLock::~FileLock() {
  if (fd_ < 0) return;
  // Removed while still held, so that no other process can lock the old
  // inode after we let go (the retry above handles the reverse order).
  ::unlink(path_.c_str());
  ::close(fd_);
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
