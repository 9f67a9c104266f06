// A ROS-free reader for PointCloud2-style point buffers described by field descriptors: finds the
// x, y, z, intensity fields (float32) and copies them out. The same parser reads the real LiDAR
// bags and the simulated clouds. Pure; thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace me {

/// One field of a point (the sensor_msgs/PointField contents; datatype codes are the same).
struct PointFieldDesc {
  enum : std::uint8_t {
    kInt8 = 1,
    kUint8 = 2,
    kInt16 = 3,
    kUint16 = 4,
    kInt32 = 5,
    kUint32 = 6,
    kFloat32 = 7,
    kFloat64 = 8
  };
  std::string name;
  std::uint32_t offset = 0;  //!< bytes from the start of the point
  std::uint8_t datatype = kFloat32;
  std::uint32_t count = 1;
};

/// Shape of a point buffer (the sensor_msgs/PointCloud2 header fields).
struct PointCloudLayout {
  std::uint32_t width = 0, height = 1;
  std::uint32_t point_step = 0, row_step = 0;  //!< bytes
  bool is_bigendian = false;
  std::vector<PointFieldDesc> fields;
  /// The field with this name, or nullptr.
  const PointFieldDesc* find(const std::string& name) const;
};

struct XyziPoint {
  float x, y, z, intensity;
};

/// All points (row-major, NaNs kept). Throws std::invalid_argument naming the problem when x, y, z
/// or intensity is missing or not a single float32, a field overruns point_step, the data size does
/// not match row_step · height, or the buffer is big-endian.
std::vector<XyziPoint> readXyzi(const PointCloudLayout& layout, const std::uint8_t* data,
                                std::size_t size_bytes);

}  // namespace me
