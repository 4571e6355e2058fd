#pragma once
// The copies of a mission's data files kept in Corridor's HDF5 files.
//
// A mission may name data files (CSV tables of aerodynamic coefficients, an
// angle-of-attack schedule, an atmosphere). Every HDF5 file that stores a
// mission's text (`mission_yaml`: campaign stores, `simulate --out` and
// `optimize --out` files) also stores those files in the group
// /mission_files, one string attribute per file: the attribute's name is the
// file's name as the mission gives it (`../vehicles/rlv/cl.csv`), its value
// the file's text. With them the mission can be rebuilt from the HDF5 file
// alone (mission::ParseMission's stored_files).

#include <map>
#include <string>

#include "core/h5/h5.h"

namespace corridor::io {

// Writes the group /mission_files (empty when the mission names no file).
void WriteMissionFiles(h5::File& file, const std::map<std::string, std::string>& files);
// Reads it back; a file without the group (written before it existed) has no
// copies. Throws h5::Error when the group cannot be read.
std::map<std::string, std::string> ReadMissionFiles(const h5::File& file);

}  // namespace corridor::io
