// Library set-up, error reporting, the Handle base class, and the dataspace,
// datatype and property-list handles.

#include <algorithm>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/h5/detail.h"
#include "core/h5/error.h"
#include "core/h5/h5.h"

namespace corridor::h5 {
namespace {

std::string FormatError(const std::string& operation, const std::string& file,
                        const std::string& object_path, const std::string& detail,
                        const std::string& hdf5_stack) {
  std::string message = "h5: " + operation + " failed";
  if (!file.empty()) message += " in file '" + file + "'";
  if (!object_path.empty()) message += " at '" + object_path + "'";
  if (!detail.empty()) message += ": " + detail;
  if (!hdf5_stack.empty()) message += " [HDF5 error stack: " + hdf5_stack + "]";
  return message;
}

// H5Ewalk2 callback: appends one rendered entry to the std::string behind
// `client_data`.
herr_t AppendErrorEntry(unsigned /*n*/, const H5E_error2_t* entry, void* client_data) {
  auto& text = *static_cast<std::string*>(client_data);
  if (!text.empty()) text += "; ";
  text += entry->func_name != nullptr ? entry->func_name : "?";
  text += "(): ";
  text += entry->desc != nullptr ? entry->desc : "";
  char major[128] = {};
  char minor[128] = {};
  H5E_type_t type{};
  const bool have_major = H5Eget_msg(entry->maj_num, &type, major, sizeof(major)) > 0;
  const bool have_minor = H5Eget_msg(entry->min_num, &type, minor, sizeof(minor)) > 0;
  if (have_major || have_minor) {
    text += " [";
    text += have_major ? major : "?";
    text += ": ";
    text += have_minor ? minor : "?";
    text += "]";
  }
  return 0;
}

}  // namespace

Error::Error(std::string operation, std::string file, std::string object_path, std::string detail,
             std::string hdf5_stack)
    : std::runtime_error(FormatError(operation, file, object_path, detail, hdf5_stack)),
      operation_(std::move(operation)),
      file_(std::move(file)),
      object_path_(std::move(object_path)),
      detail_(std::move(detail)),
      hdf5_stack_(std::move(hdf5_stack)) {}

const char* ElementTypeName(ElementType type) {
  switch (type) {
    case ElementType::kDouble:
      return "double";
    case ElementType::kInt64:
      return "int64";
    case ElementType::kInt32:
      return "int32";
    case ElementType::kUInt8:
      return "uint8";
    case ElementType::kString:
      return "string";
  }
  return "unknown";
}

namespace detail {

void EnsureLibrary() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (H5open() < 0) throw Error("H5open", "", "", "cannot initialise the HDF5 library", "");
    // Errors are reported through h5::Error; HDF5 must not print them too.
    if (H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) < 0) {
      throw Error("H5Eset_auto2", "", "", "cannot switch off HDF5 error printing", "");
    }
  });
}

std::string TakeErrorStack() {
  const hid_t stack = H5Eget_current_stack();
  if (stack < 0) return {};
  std::string text;
  // Failures here would only lose detail from a message about another
  // failure, so they are not reported.
  if (H5Ewalk2(stack, H5E_WALK_DOWNWARD, AppendErrorEntry, &text) < 0)
    text += " (stack incomplete)";
  H5Eclose_stack(stack);
  return text;
}

void Fail(const std::string& operation, const std::string& file, const std::string& path,
          const std::string& detail) {
  throw Error(operation, file, path, detail, TakeErrorStack());
}

PropertyList IntermediateGroupsLcpl() {
  PropertyList lcpl = PropertyList::Create(H5P_LINK_CREATE);
  CheckStatus(H5Pset_create_intermediate_group(lcpl.id(), 1), "H5Pset_create_intermediate_group",
              "", "");
  return lcpl;
}

TypeInfo Inspect(hid_t type) {
  TypeInfo info;
  info.cls = H5Tget_class(type);
  if (info.cls == H5T_NO_CLASS) Fail("H5Tget_class", "", "");
  info.size = H5Tget_size(type);
  if (info.size == 0) Fail("H5Tget_size", "", "");
  if (info.cls == H5T_INTEGER) {
    const H5T_sign_t sign = H5Tget_sign(type);
    if (sign == H5T_SGN_ERROR) Fail("H5Tget_sign", "", "");
    info.is_signed = sign == H5T_SGN_2;
  }
  if (info.cls == H5T_STRING) {
    const htri_t variable = H5Tis_variable_str(type);
    if (variable < 0) Fail("H5Tis_variable_str", "", "");
    info.variable_string = variable > 0;
    const H5T_cset_t cset = H5Tget_cset(type);
    if (cset == H5T_CSET_ERROR) Fail("H5Tget_cset", "", "");
    info.utf8 = cset == H5T_CSET_UTF8;
  }
  return info;
}

void RequireReadable(ElementType wanted, const Datatype& stored, const char* what,
                     const std::string& file, const std::string& path) {
  const TypeInfo info = Inspect(stored.id());
  const H5T_class_t cls = info.cls;
  bool ok = false;
  if (wanted == ElementType::kDouble) {
    ok = cls == H5T_FLOAT;
  } else if (wanted == ElementType::kString) {
    ok = cls == H5T_STRING;
  } else if (cls == H5T_INTEGER) {
    const std::size_t size = info.size;
    const bool is_signed = info.is_signed;
    switch (wanted) {
      case ElementType::kInt64:
        ok = is_signed ? size <= 8 : size <= 4;
        break;
      case ElementType::kInt32:
        ok = is_signed ? size <= 4 : size <= 2;
        break;
      case ElementType::kUInt8:
        ok = !is_signed && size == 1;
        break;
      default:
        break;
    }
  }
  if (!ok) {
    throw Error(what, file, path,
                std::string("expected ") + ElementTypeName(wanted) + ", found " + stored.Describe(),
                "");
  }
}

void RequireNoNul(const std::string& value, const std::string& file, const std::string& path) {
  if (value.find('\0') != std::string::npos) {
    throw ApiError("h5: a string written to '" + path + "' in '" + file +
                   "' contains a NUL character, which HDF5 strings cannot hold");
  }
}

namespace {

// Reclaims the memory HDF5 allocated for variable-length strings read into
// `buffer`, also when copying them out throws.
class VlenReclaimer {
 public:
  VlenReclaimer(hid_t type, std::vector<char*>& buffer) : type_(type), buffer_(buffer) {}
  VlenReclaimer(const VlenReclaimer&) = delete;
  VlenReclaimer& operator=(const VlenReclaimer&) = delete;
  // Destructors cannot report failures; a failed reclaim only leaks memory.
  ~VlenReclaimer() {
    const hsize_t n = buffer_.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    if (space >= 0) {
      H5Dvlen_reclaim(type_, space, DefaultPlist(), buffer_.data());
      H5Sclose(space);
    }
  }

 private:
  hid_t type_;
  std::vector<char*>& buffer_;
};

herr_t RawRead(hid_t object, bool dataset, hid_t mem_type, hid_t mem_space, hid_t file_space,
               void* buffer) {
  if (dataset) return H5Dread(object, mem_type, mem_space, file_space, DefaultPlist(), buffer);
  return H5Aread(object, mem_type, buffer);
}

}  // namespace

template <Element T>
std::vector<T> ReadValues(hid_t object, bool dataset, const Datatype& stored, hid_t mem_space,
                          hid_t file_space, std::size_t count, const std::string& file,
                          const std::string& path) {
  const char* operation = dataset ? "H5Dread" : "H5Aread";
  if constexpr (std::is_same_v<T, std::string>) {
    std::vector<std::string> out;
    if (count == 0) return out;
    out.reserve(count);
    const TypeInfo info = Inspect(stored.id());
    if (info.variable_string) {
      Datatype mem(CheckId(H5Tcopy(H5T_C_S1), "H5Tcopy", file, path));
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
      CheckStatus(H5Tset_size(mem.id(), H5T_VARIABLE), "H5Tset_size", file, path);
#pragma GCC diagnostic pop
      CheckStatus(H5Tset_cset(mem.id(), info.utf8 ? H5T_CSET_UTF8 : H5T_CSET_ASCII), "H5Tset_cset",
                  file, path);
      std::vector<char*> buffer(count, nullptr);
      CheckStatus(RawRead(object, dataset, mem.id(), mem_space, file_space, buffer.data()),
                  operation, file, path);
      VlenReclaimer reclaim(mem.id(), buffer);
      for (char* s : buffer) out.emplace_back(s != nullptr ? s : "");
    } else {
      const std::size_t size = info.size;
      const H5T_str_t pad = H5Tget_strpad(stored.id());
      if (pad == H5T_STR_ERROR) Fail("H5Tget_strpad", file, path);
      Datatype mem(CheckId(H5Tcopy(stored.id()), "H5Tcopy", file, path));
      std::vector<char> buffer(count * size, '\0');
      CheckStatus(RawRead(object, dataset, mem.id(), mem_space, file_space, buffer.data()),
                  operation, file, path);
      for (std::size_t i = 0; i < count; ++i) {
        const char* begin = buffer.data() + i * size;
        std::size_t length = 0;
        while (length < size && begin[length] != '\0') ++length;
        if (pad == H5T_STR_SPACEPAD) {
          while (length > 0 && begin[length - 1] == ' ') --length;
        }
        out.emplace_back(begin, length);
      }
    }
    return out;
  } else {
    std::vector<T> out(count);
    if (count == 0) return out;
    const Datatype mem = Datatype::Memory(ElementTypeOf<T>());
    CheckStatus(RawRead(object, dataset, mem.id(), mem_space, file_space, out.data()), operation,
                file, path);
    return out;
  }
}

#define CORRIDOR_H5_INSTANTIATE(T)                                                               \
  template std::vector<T> ReadValues<T>(hid_t, bool, const Datatype&, hid_t, hid_t, std::size_t, \
                                        const std::string&, const std::string&);
CORRIDOR_H5_FOR_EACH_ELEMENT(CORRIDOR_H5_INSTANTIATE)
#undef CORRIDOR_H5_INSTANTIATE

}  // namespace detail

// ---------------------------------------------------------------------------
// Handle
// ---------------------------------------------------------------------------

int Handle::CloseId(Hid id, Kind kind) {
  switch (kind) {
    case Kind::kFile:
      return H5Fclose(id);
    case Kind::kGroup:
      return H5Gclose(id);
    case Kind::kDataset:
      return H5Dclose(id);
    case Kind::kDataspace:
      return H5Sclose(id);
    case Kind::kDatatype:
      return H5Tclose(id);
    case Kind::kPropertyList:
      return H5Pclose(id);
    case Kind::kAttribute:
      return H5Aclose(id);
  }
  return -1;
}

Handle::Handle(Handle&& other) noexcept : id_(other.id_), kind_(other.kind_) { other.id_ = -1; }

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) CloseId(id_, kind_);
    id_ = other.id_;
    kind_ = other.kind_;
    other.id_ = -1;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ >= 0) CloseId(id_, kind_);
}

void Handle::Close() {
  if (id_ < 0) return;
  const Hid id = id_;
  id_ = -1;
  if (CloseId(id, kind_) < 0) detail::Fail("closing a handle", "", "");
}

Hid Handle::checked_id(const char* operation) const {
  if (id_ < 0) {
    throw ApiError(std::string("h5: ") + operation + " on a closed or moved-from handle");
  }
  return id_;
}

// ---------------------------------------------------------------------------
// Dataspace
// ---------------------------------------------------------------------------

Dataspace Dataspace::Scalar() {
  detail::EnsureLibrary();
  return Dataspace(detail::CheckId(H5Screate(H5S_SCALAR), "H5Screate", "", ""));
}

Dataspace Dataspace::Simple(std::span<const std::uint64_t> dims,
                            std::span<const std::uint64_t> max_dims) {
  detail::EnsureLibrary();
  if (dims.size() > H5S_MAX_RANK || (!max_dims.empty() && max_dims.size() != dims.size())) {
    throw ApiError("h5: Dataspace::Simple needs rank <= 32 and max_dims of the same rank");
  }
  std::vector<hsize_t> d(dims.begin(), dims.end());
  std::vector<hsize_t> m(max_dims.begin(), max_dims.end());
  for (hsize_t& v : m) {
    if (v == kUnlimited) v = detail::UnlimitedDim();
  }
  const int rank = static_cast<int>(d.size());
  return Dataspace(detail::CheckId(H5Screate_simple(rank, d.data(), m.empty() ? nullptr : m.data()),
                                   "H5Screate_simple", "", ""));
}

bool Dataspace::IsScalar() const {
  const H5S_class_t cls = H5Sget_simple_extent_type(checked_id("Dataspace::IsScalar"));
  if (cls == H5S_NO_CLASS) detail::Fail("H5Sget_simple_extent_type", "", "");
  return cls == H5S_SCALAR;
}

int Dataspace::Rank() const {
  const int rank = H5Sget_simple_extent_ndims(checked_id("Dataspace::Rank"));
  if (rank < 0) detail::Fail("H5Sget_simple_extent_ndims", "", "");
  return rank;
}

std::vector<std::uint64_t> Dataspace::Dims() const {
  std::vector<hsize_t> d(static_cast<std::size_t>(Rank()));
  if (H5Sget_simple_extent_dims(id(), d.data(), nullptr) < 0) {
    detail::Fail("H5Sget_simple_extent_dims", "", "");
  }
  return {d.begin(), d.end()};
}

std::vector<std::uint64_t> Dataspace::MaxDims() const {
  std::vector<hsize_t> m(static_cast<std::size_t>(Rank()));
  if (H5Sget_simple_extent_dims(id(), nullptr, m.data()) < 0) {
    detail::Fail("H5Sget_simple_extent_dims", "", "");
  }
  std::vector<std::uint64_t> out(m.begin(), m.end());
  for (std::uint64_t& v : out) {
    if (v == detail::UnlimitedDim()) v = kUnlimited;
  }
  return out;
}

std::uint64_t Dataspace::ElementCount() const {
  const hssize_t n = H5Sget_simple_extent_npoints(checked_id("Dataspace::ElementCount"));
  if (n < 0) detail::Fail("H5Sget_simple_extent_npoints", "", "");
  return static_cast<std::uint64_t>(n);
}

// ---------------------------------------------------------------------------
// Datatype
// ---------------------------------------------------------------------------

namespace {

Datatype VariableUtf8String() {
  Datatype type(detail::CheckId(H5Tcopy(H5T_C_S1), "H5Tcopy", "", ""));
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
  detail::CheckStatus(H5Tset_size(type.id(), H5T_VARIABLE), "H5Tset_size", "", "");
#pragma GCC diagnostic pop
  detail::CheckStatus(H5Tset_cset(type.id(), H5T_CSET_UTF8), "H5Tset_cset", "", "");
  detail::CheckStatus(H5Tset_strpad(type.id(), H5T_STR_NULLTERM), "H5Tset_strpad", "", "");
  return type;
}

}  // namespace

Datatype Datatype::Memory(ElementType type) {
  detail::EnsureLibrary();
  hid_t base = -1;
  switch (type) {
    case ElementType::kDouble:
      base = H5T_NATIVE_DOUBLE;
      break;
    case ElementType::kInt64:
      base = H5T_NATIVE_INT64;
      break;
    case ElementType::kInt32:
      base = H5T_NATIVE_INT32;
      break;
    case ElementType::kUInt8:
      base = H5T_NATIVE_UINT8;
      break;
    case ElementType::kString:
      return VariableUtf8String();
  }
  return Datatype(detail::CheckId(H5Tcopy(base), "H5Tcopy", "", ""));
}

Datatype Datatype::Stored(ElementType type) {
  detail::EnsureLibrary();
  hid_t base = -1;
  switch (type) {
    case ElementType::kDouble:
      base = H5T_IEEE_F64LE;
      break;
    case ElementType::kInt64:
      base = H5T_STD_I64LE;
      break;
    case ElementType::kInt32:
      base = H5T_STD_I32LE;
      break;
    case ElementType::kUInt8:
      base = H5T_STD_U8LE;
      break;
    case ElementType::kString:
      return VariableUtf8String();
  }
  return Datatype(detail::CheckId(H5Tcopy(base), "H5Tcopy", "", ""));
}

std::optional<ElementType> Datatype::AsElementType() const {
  const detail::TypeInfo info = detail::Inspect(checked_id("Datatype::AsElementType"));
  const H5T_class_t cls = info.cls;
  const std::size_t size = info.size;
  if (cls == H5T_STRING) return ElementType::kString;
  if (cls == H5T_FLOAT && size == 8) return ElementType::kDouble;
  if (cls == H5T_INTEGER) {
    const bool is_signed = info.is_signed;
    if (is_signed && size == 8) return ElementType::kInt64;
    if (is_signed && size == 4) return ElementType::kInt32;
    if (!is_signed && size == 1) return ElementType::kUInt8;
  }
  return std::nullopt;
}

std::string Datatype::Describe() const {
  const detail::TypeInfo info = detail::Inspect(checked_id("Datatype::Describe"));
  const std::size_t size = info.size;
  switch (info.cls) {
    case H5T_INTEGER:
      return std::string(info.is_signed ? "int" : "uint") + std::to_string(size * 8);
    case H5T_FLOAT:
      return "float" + std::to_string(size * 8);
    case H5T_STRING: {
      const bool utf8 = info.utf8;
      if (info.variable_string) {
        return std::string("string (variable-length, ") + (utf8 ? "UTF-8" : "ASCII") + ")";
      }
      return "string (fixed-length " + std::to_string(size) + " bytes, " +
             (utf8 ? "UTF-8" : "ASCII") + ")";
    }
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    case H5T_ARRAY:
      return "array";
    case H5T_VLEN:
      return "variable-length sequence";
    case H5T_OPAQUE:
      return "opaque";
    case H5T_REFERENCE:
      return "reference";
    case H5T_BITFIELD:
      return "bitfield";
    case H5T_TIME:
      return "time";
    default:
      return "unknown type";
  }
}

// ---------------------------------------------------------------------------
// PropertyList
// ---------------------------------------------------------------------------

PropertyList PropertyList::Create(hid_t class_id) {
  detail::EnsureLibrary();
  return PropertyList(detail::CheckId(H5Pcreate(class_id), "H5Pcreate", "", ""));
}

}  // namespace corridor::h5
