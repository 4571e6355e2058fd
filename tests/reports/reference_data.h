#pragma once
// Reader for the reference tables in tests/reports/data, written by
// scripts/reports/make_reference.py. Each non-comment line is
// "case,field,v1,v2,...": the reader groups the values by case and field.

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace corridor::reports::testing {

class ReferenceData {
 public:
  using Fields = std::map<std::string, std::vector<double>>;

  // Reads tests/reports/data/<name>; throws std::runtime_error if the file
  // cannot be read or a value does not parse.
  explicit ReferenceData(const std::string& name) {
    const std::string path = std::string(CORRIDOR_SOURCE_DIR) + "/tests/reports/data/" + name;
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read reference data " + path);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream cells(line);
      std::string case_name;
      std::string field;
      std::getline(cells, case_name, ',');
      std::getline(cells, field, ',');
      if (!cases_.count(case_name)) order_.push_back(case_name);
      std::vector<double>& values = cases_[case_name][field];
      std::string cell;
      while (std::getline(cells, cell, ',')) {
        char* end = nullptr;
        const double v = std::strtod(cell.c_str(), &end);
        if (end == cell.c_str() || *end != '\0') {
          throw std::runtime_error("bad number '" + cell + "' in " + path);
        }
        values.push_back(v);
      }
    }
  }

  // Case names in file order.
  const std::vector<std::string>& cases() const { return order_; }

  const std::vector<double>& values(const std::string& case_name, const std::string& field) const {
    return cases_.at(case_name).at(field);
  }

  double scalar(const std::string& case_name, const std::string& field) const {
    const std::vector<double>& v = values(case_name, field);
    if (v.size() != 1) throw std::runtime_error(case_name + "." + field + " is not a scalar");
    return v.front();
  }

  std::uint64_t count(const std::string& case_name, const std::string& field) const {
    return static_cast<std::uint64_t>(scalar(case_name, field));
  }

 private:
  std::map<std::string, Fields> cases_;
  std::vector<std::string> order_;
};

}  // namespace corridor::reports::testing
