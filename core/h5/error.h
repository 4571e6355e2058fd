#pragma once
// The exception thrown by Corridor's HDF5 layer (core/h5).
//
// Every call into the HDF5 C library made by core/h5 has its return code
// checked. A failure is reported by throwing h5::Error, whose message names
// the operation that failed, the file and the object path inside it, and the
// text of the HDF5 error stack at the moment of failure (innermost cause
// last), so that a log line alone explains what went wrong.
//
// Two other exception types can come out of core/h5:
//  - corridor::InputError when a file that should be opened does not exist or
//    is not an HDF5 file, or when Create is told not to overwrite and the file
//    already exists (the command line maps InputError to exit code 2);
//  - corridor::ApiError when a caller breaks a documented precondition (for
//    example a handle that was closed or moved from, an Append whose length is
//    not a whole number of rows).

#include <stdexcept>
#include <string>

namespace corridor::h5 {

class Error : public std::runtime_error {
 public:
  // `operation` is what was being done ("H5Dopen2", "reading dataset"),
  // `file` the HDF5 file name (may be empty when no file is involved),
  // `object_path` the path inside the file (may be empty), `detail` an
  // explanation written by core/h5 (may be empty) and `hdf5_stack` the
  // rendered HDF5 error stack (may be empty when HDF5 itself reported nothing,
  // for instance for a type mismatch detected by core/h5).
  Error(std::string operation, std::string file, std::string object_path, std::string detail,
        std::string hdf5_stack);

  const std::string& operation() const { return operation_; }
  const std::string& file() const { return file_; }
  const std::string& object_path() const { return object_path_; }
  const std::string& detail() const { return detail_; }
  const std::string& hdf5_stack() const { return hdf5_stack_; }

 private:
  std::string operation_;
  std::string file_;
  std::string object_path_;
  std::string detail_;
  std::string hdf5_stack_;
};

}  // namespace corridor::h5
