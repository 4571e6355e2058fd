// Datasets: creation (whole and extendible), reading, appending.

#include <algorithm>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/h5/detail.h"
#include "core/h5/h5.h"

namespace corridor::h5 {

using detail::CheckId;
using detail::CheckStatus;
using detail::DefaultPlist;

namespace {

// Bytes one element occupies in a chunk (a variable-length string is stored
// as a 16-byte reference to the global heap).
std::size_t StoredElementSize(ElementType type) {
  switch (type) {
    case ElementType::kDouble:
    case ElementType::kInt64:
      return 8;
    case ElementType::kInt32:
      return 4;
    case ElementType::kUInt8:
      return 1;
    case ElementType::kString:
      return 16;
  }
  return 8;
}

void RequireDeflateLevel(int level, const std::string& file, const std::string& path) {
  if (level < 0 || level > 9) {
    throw ApiError("h5: deflate level " + std::to_string(level) + " for '" + path + "' in '" +
                   file + "' is outside 0..9");
  }
}

// Adds shuffle (for numbers wider than a byte) and deflate to `dcpl`.
void AddCompression(const PropertyList& dcpl, ElementType type, int level, const std::string& file,
                    const std::string& path) {
  if (level == 0) return;
  if (type != ElementType::kString && StoredElementSize(type) > 1) {
    CheckStatus(H5Pset_shuffle(dcpl.id()), "H5Pset_shuffle", file, path);
  }
  CheckStatus(H5Pset_deflate(dcpl.id(), static_cast<unsigned>(level)), "H5Pset_deflate", file,
              path);
}

// Writes `values` through `mem_space` into the `file_space` selection.
template <Element T>
void WriteValues(hid_t dataset, std::span<const T> values, hid_t mem_space, hid_t file_space,
                 const std::string& file, const std::string& path) {
  if (values.empty()) return;
  const Datatype memory = Datatype::Memory(ElementTypeOf<T>());
  if constexpr (std::is_same_v<T, std::string>) {
    std::vector<const char*> pointers;
    pointers.reserve(values.size());
    for (const std::string& value : values) pointers.push_back(value.c_str());
    CheckStatus(
        H5Dwrite(dataset, memory.id(), mem_space, file_space, DefaultPlist(), pointers.data()),
        "H5Dwrite", file, path);
  } else {
    CheckStatus(
        H5Dwrite(dataset, memory.id(), mem_space, file_space, DefaultPlist(), values.data()),
        "H5Dwrite", file, path);
  }
}

template <Element T>
void RequireNoNuls(std::span<const T> values, const std::string& file, const std::string& path) {
  if constexpr (std::is_same_v<T, std::string>) {
    for (const std::string& value : values) detail::RequireNoNul(value, file, path);
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// Creation
// ---------------------------------------------------------------------------

template <Element T>
Dataset Location::WriteDataset(const std::string& path, std::span<const T> values,
                               const WriteOptions& options) {
  const std::string full = Join(path);
  RequireDeflateLevel(options.deflate_level, file_name(), full);
  RequireNoNuls(values, file_name(), full);
  constexpr ElementType type = ElementTypeOf<T>();
  const std::uint64_t n = values.size();
  const Dataspace space = Dataspace::Simple(std::span<const std::uint64_t>(&n, 1));
  const Datatype stored = Datatype::Stored(type);
  const PropertyList dcpl = PropertyList::Create(H5P_DATASET_CREATE);
  const bool chunked =
      options.deflate_level > 0 && n > 0 && values.size() >= options.compress_min_elements;
  if (chunked) {
    std::size_t chunk = options.chunk_elements;
    if (chunk == 0) chunk = std::max<std::size_t>(1, 65536 / StoredElementSize(type));
    const hsize_t chunk_dims = std::min<std::size_t>(chunk, values.size());
    CheckStatus(H5Pset_chunk(dcpl.id(), 1, &chunk_dims), "H5Pset_chunk", file_name(), full);
    AddCompression(dcpl, type, options.deflate_level, file_name(), full);
  }
  const PropertyList lcpl = detail::IntermediateGroupsLcpl();
  const hid_t id = H5Dcreate2(this->id(), path.c_str(), stored.id(), space.id(), lcpl.id(),
                              dcpl.id(), DefaultPlist());
  if (id < 0) Fail("creating dataset", full);
  Dataset dataset(id, file_name(), full);
  WriteValues<T>(id, values, detail::AllSelection(), detail::AllSelection(), file_name(), full);
  return dataset;
}

template <Element T>
Dataset Location::CreateExtendible(const std::string& path, const ExtendibleOptions& options) {
  const std::string full = Join(path);
  RequireDeflateLevel(options.deflate_level, file_name(), full);
  if (options.chunk_rows == 0) {
    throw ApiError("h5: CreateExtendible('" + full + "') needs chunk_rows > 0");
  }
  constexpr ElementType type = ElementTypeOf<T>();
  if (type == ElementType::kString && options.fill_value.has_value()) {
    throw ApiError("h5: CreateExtendible('" + full + "'): fill_value is for numeric datasets");
  }
  const bool two_d = options.columns > 0;
  const std::vector<std::uint64_t> dims =
      two_d ? std::vector<std::uint64_t>{0, options.columns} : std::vector<std::uint64_t>{0};
  const std::vector<std::uint64_t> max_dims =
      two_d ? std::vector<std::uint64_t>{kUnlimited, options.columns}
            : std::vector<std::uint64_t>{kUnlimited};
  const Dataspace space = Dataspace::Simple(dims, max_dims);
  const Datatype stored = Datatype::Stored(type);
  const PropertyList dcpl = PropertyList::Create(H5P_DATASET_CREATE);
  const std::vector<hsize_t> chunk = two_d
                                         ? std::vector<hsize_t>{options.chunk_rows, options.columns}
                                         : std::vector<hsize_t>{options.chunk_rows};
  CheckStatus(H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk",
              file_name(), full);
  AddCompression(dcpl, type, options.deflate_level, file_name(), full);
  if (options.fill_value.has_value()) {
    const double fill = *options.fill_value;
    CheckStatus(H5Pset_fill_value(dcpl.id(), H5T_NATIVE_DOUBLE, &fill), "H5Pset_fill_value",
                file_name(), full);
  }
  const PropertyList lcpl = detail::IntermediateGroupsLcpl();
  const hid_t id = H5Dcreate2(this->id(), path.c_str(), stored.id(), space.id(), lcpl.id(),
                              dcpl.id(), DefaultPlist());
  if (id < 0) Fail("creating dataset", full);
  return Dataset(id, file_name(), full);
}

// ---------------------------------------------------------------------------
// Dataset
// ---------------------------------------------------------------------------

Dataset::Dataset(Hid owned, std::string file, std::string path)
    : Object(owned, Kind::kDataset, std::move(file), std::move(path)) {}

Dataspace Dataset::Space() const {
  return Dataspace(
      CheckId(H5Dget_space(checked_id("Dataset::Space")), "H5Dget_space", file_name(), path()));
}

Datatype Dataset::StoredType() const {
  return Datatype(
      CheckId(H5Dget_type(checked_id("Dataset::StoredType")), "H5Dget_type", file_name(), path()));
}

int Dataset::Rank() const { return Space().Rank(); }

std::vector<std::uint64_t> Dataset::Dims() const { return Space().Dims(); }

std::size_t Dataset::Rows() const {
  const std::vector<std::uint64_t> dims = Dims();
  return dims.empty() ? 1 : dims.front();
}

std::size_t Dataset::Columns() const {
  const std::vector<std::uint64_t> dims = Dims();
  std::size_t columns = 1;
  for (std::size_t i = 1; i < dims.size(); ++i) columns *= dims[i];
  return columns;
}

ElementType Dataset::Type() const {
  const Datatype stored = StoredType();
  const std::optional<ElementType> type = stored.AsElementType();
  if (!type.has_value()) {
    throw Error("reading the type of a dataset", file_name(), path(),
                "unsupported element type " + stored.Describe(), "");
  }
  return *type;
}

bool Dataset::IsExtendible() const {
  const std::vector<std::uint64_t> max_dims = Space().MaxDims();
  return !max_dims.empty() && max_dims.front() == kUnlimited;
}

template <Element T>
std::vector<T> Dataset::Read() const {
  const Datatype stored = StoredType();
  detail::RequireReadable(ElementTypeOf<T>(), stored, "reading dataset", file_name(), path());
  const std::uint64_t count = Space().ElementCount();
  return detail::ReadValues<T>(id(), true, stored, detail::AllSelection(), detail::AllSelection(),
                               count, file_name(), path());
}

template <Element T>
std::vector<T> Dataset::ReadRows(std::size_t first, std::size_t count) const {
  const Datatype stored = StoredType();
  detail::RequireReadable(ElementTypeOf<T>(), stored, "reading dataset", file_name(), path());
  const Dataspace file_space = Space();
  const std::vector<std::uint64_t> shape = file_space.Dims();
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  if (dims.empty()) throw ApiError("h5: ReadRows on the scalar dataset '" + path() + "'");
  if (first > dims[0] || count > dims[0] - first) {
    throw ApiError("h5: ReadRows(" + std::to_string(first) + ", " + std::to_string(count) +
                   ") is outside the " + std::to_string(dims[0]) + " rows of '" + path() +
                   "' in '" + file_name() + "'");
  }
  if (count == 0) return {};
  std::vector<hsize_t> start(dims.size(), 0);
  std::vector<hsize_t> extent = dims;
  start[0] = first;
  extent[0] = count;
  CheckStatus(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr,
                                  extent.data(), nullptr),
              "H5Sselect_hyperslab", file_name(), path());
  const std::uint64_t elements = count * Columns();
  const Dataspace memory = Dataspace::Simple(std::span<const std::uint64_t>(&elements, 1));
  return detail::ReadValues<T>(id(), true, stored, memory.id(), file_space.id(), elements,
                               file_name(), path());
}

std::vector<double> Dataset::ReadAsDouble() const {
  const Datatype stored = StoredType();
  const H5T_class_t cls = detail::Inspect(stored.id()).cls;
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) {
    throw Error("reading dataset", file_name(), path(),
                "expected a number, found " + stored.Describe(), "");
  }
  std::vector<double> out(Space().ElementCount());
  if (out.empty()) return out;
  CheckStatus(H5Dread(id(), H5T_NATIVE_DOUBLE, detail::AllSelection(), detail::AllSelection(),
                      DefaultPlist(), out.data()),
              "H5Dread", file_name(), path());
  return out;
}

template <Element T>
void Dataset::Append(std::span<const T> values) {
  const hid_t dataset = checked_id("Dataset::Append");
  const Dataspace space = Space();
  const std::vector<std::uint64_t> max_dims = space.MaxDims();
  if (max_dims.empty() || max_dims.front() != kUnlimited || max_dims.size() > 2) {
    throw ApiError("h5: Append to '" + path() + "' in '" + file_name() +
                   "', which is not a 1-D or 2-D extendible dataset");
  }
  const Datatype stored = StoredType();
  if (stored.AsElementType() != ElementTypeOf<T>()) {
    throw Error("appending to dataset", file_name(), path(),
                std::string("expected ") + ElementTypeName(ElementTypeOf<T>()) + ", found " +
                    stored.Describe(),
                "");
  }
  RequireNoNuls(values, file_name(), path());
  const std::vector<std::uint64_t> shape = space.Dims();
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  const std::size_t columns = dims.size() == 2 ? dims[1] : 1;
  if (columns == 0 || values.size() % columns != 0) {
    throw ApiError("h5: Append of " + std::to_string(values.size()) + " values to '" + path() +
                   "', whose rows have " + std::to_string(columns) + " columns");
  }
  const hsize_t rows = values.size() / columns;
  if (rows == 0) return;
  std::vector<hsize_t> start(dims.size(), 0);
  start[0] = dims[0];
  std::vector<hsize_t> count = dims;
  count[0] = rows;
  dims[0] += rows;
  CheckStatus(H5Dset_extent(dataset, dims.data()), "H5Dset_extent", file_name(), path());
  const Dataspace file_space = Space();
  CheckStatus(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr,
                                  count.data(), nullptr),
              "H5Sselect_hyperslab", file_name(), path());
  const std::uint64_t elements = values.size();
  const Dataspace memory = Dataspace::Simple(std::span<const std::uint64_t>(&elements, 1));
  WriteValues<T>(dataset, values, memory.id(), file_space.id(), file_name(), path());
}

void Dataset::Resize(std::size_t rows) {
  const hid_t dataset = checked_id("Dataset::Resize");
  if (!IsExtendible()) {
    throw ApiError("h5: Resize of '" + path() + "' in '" + file_name() +
                   "', which is not extendible");
  }
  const std::vector<std::uint64_t> shape = Dims();
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  dims[0] = rows;
  CheckStatus(H5Dset_extent(dataset, dims.data()), "H5Dset_extent", file_name(), path());
}

void Dataset::Flush() {
  CheckStatus(H5Dflush(checked_id("Dataset::Flush")), "H5Dflush", file_name(), path());
}

#define CORRIDOR_H5_INSTANTIATE(T)                                                              \
  template Dataset Location::WriteDataset<T>(const std::string&, std::span<const T>,            \
                                             const WriteOptions&);                              \
  template Dataset Location::CreateExtendible<T>(const std::string&, const ExtendibleOptions&); \
  template std::vector<T> Dataset::Read<T>() const;                                             \
  template std::vector<T> Dataset::ReadRows<T>(std::size_t, std::size_t) const;                 \
  template void Dataset::Append<T>(std::span<const T>);
CORRIDOR_H5_FOR_EACH_ELEMENT(CORRIDOR_H5_INSTANTIATE)
#undef CORRIDOR_H5_INSTANTIATE

}  // namespace corridor::h5
