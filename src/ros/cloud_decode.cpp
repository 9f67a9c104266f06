#include "marsupial_explorer/ros/cloud_decode.h"

#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace me {

namespace {

using sensor_msgs::PointField;

/// Bytes of one element of a PointField datatype; 0 for an unknown code.
std::uint32_t datatypeBytes(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
    case PointField::UINT8:
      return 1;
    case PointField::INT16:
    case PointField::UINT16:
      return 2;
    case PointField::INT32:
    case PointField::UINT32:
    case PointField::FLOAT32:
      return 4;
    case PointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

/// Where a field is and how to read it; offset < 0 when the cloud has no such field.
struct FieldReader {
  std::int64_t offset = -1;
  std::uint8_t datatype = PointField::FLOAT32;

  double read(const std::uint8_t* point) const {
    const std::uint8_t* p = point + offset;
    auto as = [p](auto v) {
      std::memcpy(&v, p, sizeof v);
      return static_cast<double>(v);
    };
    switch (datatype) {
      case PointField::INT8:
        return as(std::int8_t{});
      case PointField::UINT8:
        return as(std::uint8_t{});
      case PointField::INT16:
        return as(std::int16_t{});
      case PointField::UINT16:
        return as(std::uint16_t{});
      case PointField::INT32:
        return as(std::int32_t{});
      case PointField::UINT32:
        return as(std::uint32_t{});
      case PointField::FLOAT32:
        return as(float{});
      default:
        return as(double{});
    }
  }
};

/// The reader of field `name`, or a reason it cannot be read. x, y, z must be floating point.
std::string findField(const sensor_msgs::PointCloud2& msg, const std::string& name, bool coordinate,
                      FieldReader* reader) {
  for (const PointField& f : msg.fields) {
    if (f.name != name) continue;
    const std::uint32_t bytes = datatypeBytes(f.datatype);
    if (bytes == 0) {
      return "field '" + name + "' has unknown datatype " + std::to_string(f.datatype);
    }
    if (coordinate && f.datatype != PointField::FLOAT32 && f.datatype != PointField::FLOAT64) {
      return "field '" + name + "' has datatype " + std::to_string(f.datatype) +
             ", not float32 (7) or float64 (8)";
    }
    // count 0 is read as 1; every element must lie inside the point.
    const std::uint64_t end =
        static_cast<std::uint64_t>(f.offset) +
        static_cast<std::uint64_t>(bytes) * std::max<std::uint32_t>(f.count, 1);
    if (end > msg.point_step) {
      return "field '" + name + "' (offset " + std::to_string(f.offset) + ", " +
             std::to_string(end - f.offset) + " bytes) lies beyond point_step " +
             std::to_string(msg.point_step);
    }
    reader->offset = f.offset;
    reader->datatype = f.datatype;
    return "";
  }
  return "";  // absent: offset stays -1
}

/// The reason the buffer's shape does not hold width x height points, or "".
std::string shapeError(const sensor_msgs::PointCloud2& msg) {
  if (msg.is_bigendian) return "big-endian data is not supported";
  const std::uint64_t row_bytes = static_cast<std::uint64_t>(msg.width) * msg.point_step;
  if (row_bytes > msg.row_step) {
    return "row_step " + std::to_string(msg.row_step) + " < width " + std::to_string(msg.width) +
           " x point_step " + std::to_string(msg.point_step);
  }
  const std::uint64_t need = static_cast<std::uint64_t>(msg.row_step) * msg.height;
  if (msg.data.size() != need) {
    return "data has " + std::to_string(msg.data.size()) + " bytes, row_step " +
           std::to_string(msg.row_step) + " x height " + std::to_string(msg.height) + " = " +
           std::to_string(need) + (msg.data.size() < need ? " (too short)" : " (too long)");
  }
  return "";
}

}  // namespace

DecodedCloud decodeCloud(const sensor_msgs::PointCloud2& msg,
                         const std::vector<CloudField>& extra) {
  DecodedCloud out;
  const auto refuse = [&](const std::string& why) {
    out = DecodedCloud{};
    out.error = why;
    return out;
  };
  if (std::string e = shapeError(msg); !e.empty()) return refuse(e);
  FieldReader xyz[3];
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (std::string e = findField(msg, names[i], true, &xyz[i]); !e.empty()) return refuse(e);
    if (xyz[i].offset < 0) return refuse(std::string("no field '") + names[i] + "'");
  }
  std::vector<FieldReader> readers(extra.size());
  for (std::size_t k = 0; k < extra.size(); ++k) {
    if (std::string e = findField(msg, extra[k].name, false, &readers[k]); !e.empty()) {
      return refuse(e);
    }
    if (extra[k].required && readers[k].offset < 0) {
      return refuse("no field '" + extra[k].name + "'");
    }
  }
  out.rows = msg.height;
  out.cols = msg.width;
  out.extra.resize(extra.size());
  // No point: nothing to read (and no rows to walk: width 0 with row_step 0 lets height be 2^32).
  if (msg.width == 0 || msg.height == 0) return out;
  const std::size_t n = static_cast<std::size_t>(msg.width) * msg.height;
  out.points.reserve(n);
  for (std::size_t k = 0; k < extra.size(); ++k) {
    if (readers[k].offset >= 0) out.extra[k].reserve(n);
  }
  for (std::uint32_t row = 0; row < msg.height; ++row) {
    const std::uint8_t* p = msg.data.data() + static_cast<std::size_t>(row) * msg.row_step;
    for (std::uint32_t col = 0; col < msg.width; ++col, p += msg.point_step) {
      // float64 beyond the float range becomes infinite here, and is dropped with the NaNs.
      const Vec3f q(static_cast<float>(xyz[0].read(p)), static_cast<float>(xyz[1].read(p)),
                    static_cast<float>(xyz[2].read(p)));
      if (!q.allFinite()) {
        ++out.nonfinite;
        continue;
      }
      out.points.push_back(q);
      for (std::size_t k = 0; k < extra.size(); ++k) {
        if (readers[k].offset >= 0) out.extra[k].push_back(static_cast<float>(readers[k].read(p)));
      }
    }
  }
  return out;
}

}  // namespace me
