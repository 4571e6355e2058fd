#pragma once
// Small file-system and time helpers shared by every command that writes.

#include <string>
#include <utility>
#include <vector>

namespace corridor {

// Checks that `path` can be created: its directory exists and is writable and
// `path` itself is not a directory. Throws InputError(source "command line",
// field `field`) otherwise, before any work is done.
void CheckWritableOutputPath(const std::string& path, const std::string& field);

// Checks that `dir` can hold output files: either it is an existing, writable
// directory, or it does not exist and its parent is an existing, writable
// directory (so that it can be created). Throws InputError(source "command
// line", field `field`) otherwise.
void CheckWritableOutputDirectory(const std::string& dir, const std::string& field);

// An input of a command, for CheckOutputIsNotInput: its path and what it is
// ("the campaign file", "the store").
struct NamedInput {
  std::string path;
  std::string what;
};

// Throws InputError(source "command line", field `field`) when the output
// path `output` names the same file as one of `inputs` (the same path once
// resolved, or the same file through a link). Input paths that are empty or
// name no existing file (a named dispersion set, say) are skipped.
void CheckOutputIsNotInput(const std::string& output, const std::string& field,
                           const std::vector<NamedInput>& inputs);

// Throws InputError naming `path` (field empty) when it is a directory or
// does not exist, before a reader opens it. `what` describes the expected
// file ("a mission file").
void CheckInputFile(const std::string& path, const std::string& what);

// The whole text of the input file `path`: CheckInputFile, then read.
// Throws InputError naming `path` when it cannot be opened or read.
std::string ReadInputFile(const std::string& path, const std::string& what);

// An exclusive advisory lock (flock(2)) on the file `path`, held by this
// process from construction until destruction; the file is created when
// missing and removed when the lock is released. A second process (or a
// second FileLock in this process) asking for the same path while the lock
// is held gets InputError at once, naming the path and `owner_hint` (what
// holds it). The lock dies with the process (kill -9 included), so a stale
// lock file never blocks a later run.
class FileLock {
 public:
  FileLock(std::string path, const std::string& owner_hint);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// The current UTC time in ISO 8601 ("2026-12-12T05:40:00Z").
std::string UtcNow();

}  // namespace corridor
