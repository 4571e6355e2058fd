#pragma once
// Helpers shared by the core/h5 tests: a unique temporary directory per test,
// the h5::Error a call throws, and access to an independent reader (h5py under Debian's
// /usr/bin/python3).

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/h5/error.h"

namespace corridor::h5::testing {

// Creates a fresh directory under the system temporary directory and removes
// it with everything inside when destroyed.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() /
            ("corridor_h5_test_" + std::to_string(::getpid()) + "_" + std::to_string(now) + "_" +
             std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code error;
    std::filesystem::remove_all(path_, error);
  }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// True when /usr/bin/python3 exists and can import h5py.
inline bool HaveH5py() {
  static const bool have = std::filesystem::exists("/usr/bin/python3") &&
                           std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") == 0;
  return have;
}

// Writes `script` to a file in `dir` and runs it with /usr/bin/python3,
// passing `argument`; returns the exit status (0 on success). The script's
// output goes to the test log.
inline int RunPython(const TempDir& dir, const std::string& script, const std::string& argument) {
  const std::string script_path = dir.File("check.py");
  {
    std::ofstream out(script_path);
    out << script;
  }
  const std::string command = "/usr/bin/python3 '" + script_path + "' '" + argument + "'";
  return std::system(command.c_str());
}

// Runs `body` and returns the h5::Error it throws; fails the test when it
// throws nothing or something else.
template <class Body>
Error CatchError(Body body) {
  try {
    body();
  } catch (const Error& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected h5::Error, got: " << e.what();
    return Error("", "", "", "", "");
  }
  ADD_FAILURE() << "expected h5::Error, nothing thrown";
  return Error("", "", "", "", "");
}

}  // namespace corridor::h5::testing
