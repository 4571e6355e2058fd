// Objects (path and attributes), attributes, locations (groups and files).

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/common/error.h"
#include "core/h5/detail.h"
#include "core/h5/h5.h"

namespace corridor::h5 {

using detail::CheckId;
using detail::CheckStatus;
using detail::CheckTri;
using detail::DefaultPlist;

// ---------------------------------------------------------------------------
// Attribute
// ---------------------------------------------------------------------------

Attribute::Attribute(Hid owned, std::string file, std::string owner_path, std::string name)
    : Handle(owned, Kind::kAttribute),
      file_(std::move(file)),
      owner_path_(std::move(owner_path)),
      name_(std::move(name)) {}

Datatype Attribute::StoredType() const {
  return Datatype(
      CheckId(H5Aget_type(checked_id("Attribute::StoredType")), "H5Aget_type", file_, owner_path_));
}

Dataspace Attribute::Space() const {
  return Dataspace(
      CheckId(H5Aget_space(checked_id("Attribute::Space")), "H5Aget_space", file_, owner_path_));
}

template <Element T>
T Attribute::Read() const {
  const std::string what = "reading attribute '" + name_ + "'";
  const Datatype stored = StoredType();
  detail::RequireReadable(ElementTypeOf<T>(), stored, what.c_str(), file_, owner_path_);
  const std::uint64_t count = Space().ElementCount();
  if (count != 1) {
    throw Error(what, file_, owner_path_,
                "expected a single value, found " + std::to_string(count) + " elements", "");
  }
  return detail::ReadValues<T>(id(), false, stored, detail::AllSelection(), detail::AllSelection(),
                               1, file_, owner_path_)
      .front();
}

#define CORRIDOR_H5_INSTANTIATE(T) template T Attribute::Read<T>() const;
CORRIDOR_H5_FOR_EACH_ELEMENT(CORRIDOR_H5_INSTANTIATE)
#undef CORRIDOR_H5_INSTANTIATE

// ---------------------------------------------------------------------------
// Object
// ---------------------------------------------------------------------------

Object::Object(Hid owned, Kind kind, std::string file, std::string path)
    : Handle(owned, kind), file_(std::move(file)), path_(std::move(path)) {}

void Object::Fail(const std::string& operation, const std::string& path) const {
  detail::Fail(operation, file_, path);
}

std::string Object::Join(const std::string& relative) const {
  if (!relative.empty() && relative.front() == '/') return relative;
  if (path_.empty() || path_ == "/") return "/" + relative;
  return path_ + "/" + relative;
}

bool Object::HasAttribute(const std::string& name) const {
  return CheckTri(H5Aexists(checked_id("HasAttribute"), name.c_str()), "H5Aexists", file_, path_);
}

namespace {

herr_t CollectAttributeName(hid_t /*location*/, const char* name, const H5A_info_t* /*info*/,
                            void* client_data) {
  static_cast<std::vector<std::string>*>(client_data)->emplace_back(name);
  return 0;
}

herr_t CollectLinkName(hid_t /*group*/, const char* name, const H5L_info_t* /*info*/,
                       void* client_data) {
  static_cast<std::vector<std::string>*>(client_data)->emplace_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> Object::AttributeNames() const {
  std::vector<std::string> names;
  hsize_t index = 0;
  CheckStatus(H5Aiterate2(checked_id("AttributeNames"), H5_INDEX_NAME, H5_ITER_INC, &index,
                          CollectAttributeName, &names),
              "H5Aiterate2", file_, path_);
  std::sort(names.begin(), names.end());
  return names;
}

Attribute Object::OpenAttribute(const std::string& name) const {
  const hid_t attr = H5Aopen(checked_id("OpenAttribute"), name.c_str(), DefaultPlist());
  if (attr < 0) detail::Fail("opening attribute '" + name + "'", file_, path_);
  return Attribute(attr, file_, path_, name);
}

void Object::DeleteAttribute(const std::string& name) {
  if (H5Adelete(id(), name.c_str()) < 0) {
    detail::Fail("deleting attribute '" + name + "'", file_, path_);
  }
}

namespace {

// Writes one scalar attribute on `object`, replacing an existing one.
void WriteScalarAttribute(hid_t object, const std::string& name, ElementType type,
                          const void* buffer, const std::string& file, const std::string& path) {
  const std::string what = "writing attribute '" + name + "'";
  const htri_t exists = H5Aexists(object, name.c_str());
  if (exists < 0) detail::Fail(what, file, path);
  if (exists > 0 && H5Adelete(object, name.c_str()) < 0) detail::Fail(what, file, path);
  const Dataspace space = Dataspace::Scalar();
  const Datatype stored = Datatype::Stored(type);
  const Datatype memory = Datatype::Memory(type);
  const hid_t attr =
      H5Acreate2(object, name.c_str(), stored.id(), space.id(), DefaultPlist(), DefaultPlist());
  if (attr < 0) detail::Fail(what, file, path);
  Attribute handle(attr, file, path, name);
  if (H5Awrite(attr, memory.id(), buffer) < 0) detail::Fail(what, file, path);
  handle.Close();
}

}  // namespace

void Object::SetAttribute(const std::string& name, double value) {
  WriteScalarAttribute(id(), name, ElementType::kDouble, &value, file_, path_);
}

void Object::SetAttribute(const std::string& name, std::int64_t value) {
  WriteScalarAttribute(id(), name, ElementType::kInt64, &value, file_, path_);
}

void Object::SetAttribute(const std::string& name, std::int32_t value) {
  WriteScalarAttribute(id(), name, ElementType::kInt32, &value, file_, path_);
}

void Object::SetAttribute(const std::string& name, std::uint8_t value) {
  WriteScalarAttribute(id(), name, ElementType::kUInt8, &value, file_, path_);
}

void Object::SetAttribute(const std::string& name, std::string_view value) {
  const std::string text(value);
  detail::RequireNoNul(text, file_, path_ + " (attribute " + name + ")");
  const char* pointer = text.c_str();
  WriteScalarAttribute(id(), name, ElementType::kString, &pointer, file_, path_);
}

// ---------------------------------------------------------------------------
// Location
// ---------------------------------------------------------------------------

Group::Group(Hid owned, std::string file, std::string path)
    : Location(owned, Kind::kGroup, std::move(file), std::move(path)) {}

Group Location::CreateGroup(const std::string& path) {
  const PropertyList lcpl = detail::IntermediateGroupsLcpl();
  const hid_t group = H5Gcreate2(id(), path.c_str(), lcpl.id(), DefaultPlist(), DefaultPlist());
  if (group < 0) Fail("creating group", Join(path));
  return Group(group, file_name(), Join(path));
}

Group Location::OpenGroup(const std::string& path) const {
  const hid_t group = H5Gopen2(checked_id("OpenGroup"), path.c_str(), DefaultPlist());
  if (group < 0) Fail("opening group", Join(path));
  return Group(group, file_name(), Join(path));
}

Group Location::RequireGroup(const std::string& path) {
  return Exists(path) ? OpenGroup(path) : CreateGroup(path);
}

bool Location::Exists(const std::string& path) const {
  const hid_t location = checked_id("Exists");
  if (path.empty()) return false;
  if (path == "/" || path == ".") return true;
  // H5Lexists fails (rather than answering false) when an intermediate link is
  // missing, so every prefix is tested in turn.
  std::string prefix = path.front() == '/' ? "/" : "";
  std::size_t begin = prefix.size();
  while (begin < path.size()) {
    std::size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    if (end > begin) {
      prefix += path.substr(begin, end - begin);
      const htri_t exists = H5Lexists(location, prefix.c_str(), DefaultPlist());
      if (exists < 0) {
        // A prefix that resolves to a dataset cannot have members.
        detail::TakeErrorStack();
        return false;
      }
      if (exists == 0) return false;
      prefix += "/";
    }
    begin = end + 1;
  }
  const htri_t resolves = H5Oexists_by_name(location, path.c_str(), DefaultPlist());
  if (resolves < 0) {
    detail::TakeErrorStack();
    return false;
  }
  return resolves > 0;
}

namespace {

// The object type at `path` below `location`, or H5O_TYPE_UNKNOWN.
H5O_type_t ObjectType(hid_t location, const std::string& path) {
  H5O_info_t info{};
  if (H5Oget_info_by_name2(location, path.c_str(), &info, H5O_INFO_BASIC, DefaultPlist()) < 0) {
    detail::TakeErrorStack();
    return H5O_TYPE_UNKNOWN;
  }
  return info.type;
}

}  // namespace

bool Location::IsGroup(const std::string& path) const {
  return Exists(path) && ObjectType(id(), path) == H5O_TYPE_GROUP;
}

bool Location::IsDataset(const std::string& path) const {
  return Exists(path) && ObjectType(id(), path) == H5O_TYPE_DATASET;
}

std::vector<std::string> Location::MemberNames() const {
  std::vector<std::string> names;
  hsize_t index = 0;
  CheckStatus(H5Literate(checked_id("MemberNames"), H5_INDEX_NAME, H5_ITER_INC, &index,
                         CollectLinkName, &names),
              "H5Literate", file_name(), path());
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> Location::DatasetNames() const {
  std::vector<std::string> names;
  for (std::string& name : MemberNames()) {
    if (IsDataset(name)) names.push_back(std::move(name));
  }
  return names;
}

std::vector<std::string> Location::GroupNames() const {
  std::vector<std::string> names;
  for (std::string& name : MemberNames()) {
    if (IsGroup(name)) names.push_back(std::move(name));
  }
  return names;
}

void Location::DeleteLink(const std::string& path) {
  if (H5Ldelete(id(), path.c_str(), DefaultPlist()) < 0) Fail("deleting link", Join(path));
}

Dataset Location::OpenDataset(const std::string& path) const {
  const hid_t dataset = H5Dopen2(checked_id("OpenDataset"), path.c_str(), DefaultPlist());
  if (dataset < 0) Fail("opening dataset", Join(path));
  return Dataset(dataset, file_name(), Join(path));
}

template <Element T>
std::vector<T> Location::ReadDataset(const std::string& path) const {
  return OpenDataset(path).Read<T>();
}

#define CORRIDOR_H5_INSTANTIATE(T) \
  template std::vector<T> Location::ReadDataset<T>(const std::string&) const;
CORRIDOR_H5_FOR_EACH_ELEMENT(CORRIDOR_H5_INSTANTIATE)
#undef CORRIDOR_H5_INSTANTIATE

// ---------------------------------------------------------------------------
// File
// ---------------------------------------------------------------------------

namespace {

// Throws InputError unless `path` is an existing regular file with the HDF5
// signature.
void RequireHdf5File(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    throw InputError(path, 0, "", "not an HDF5 file: no such file");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(path, 0, "", "not an HDF5 file: not a regular file");
  }
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) throw InputError(path, 0, "", "not an HDF5 file (no HDF5 signature found)");
  if (is_hdf5 < 0) {
    throw InputError(path, 0, "",
                     "not an HDF5 file, or it cannot be read: " + detail::TakeErrorStack());
  }
}

}  // namespace

File::File(Hid owned, std::string path, bool writable)
    : Location(owned, Kind::kFile, std::move(path), "/"), writable_(writable) {}

File File::Create(const std::string& path, CreateMode mode) {
  detail::EnsureLibrary();
  if (mode == CreateMode::kFailIfExists && std::filesystem::exists(path)) {
    throw InputError(path, 0, "", "the file already exists and will not be overwritten");
  }
  const PropertyList fapl = PropertyList::Create(H5P_FILE_ACCESS);
  CheckStatus(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V18, H5F_LIBVER_V18),
              "H5Pset_libver_bounds", path, "");
  const unsigned flags = mode == CreateMode::kTruncate ? H5F_ACC_TRUNC : H5F_ACC_EXCL;
  const hid_t file = H5Fcreate(path.c_str(), flags, DefaultPlist(), fapl.id());
  if (file < 0) detail::Fail("creating file", path, "");
  return File(file, path, true);
}

File File::Open(const std::string& path, OpenMode mode) {
  detail::EnsureLibrary();
  RequireHdf5File(path);
  const PropertyList fapl = PropertyList::Create(H5P_FILE_ACCESS);
  unsigned flags = H5F_ACC_RDONLY;
  if (mode == OpenMode::kReadWrite) flags = H5F_ACC_RDWR;
  if (mode == OpenMode::kSwmrRead) {
    flags = H5F_ACC_RDONLY | H5F_ACC_SWMR_READ;
    // HDF5 re-reads metadata whose checksum fails, because a live writer may
    // be changing it; 100 attempts with back-off (the default) make a damaged
    // file take minutes to fail, 10 still ride out a writer's updates.
    CheckStatus(H5Pset_metadata_read_attempts(fapl.id(), 10), "H5Pset_metadata_read_attempts", path,
                "");
  }
  const hid_t file = H5Fopen(path.c_str(), flags, fapl.id());
  if (file < 0) detail::Fail("opening file", path, "");
  File result(file, path, mode == OpenMode::kReadWrite);
  if (mode == OpenMode::kReadWrite) {
    // Objects created from now on stay readable by HDF5 1.8, as at creation.
    H5F_info2_t info{};
    CheckStatus(H5Fget_info2(file, &info), "H5Fget_info2", path, "");
    if (info.super.version < 3) {
      CheckStatus(H5Fset_libver_bounds(file, H5F_LIBVER_V18, H5F_LIBVER_V18),
                  "H5Fset_libver_bounds", path, "");
    }
  }
  return result;
}

void File::Close() {
  if (!valid()) return;
  Flush();
  Handle::Close();
}

void File::Flush() {
  CheckStatus(H5Fflush(checked_id("File::Flush"), H5F_SCOPE_GLOBAL), "H5Fflush", file_name(), "");
}

void File::Sync() {
  Flush();
  const PropertyList fapl(
      CheckId(H5Fget_access_plist(id()), "H5Fget_access_plist", file_name(), ""));
  void* handle = nullptr;
  CheckStatus(H5Fget_vfd_handle(id(), fapl.id(), &handle), "H5Fget_vfd_handle", file_name(), "");
  if (H5Pget_driver(fapl.id()) != H5FD_SEC2 || handle == nullptr) {
    throw Error("File::Sync", file_name(), "", "only the default (sec2) file driver is supported",
                "");
  }
  if (::fsync(*static_cast<int*>(handle)) != 0) {
    throw Error("fsync", file_name(), "", "fsync(2) failed", "");
  }
}

}  // namespace corridor::h5
