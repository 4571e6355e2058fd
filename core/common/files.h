#pragma once
// Small file-system and time helpers shared by every command that writes.

#include <string>

namespace corridor {

// Checks that `path` can be created: its directory exists and is writable and
// `path` itself is not a directory. Throws InputError(source "command line",
// field `field`) otherwise, before any work is done.
void CheckWritableOutputPath(const std::string& path, const std::string& field);

// The current UTC time in ISO 8601 ("2026-12-12T05:40:00Z").
std::string UtcNow();

}  // namespace corridor
