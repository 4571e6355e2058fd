#pragma once
// Error types shared by every Corridor component.
//
// Corridor separates two kinds of trouble. Bad input (a malformed mission or
// campaign file, a CBF file, a flag, an HDF5 store) is reported by throwing
// InputError; the command line turns it into exit code 2 and writes nothing.
// Numerical outcomes (a solver that stops at its iteration limit, an
// integrator failure) are never exceptions: they are statuses carried in
// results, so that a Monte Carlo trial can record them and go on.

#include <stdexcept>
#include <string>

namespace corridor {

// Thrown for invalid user input. The message names the source (a file path,
// or "command line"), the location inside it when known (line, 1-based), the
// offending field, and what was expected.
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, int line, std::string field, const std::string& what_expected);

  const std::string& source() const { return source_; }
  int line() const { return line_; }  // 0 when unknown
  const std::string& field() const { return field_; }

 private:
  std::string source_;
  int line_;
  std::string field_;
};

// Thrown when a caller breaks a documented precondition of an API (wrong
// dimensions, a setting out of range). These are programming errors, not
// user input errors; the command line reports them as exit code 3.
class ApiError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace corridor
