// The body of the cloud file harnesses (pcd.cpp, ply.cpp, kitti_bin.cpp): the input is written
// to a scratch file with the format's extension and read by loadCloudFile (common/cloud_file.h),
// the one loader of the offline tools. It must return a cloud or throw CloudFileError; a
// returned cloud must hold only finite points within the limit, one intensity per point or none.
#pragma once

#include "fuzz_util.h"
#include "marsupial_explorer/common/cloud_file.h"

#include <cmath>

namespace me_fuzz {

inline int fuzzCloudFile(const char* extension, const std::uint8_t* data, std::size_t size) {
  static const std::string& path = scratchPath(extension);
  static ScratchRemover remover{path};
  writeScratch(path, data, size);
  me::CloudFileLimits limits;  // the tools' defaults
  me::CloudFile cloud;
  try {
    cloud = me::loadCloudFile(path, limits);
  } catch (const me::CloudFileError& e) {
    ME_FUZZ_CHECK(std::string(e.what()).find(path) != std::string::npos);  // names the file
    return 0;
  }
  ME_FUZZ_CHECK(size > 0);
  ME_FUZZ_CHECK(cloud.intensity.empty() || cloud.intensity.size() == cloud.points.size());
  ME_FUZZ_CHECK(cloud.points.size() <= limits.max_points);
  for (const me::Vec3f& p : cloud.points) {
    ME_FUZZ_CHECK(p.allFinite() && p.cwiseAbs().maxCoeff() <= limits.max_abs_coordinate_m);
  }
  return 0;
}

}  // namespace me_fuzz
