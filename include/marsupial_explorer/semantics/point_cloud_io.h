// Point cloud files of the offline tools: KITTI .bin (float32 x, y, z, intensity) and PCD in,
// PCD out with fields x y z intensity traversability (float32) label (uint8). Throws
// std::runtime_error naming the file on a bad one. Pure functions, thread-safe.
#pragma once

#include "marsupial_explorer/semantics/semantic_projector.h"

#include <string>
#include <vector>

namespace me {

std::vector<PointXyzi> loadKittiBin(const std::string& path);
/// Any PCD with x, y, z (intensity optional, else 0); NaN points are dropped.
std::vector<PointXyzi> loadPcd(const std::string& path);
/// .bin → KITTI, .pcd → PCD, anything else throws.
std::vector<PointXyzi> loadCloud(const std::string& path);
/// Binary PCD v0.7.
void saveSemanticPcd(const std::string& path, const std::vector<SemanticPoint>& points);

}  // namespace me
