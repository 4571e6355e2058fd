#pragma once
// Private to core/h5: helpers shared by its .cc files. This is the only
// header that includes <hdf5.h>; code outside core/h5 must not include it.
//
// HDF5's macros H5S_ALL and friends expand to C-style casts, which
// -Wold-style-cast rejects, so the few macros core/h5 needs are wrapped in
// functions defined between the diagnostic push/pop below.

#include <hdf5.h>

#include <string>
#include <type_traits>

#include "core/h5/h5.h"

namespace corridor::h5 {

// An owned property list. Private to core/h5: no caller outside needs one.
class PropertyList : public Handle {
 public:
  explicit PropertyList(Hid owned) : Handle(owned, Kind::kPropertyList) {}
  // A new list of the HDF5 class `class_id` (H5P_FILE_ACCESS, ...).
  static PropertyList Create(hid_t class_id);
};

}  // namespace corridor::h5

namespace corridor::h5::detail {

static_assert(std::is_same_v<hid_t, Hid>, "core/h5 assumes hid_t is int64_t (HDF5 >= 1.10)");

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
inline hid_t DefaultPlist() { return H5P_DEFAULT; }
inline hid_t AllSelection() { return H5S_ALL; }
inline hsize_t UnlimitedDim() { return H5S_UNLIMITED; }
#pragma GCC diagnostic pop

// Calls M(T) for each C++ type T of ElementType, for explicit instantiations.
#define CORRIDOR_H5_FOR_EACH_ELEMENT(M) \
  M(double)                             \
  M(std::int64_t)                       \
  M(std::int32_t)                       \
  M(std::uint8_t)                       \
  M(std::string)

// Initialises the library and switches off HDF5's automatic printing of the
// error stack, once per process. Every static factory calls it first.
void EnsureLibrary();

// Takes the current HDF5 error stack (leaving it empty) and renders it as
// "function(): description [major: minor]" entries joined by "; ", from the
// API call down to the innermost cause. Empty when HDF5 recorded nothing.
std::string TakeErrorStack();

// Throws h5::Error for a failed HDF5 call, attaching the error stack.
[[noreturn]] void Fail(const std::string& operation, const std::string& file,
                       const std::string& path, const std::string& detail = {});

// Return-code checks: identifiers and herr_t values are failures when
// negative. CheckTri turns an htri_t into a bool.
inline hid_t CheckId(hid_t id, const char* operation, const std::string& file,
                     const std::string& path) {
  if (id < 0) Fail(operation, file, path);
  return id;
}
inline void CheckStatus(herr_t status, const char* operation, const std::string& file,
                        const std::string& path) {
  if (status < 0) Fail(operation, file, path);
}
inline bool CheckTri(htri_t value, const char* operation, const std::string& file,
                     const std::string& path) {
  if (value < 0) Fail(operation, file, path);
  return value > 0;
}

// The properties of a datatype that core/h5 looks at, each query checked.
struct TypeInfo {
  H5T_class_t cls = H5T_NO_CLASS;
  std::size_t size = 0;
  bool is_signed = false;        // integers only
  bool variable_string = false;  // strings only
  bool utf8 = false;             // strings only
};
TypeInfo Inspect(hid_t type);

// A link-creation property list that creates missing intermediate groups.
PropertyList IntermediateGroupsLcpl();

// Throws h5::Error("expected <T>, found <stored>") unless a dataset or
// attribute of type `stored` can be read into T (rules in Dataset::Read).
void RequireReadable(ElementType wanted, const Datatype& stored, const char* what,
                     const std::string& file, const std::string& path);

// Throws ApiError when `value` contains a NUL character.
void RequireNoNul(const std::string& value, const std::string& file, const std::string& path);

// Reads the selection `file_space` of a dataset (or the whole attribute when
// `dataset` is false) into T values. `count` is the number of selected
// elements and `mem_space` a matching memory dataspace (or AllSelection()).
template <Element T>
std::vector<T> ReadValues(hid_t object, bool dataset, const Datatype& stored, hid_t mem_space,
                          hid_t file_space, std::size_t count, const std::string& file,
                          const std::string& path);

}  // namespace corridor::h5::detail
