// The one decoder of sensor_msgs/PointCloud2 for every node and tool: checks the buffer's shape
// (data.size() == row_step · height, width · point_step <= row_step, little-endian) and the
// fields it reads (x, y, z float32 or float64; extra fields of any numeric type; each inside
// point_step) before touching a byte, then copies out the points with a finite x, y, z and
// counts the others. Pure function, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <sensor_msgs/PointCloud2.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace me {

/// A field read besides x, y, z (e.g. intensity, traversability, ring, class), as float.
struct CloudField {
  std::string name;
  bool required = false;  //!< refuse a cloud without it; else its values are left empty
};

/// What decodeCloud() found. On a refused cloud only `error` is set.
struct DecodedCloud {
  std::vector<Vec3f> points;  //!< x, y, z of every point with all three finite, row-major
  /// extra[k][i]: field k of decodeCloud's `extra` at points[i]; empty when that field is absent.
  std::vector<std::vector<float>> extra;
  std::uint32_t rows = 0, cols = 0;  //!< height and width of the message
  std::size_t nonfinite = 0;         //!< points dropped for a NaN or infinite x, y or z
  std::string error;                 //!< why the whole cloud was refused; empty when decoded

  bool ok() const { return error.empty(); }
};

/// Decodes `msg`; a malformed cloud is refused with a reason naming the field or size at fault
/// (the data shorter or longer than row_step · height, a missing x/y/z or required field, a
/// field of another type or beyond point_step, big-endian data).
DecodedCloud decodeCloud(const sensor_msgs::PointCloud2& msg,
                         const std::vector<CloudField>& extra = {});

}  // namespace me
