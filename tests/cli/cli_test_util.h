#pragma once
// Shared helpers of the end-to-end tests of the `corridor` executable: run the
// built binary (CORRIDOR_BINARY) with stdout and stderr captured separately,
// scratch directories, text files and mission-file variants, and checks of the
// contract's JSON shapes (shared/design/architecture.md).

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace corridor::cli::test {

namespace fs = std::filesystem;

// The benchmark mission every command test starts from.
inline std::string MissionPath() {
  return std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml";
}

inline std::string SocpSuitePath(const std::string& name) {
  return std::string(CORRIDOR_SHARED_DIR) + "/socp-suite/" + name;
}

// A fresh directory under the system temporary directory, removed with its
// contents when destroyed.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (fs::temp_directory_path() / "corridor-cli-test-XXXXXX").string();
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) == nullptr) {
      throw std::runtime_error("mkdtemp failed for " + pattern);
    }
    path_ = buffer.data();
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const fs::path& path() const { return path_; }
  // The absolute path of `name` inside the directory.
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  // Names of every entry in the directory (hidden ones included), sorted.
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(path_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path path_;
};

// Quotes `s` for /bin/sh.
inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  q += "'";
  return q;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

struct RunResult {
  int exit_code = -1;  // the process's exit status; 128 + N when killed by signal N
  std::string out;     // everything written to stdout
  std::string err;     // everything written to stderr
  std::string command;
};

inline std::ostream& operator<<(std::ostream& os, const RunResult& r) {
  return os << "command: " << r.command << "\nexit code: " << r.exit_code << "\n--- stdout\n"
            << r.out << "\n--- stderr\n"
            << r.err;
}

// Runs the corridor executable with `args` (each passed as one argument) and
// stdin from /dev/null.
inline RunResult RunCorridor(const std::vector<std::string>& args) {
  std::string err_pattern = (fs::temp_directory_path() / "corridor-cli-stderr-XXXXXX").string();
  std::vector<char> err_name(err_pattern.begin(), err_pattern.end());
  err_name.push_back('\0');
  const int fd = ::mkstemp(err_name.data());
  if (fd < 0) throw std::runtime_error("mkstemp failed for " + err_pattern);
  ::close(fd);
  const std::string err_path = err_name.data();

  // Built by appending: GCC 12 reports a false -Wrestrict for some
  // `literal + std::string` chains.
  RunResult r;
  r.command.append(ShellQuote(CORRIDOR_BINARY));
  for (const std::string& a : args) r.command.append(" ").append(ShellQuote(a));
  std::string full = r.command;
  full.append(" 2>").append(ShellQuote(err_path)).append(" </dev/null");

  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed for " + full);
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  if (status == -1) {
    r.exit_code = -1;
  } else if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.exit_code = 128 + WTERMSIG(status);
  }
  r.err = ReadText(err_path);
  std::error_code ec;
  fs::remove(err_path, ec);
  return r;
}

// The text of `path` with the one line equal to `line` replaced by
// `replacement` (which may hold several lines, or be empty to drop it). Throws
// when `line` is not exactly one line of the file, so that a test never
// silently checks an unmodified mission.
inline std::string ReplaceLine(const std::string& text, const std::string& line,
                               const std::string& replacement) {
  std::istringstream in(text);
  std::string out;
  std::string current;
  int matches = 0;
  while (std::getline(in, current)) {
    if (current == line) {
      ++matches;
      if (!replacement.empty()) out += replacement + "\n";
    } else {
      out += current + "\n";
    }
  }
  if (matches != 1) {
    throw std::runtime_error("expected the line '" + line + "' exactly once, found it " +
                             std::to_string(matches) + " times");
  }
  return out;
}

// Parses `out` as exactly one JSON object (nlohmann::json::parse rejects
// anything but whitespace after the value). Adds a failure and returns null
// when it is not.
inline nlohmann::json ParseOneObject(const std::string& out) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "stdout is not one JSON value: " << e.what() << "\n" << out;
    return nullptr;
  }
  if (!j.is_object()) {
    ADD_FAILURE() << "stdout holds a JSON " << j.type_name() << ", not an object";
    return nullptr;
  }
  return j;
}

// Checks that `j` holds a finite number at each JSON pointer in `pointers`.
inline void ExpectFiniteNumbers(const nlohmann::json& j,
                                std::initializer_list<const char*> pointers) {
  for (const char* p : pointers) {
    const nlohmann::json::json_pointer ptr(p);
    if (!j.contains(ptr)) {
      ADD_FAILURE() << "missing key " << p;
      continue;
    }
    const nlohmann::json& v = j.at(ptr);
    if (!v.is_number()) {
      ADD_FAILURE() << p << " is a " << v.type_name() << ", not a number";
      continue;
    }
    EXPECT_TRUE(std::isfinite(v.get<double>())) << p << " = " << v.dump();
  }
}

// The final-state keys of the contract's flight summary.
inline const std::vector<std::string>& FinalStateKeys() {
  static const std::vector<std::string> keys = {"time_s",       "altitude_m", "longitude_deg",
                                                "latitude_deg", "speed_m_s",  "flight_path_deg",
                                                "heading_deg"};
  return keys;
}

// Checks every key of the contract's flight summary (architecture.md, "JSON
// summary of one flight") except the optimizer-only ones.
inline void ExpectFlightSummaryKeys(const nlohmann::json& j) {
  ASSERT_TRUE(j.is_object());
  ASSERT_TRUE(j.contains("status"));
  EXPECT_TRUE(j["status"].is_string());
  ExpectFiniteNumbers(
      j, {"/final/time_s", "/final/altitude_m", "/final/longitude_deg", "/final/latitude_deg",
          "/final/speed_m_s", "/final/flight_path_deg", "/final/heading_deg",
          "/peaks/heat_rate_W_m2", "/peaks/dynamic_pressure_Pa", "/peaks/normal_load_g",
          "/heat_load_J_m2", "/miss_distance_m", "/timing/total_s", "/timing/solver_s"});
}

// Great-circle distance on a sphere (haversine), computed independently of
// the code under test.
inline double GreatCircle_m(double radius_m, double lon1_deg, double lat1_deg, double lon2_deg,
                            double lat2_deg) {
  const double to_rad = std::acos(-1.0) / 180.0;
  const double p1 = lat1_deg * to_rad;
  const double p2 = lat2_deg * to_rad;
  const double dp = p2 - p1;
  const double dl = (lon2_deg - lon1_deg) * to_rad;
  const double a = std::sin(dp / 2) * std::sin(dp / 2) +
                   std::cos(p1) * std::cos(p2) * std::sin(dl / 2) * std::sin(dl / 2);
  return 2.0 * radius_m * std::asin(std::sqrt(a));
}

// Expects a bad-input failure: exit code 2, nothing on stdout, and every
// string of `mentions` on stderr.
// Writes into `dir` a coarse copy of the shipped mission (m.yaml, 20 s
// output steps) and the campaign `name`: `trials` open-loop trials at the
// constant bank `bank_deg`, density drawn uniform within +-5 % (seed 7), no
// trajectories retained; flies it into `store` and returns the run.
inline RunResult RunOpenLoopCampaign(const ScratchDir& dir, const std::string& name,
                                     const std::string& bank_deg, int trials,
                                     const std::string& store) {
  WriteText(dir.File("m.yaml"),
            ReplaceLine(ReadText(MissionPath()), "  output_step_s: 1.0", "  output_step_s: 20.0"));
  std::string text = "mission: m.yaml\nguidance: {mode: open-loop, bank_deg: ";
  text.append(bank_deg).append("}\ntrials: ").append(std::to_string(trials));
  text.append(
      "\nseed: 7\ndispersions:\n  sampling: pseudo_random\n"
      "  density: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
      "retention: none\n");
  WriteText(dir.File(name), text);
  return RunCorridor({"run", dir.File(name), "--out", store, "--quiet"});
}

inline void ExpectBadInput(const RunResult& r, std::initializer_list<std::string> mentions) {
  EXPECT_EQ(r.exit_code, 2) << r;
  EXPECT_EQ(r.out, "") << r;
  EXPECT_FALSE(r.err.empty()) << r;
  for (const std::string& m : mentions) {
    EXPECT_NE(r.err.find(m), std::string::npos) << "stderr should mention '" << m << "'\n" << r;
  }
}

}  // namespace corridor::cli::test
