#pragma once
// Trajectories in HDF5: the contract's trajectory group (equal-length 1-D
// datasets time_s, altitude_m, ..., normal_load_g, each with a `units`
// attribute). Used by `simulate --out`, `optimize --out`, the campaign store
// and `rerun`.

#include <string>

#include "core/h5/h5.h"
#include "core/plant/trajectory.h"

namespace corridor::io {

// Writes `trajectory` as a group at `path` under `location` (created, with
// intermediate groups). Throws h5::Error when the group exists already.
void WriteTrajectory(h5::Location& location, const std::string& path,
                     const plant::Trajectory& trajectory);

// Reads a trajectory group. Throws InputError naming the file and the dataset
// when a column is missing or of a different length, and h5::Error when one
// is not numeric (Dataset::ReadAsDouble).
plant::Trajectory ReadTrajectory(const h5::Location& location, const std::string& path);

}  // namespace corridor::io
