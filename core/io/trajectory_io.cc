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
  // Columns() lists the contract's names in order; each is read into the
  // member of the same position.
  std::vector<double>* members[] = {
      &out.time_s,          &out.altitude_m,      &out.longitude_deg,       &out.latitude_deg,
      &out.speed_m_s,       &out.flight_path_deg, &out.heading_deg,         &out.bank_deg,
      &out.bank_rate_deg_s, &out.heat_rate_W_m2,  &out.dynamic_pressure_Pa, &out.normal_load_g};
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
