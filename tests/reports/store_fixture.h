#pragma once
// Writes synthetic campaign stores for the report tests, in the schema of
// docs/store-schema.md, from the tables scripts/reports/make_fixture.py
// committed under tests/reports/data. The stores are written with Corridor's
// own HDF5 layer (core/h5); the numbers the tests expect were computed by the
// script from the same tables.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/h5/h5.h"

namespace corridor::reports::testing {

// One table of tests/reports/data/fixture_*.csv: the header names each
// column "path:type"; cells are numbers ("nan" allowed) or, for string
// columns, text without commas.
struct FixtureTable {
  std::vector<std::string> names;
  std::vector<std::string> types;
  std::vector<std::vector<std::string>> cells;  // cells[column][row]

  explicit FixtureTable(const std::string& file) {
    const std::string path = std::string(CORRIDOR_SOURCE_DIR) + "/tests/reports/data/" + file;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::string line;
    std::getline(in, line);
    for (const std::string& h : Split(line)) {
      const std::size_t colon = h.rfind(':');
      names.push_back(h.substr(0, colon));
      types.push_back(h.substr(colon + 1));
    }
    cells.resize(names.size());
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      std::vector<std::string> row = Split(line);
      if (row.size() != names.size()) throw std::runtime_error("bad row in " + path);
      for (std::size_t c = 0; c < row.size(); ++c) cells[c].push_back(row[c]);
    }
  }

  std::size_t rows() const { return cells.empty() ? 0 : cells[0].size(); }

  std::size_t column(const std::string& name) const {
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (names[c] == name) return c;
    }
    throw std::runtime_error("no fixture column " + name);
  }

  std::vector<double> numbers(const std::string& name) const {
    std::vector<double> out;
    for (const std::string& s : cells[column(name)]) out.push_back(std::strtod(s.c_str(), nullptr));
    return out;
  }

  static std::vector<std::string> Split(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) out.push_back(cell);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
  }
};

// The unit Corridor's naming convention implies for a column name.
inline std::string UnitsFor(const std::string& name) {
  auto ends = [&](const std::string& suffix) {
    return name.size() >= suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends("_W_m2")) return "W/m^2";
  if (ends("_J_m2")) return "J/m^2";
  if (ends("_Pa")) return "Pa";
  if (ends("_g")) return "g";
  if (ends("_m_s")) return "m/s";
  if (ends("_deg")) return "deg";
  if (ends("_m")) return "m";
  if (ends("_s")) return "s";
  return "1";
}

// Writes one column of a table into group at path `name`.
inline void WriteColumn(h5::Location& where, const std::string& name, const std::string& type,
                        const std::vector<std::string>& cells) {
  if (type == "string") {
    where.WriteDataset<std::string>(name, cells);
    return;
  }
  h5::Dataset d = [&]() {
    if (type == "int64") {
      std::vector<std::int64_t> v;
      for (const std::string& s : cells) v.push_back(std::stoll(s));
      return where.WriteDataset<std::int64_t>(name, v);
    }
    if (type == "int32") {
      std::vector<std::int32_t> v;
      for (const std::string& s : cells) v.push_back(static_cast<std::int32_t>(std::stol(s)));
      return where.WriteDataset<std::int32_t>(name, v);
    }
    if (type == "uint8") {
      std::vector<std::uint8_t> v;
      for (const std::string& s : cells) v.push_back(static_cast<std::uint8_t>(std::stoi(s)));
      return where.WriteDataset<std::uint8_t>(name, v);
    }
    std::vector<double> v;
    for (const std::string& s : cells) v.push_back(std::strtod(s.c_str(), nullptr));
    return where.WriteDataset<double>(name, v);
  }();
  if (type == "double") d.SetUnits(UnitsFor(name));
}

struct FixtureOptions {
  std::string trials = "fixture_trials.csv";
  bool cycles = true;
  bool trajectories = true;
  // /trials columns (or inputs/<name>) and root attributes to leave out.
  std::set<std::string> drop_columns;
  std::set<std::string> drop_attributes;
  // Write this /trials column one row short.
  std::string short_column;
};

// The root attributes the store reader requires, with placeholder text and
// seed 1, for the tests that build a small store by hand.
inline void WriteMinimalStoreAttributes(h5::File& file, std::int64_t trials_planned) {
  for (const char* a : {"corridor_version", "created_utc", "config_yaml"}) {
    file.SetAttribute(a, "x");
  }
  file.SetAttribute("seed", std::int64_t{1});
  file.SetAttribute("trials_planned", trials_planned);
}

// Writes a fixture store at path (replacing any file there).
inline void WriteFixtureStore(const std::string& path, const FixtureOptions& options = {}) {
  h5::File file = h5::File::Create(path);
  {
    std::ifstream in(std::string(CORRIDOR_SOURCE_DIR) +
                     "/tests/reports/data/fixture_attributes.csv");
    std::string line;
    while (std::getline(in, line)) {
      const std::vector<std::string> a = FixtureTable::Split(line);
      if (a.size() != 3 || options.drop_attributes.count(a[0])) continue;
      if (a[1] == "string") file.SetAttribute(a[0], std::string_view(a[2]));
      if (a[1] == "int64") file.SetAttribute(a[0], static_cast<std::int64_t>(std::stoll(a[2])));
      if (a[1] == "uint8") file.SetAttribute(a[0], static_cast<std::uint8_t>(std::stoi(a[2])));
      if (a[1] == "double") file.SetAttribute(a[0], std::strtod(a[2].c_str(), nullptr));
    }
  }
  const FixtureTable trials(options.trials);
  h5::Group group = file.CreateGroup("/trials");
  for (std::size_t c = 0; c < trials.names.size(); ++c) {
    const std::string& name = trials.names[c];
    if (options.drop_columns.count(name)) continue;
    std::vector<std::string> cells = trials.cells[c];
    if (name == options.short_column) cells.pop_back();
    WriteColumn(group, name, trials.types[c], cells);
  }
  if (options.cycles) {
    const FixtureTable cycles("fixture_cycles.csv");
    h5::Group g = file.CreateGroup("/cycles");
    for (std::size_t c = 0; c < cycles.names.size(); ++c) {
      WriteColumn(g, cycles.names[c], cycles.types[c], cycles.cells[c]);
    }
  }
  if (options.trajectories) {
    const FixtureTable t("fixture_trajectories.csv");
    const std::vector<double> index = t.numbers("trial_index");
    std::map<long long, std::vector<std::size_t>> rows;
    for (std::size_t i = 0; i < index.size(); ++i)
      rows[static_cast<long long>(index[i])].push_back(i);
    for (const auto& [trial, which] : rows) {
      char name[32];
      std::snprintf(name, sizeof name, "/trajectories/%06lld", trial);
      h5::Group g = file.CreateGroup(name);
      for (std::size_t c = 0; c < t.names.size(); ++c) {
        if (t.names[c] == "trial_index") continue;
        std::vector<double> v;
        for (const std::size_t i : which) v.push_back(std::strtod(t.cells[c][i].c_str(), nullptr));
        g.WriteDataset<double>(t.names[c], v).SetUnits(UnitsFor(t.names[c]));
      }
    }
  }
  file.Close();
}

// A fresh temporary directory for one test, removed at destruction.
class ScratchDir {
 public:
  ScratchDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "corridor-rep-XXXXXX").string();
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = buffer.data();
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Runs a shell command; returns its exit status and stdout.
struct CommandResult {
  int exit_code = -1;
  std::string out;
};

inline CommandResult RunCommand(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Single-quotes a word for the shell.
inline std::string Quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace corridor::reports::testing
