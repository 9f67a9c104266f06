// Point cloud files of semantic_project: any cloud file in (common/cloud_file.h: PCD, PLY, KITTI
// .bin), PCD out with fields x y z intensity traversability (float32) label (uint8). Throws
// std::runtime_error naming the file on a bad one. Pure functions, thread-safe.
#pragma once

#include "marsupial_explorer/semantics/semantic_projector.h"

#include <cstddef>
#include <string>
#include <vector>

namespace me {

/// x, y, z and intensity (0 when the file has none) of the usable points of a cloud file;
/// `dropped` counts the non-finite and out-of-bounds ones. Throws CloudFileError.
std::vector<PointXyzi> loadLidarCloud(const std::string& path, std::size_t* dropped = nullptr);
/// Binary PCD v0.7.
void saveSemanticPcd(const std::string& path, const std::vector<SemanticPoint>& points);

}  // namespace me
