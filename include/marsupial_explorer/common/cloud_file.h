// One loader for the point cloud files of the offline tools: PCD (ascii, binary,
// binary_compressed), PLY (ascii, binary little / big endian) and KITTI .bin (float32 x, y, z,
// intensity). The file is checked before anything is allocated: a regular, non-empty file, a
// header whose claims fit the file's size and the point limit, float x, y, z fields. Points with
// a non-finite or absurd coordinate are dropped and counted. Free functions, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace me {

/// Bounds applied while reading a cloud file.
struct CloudFileLimits {
  std::size_t max_points = 50'000'000;  //!< refuse a file that holds or claims more points, > 0
  double max_abs_coordinate_m = 1e6;    //!< drop a point with a larger |x|, |y| or |z| [m], > 0
};

/// The usable points of a cloud file, in the file's frame.
struct CloudFile {
  std::vector<Vec3f> points;          //!< finite, every |coordinate| <= max_abs_coordinate_m
  std::vector<float> intensity;       //!< one per point, or empty when the file has no intensity
  int rows = 1;                       //!< organised layout of the file (PCD HEIGHT), before drops
  int cols = 0;                       //!< points per row (PCD WIDTH), before drops
  std::size_t dropped_nonfinite = 0;  //!< points with a NaN or infinite coordinate
  std::size_t dropped_out_of_bounds = 0;  //!< points beyond max_abs_coordinate_m

  std::size_t dropped() const { return dropped_nonfinite + dropped_out_of_bounds; }
};

/// A file that is not a readable cloud; what() is "cloud '<path>': <reason>".
class CloudFileError : public std::runtime_error {
 public:
  CloudFileError(const std::string& path, const std::string& reason);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Reads `path` by its extension (.pcd, .ply, .bin; case-insensitive). Throws CloudFileError
/// for a missing path, a directory or other non-regular file, an empty file, an unknown
/// extension, a malformed or lying header, truncated data, more than max_points points, or no
/// float x, y, z fields.
CloudFile loadCloudFile(const std::string& path, const CloudFileLimits& limits = {});

}  // namespace me
