#pragma once
// Reads the CSV reference tables under tests/dispersions/data/, written by
// scripts/dispersions/generate_reference.py. Lines starting with '#' are
// comments; every other line is comma-separated fields.

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace corridor::dispersions::testing {

inline std::vector<std::vector<std::string>> ReadReferenceCsv(const std::string& name) {
  const std::string path = std::string(CORRIDOR_SOURCE_DIR) + "/tests/dispersions/data/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open reference data " + path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

}  // namespace corridor::dispersions::testing
