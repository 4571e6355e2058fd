#pragma once
// Helpers shared by the montecarlo tests: scratch directories, small
// campaigns on a coarse plant grid, and store comparison.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/h5/h5.h"
#include "montecarlo/record.h"
#include "montecarlo/runner.h"

namespace corridor::montecarlo::testing {

namespace fs = std::filesystem;

// A fresh directory under the system temporary directory, removed on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    path_ = fs::temp_directory_path() / fmt_name(name);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& file) const { return (path_ / file).string(); }
  const fs::path& path() const { return path_; }

 private:
  static std::string fmt_name(const std::string& name) {
    return "corridor-mc-" + name + "-" + std::to_string(::getpid());
  }
  fs::path path_;
};

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// The shipped RLV mission with a 20 s output grid (fast trials), written to `dir`.
inline std::string WriteCoarseMission(const ScratchDir& dir) {
  std::string text =
      ReadFile(std::string(CORRIDOR_SOURCE_DIR) + "/configs/missions/rlv-entry.yaml");
  const std::string from = "output_step_s: 1.0";
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), "output_step_s: 20.0");
  const std::string path = dir / "mission.yaml";
  WriteFile(path, text);
  return path;
}

// A campaign of Table 6.1 dispersions flown open loop at 40 deg bank.
inline std::string CampaignText(int trials, const std::string& retention = "{every: 4}",
                                const std::string& sampling = "pseudo_random", long long seed = 7) {
  std::ostringstream s;
  s << "mission: mission.yaml\n"
    << "guidance: {mode: open-loop, bank_deg: 40}\n"
    << "trials: " << trials << "\n"
    << "seed: " << seed << "\n"
    << "dispersions:\n"
    << "  sampling: " << sampling << "\n"
    << "  initial_altitude_m: {distribution: uniform, min: -200, max: 200}\n"
    << "  initial_speed_m_s: {distribution: uniform, min: -20, max: 20}\n"
    << "  initial_flight_path_deg: {distribution: uniform, min: -0.05, max: 0.05}\n"
    << "  density: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
    << "  cl: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
    << "  cd: {distribution: uniform, min: -5, max: 5, unit: percent}\n"
    << "retention: " << retention << "\n";
  return s.str();
}

// Run options writing to `out` on `threads` threads, without progress output.
inline RunOptions QuietRunOptions(const std::string& out, int threads) {
  RunOptions o;
  o.out_path = out;
  o.threads = threads;
  o.progress = false;
  return o;
}

inline std::string WriteCampaign(const ScratchDir& dir, const std::string& name,
                                 const std::string& text) {
  WriteCoarseMission(dir);
  const std::string path = dir / name;
  WriteFile(path, text);
  return path;
}

// Raw bytes of a dataset (strings joined with NUL separators), for bitwise
// comparison.
inline std::string DatasetBytes(const h5::Dataset& d) {
  std::string out;
  auto append = [&out](const auto& values) {
    out.append(reinterpret_cast<const char*>(values.data()),
               values.size() * sizeof(typename std::decay_t<decltype(values)>::value_type));
  };
  switch (d.Type()) {
    case h5::ElementType::kDouble:
      append(d.Read<double>());
      break;
    case h5::ElementType::kInt64:
      append(d.Read<std::int64_t>());
      break;
    case h5::ElementType::kInt32:
      append(d.Read<std::int32_t>());
      break;
    case h5::ElementType::kUInt8:
      append(d.Read<std::uint8_t>());
      break;
    case h5::ElementType::kString:
      for (const std::string& s : d.Read<std::string>()) out += s + '\0';
      break;
  }
  return out;
}

// Every dataset path below `group` (recursively), sorted.
inline void ListDatasets(const h5::Location& where, const std::string& prefix,
                         std::vector<std::string>& out) {
  for (const std::string& name : where.DatasetNames()) out.push_back(prefix + name);
  for (const std::string& name : where.GroupNames()) {
    ListDatasets(where.OpenGroup(name), prefix + name + "/", out);
  }
}

// Compares two stores: the same datasets, equal bytes in every non-timing
// one, and the same root attributes (created_utc apart).
inline void ExpectSameStore(const std::string& a_path, const std::string& b_path) {
  const h5::File a = h5::File::Open(a_path);
  const h5::File b = h5::File::Open(b_path);
  std::vector<std::string> da, db;
  ListDatasets(a, "/", da);
  ListDatasets(b, "/", db);
  ASSERT_EQ(da, db);
  for (const std::string& path : da) {
    const std::string leaf = path.substr(path.rfind('/') + 1);
    if (TrialRecord::IsTimingColumn(leaf)) continue;
    EXPECT_EQ(DatasetBytes(a.OpenDataset(path)), DatasetBytes(b.OpenDataset(path))) << path;
  }
  ASSERT_EQ(a.AttributeNames(), b.AttributeNames());
  for (const char* name : {"config_yaml", "mission_yaml", "guidance", "retention"}) {
    EXPECT_EQ(a.GetAttribute<std::string>(name), b.GetAttribute<std::string>(name)) << name;
  }
  for (const char* name : {"seed", "trials_planned", "trials_stored"}) {
    EXPECT_EQ(a.GetAttribute<std::int64_t>(name), b.GetAttribute<std::int64_t>(name)) << name;
  }
  EXPECT_EQ(a.GetAttribute<std::uint8_t>("complete"), b.GetAttribute<std::uint8_t>("complete"));
}

}  // namespace corridor::montecarlo::testing
