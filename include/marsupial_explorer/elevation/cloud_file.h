// Reading point clouds from PCD or PLY files (x, y, z only) for the offline tool and tests.
// Free function, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <string>
#include <vector>

namespace me {

/// The cloud's points (NaN points kept, to be counted by the map). Throws std::runtime_error
/// for a missing or unreadable file or an unknown extension.
std::vector<Vec3f> loadCloudXyz(const std::string& path);

}  // namespace me
