#include "core/io/trajectory_io.h"

#include <fmt/format.h>

#include "core/common/error.h"

namespace corridor::io {

void WriteTrajectory(h5::Location& location, const std::string& path,
                     const plant::Trajectory& trajectory) {
  h5::Group group = location.CreateGroup(path);
  for (const plant::Trajectory::Column& column : trajectory.Columns()) {
    h5::Dataset dataset = group.WriteDataset<double>(column.name, *column.values);
    dataset.SetAttribute("units", column.units);
  }
}

plant::Trajectory ReadTrajectory(const h5::Location& location, const std::string& path) {
  plant::Trajectory out;
  const h5::Group group = location.OpenGroup(path);
  std::size_t length = 0;
  bool first = true;
  // Columns() and ColumnData() list the same columns in the same order.
  const std::array<std::vector<double>*, 12> members = out.ColumnData();
  const std::vector<plant::Trajectory::Column> columns = out.Columns();
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const std::string name = columns[c].name;
    if (!group.IsDataset(name)) {
      throw InputError(group.file_name(), 0, fmt::format("{}/{}", path, name),
                       "missing trajectory dataset");
    }
    std::vector<double> values = group.OpenDataset(name).ReadAsDouble();
    if (!first && values.size() != length) {
      throw InputError(
          group.file_name(), 0, fmt::format("{}/{}", path, name),
          fmt::format("expected {} values like time_s, found {}", length, values.size()));
    }
    length = values.size();
    first = false;
    *members[c] = std::move(values);
  }
  return out;
}

}  // namespace corridor::io
