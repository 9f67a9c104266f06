#include "marsupial_explorer/sim/point_cloud_fields.h"

#include <cstring>
#include <stdexcept>

namespace me {

const PointFieldDesc* PointCloudLayout::find(const std::string& name) const {
  for (const PointFieldDesc& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::vector<XyziPoint> readXyzi(const PointCloudLayout& layout, const std::uint8_t* data,
                                std::size_t size_bytes) {
  if (layout.is_bigendian) throw std::invalid_argument("point cloud: big-endian data");
  if (layout.row_step < static_cast<std::uint64_t>(layout.width) * layout.point_step) {
    throw std::invalid_argument("point cloud: row_step < width * point_step");
  }
  if (static_cast<std::uint64_t>(layout.row_step) * layout.height != size_bytes) {
    throw std::invalid_argument("point cloud: data size " + std::to_string(size_bytes) +
                                " != row_step * height");
  }
  std::uint32_t offsets[4];
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (int i = 0; i < 4; ++i) {
    const PointFieldDesc* f = layout.find(names[i]);
    if (!f) throw std::invalid_argument(std::string("point cloud: no field '") + names[i] + "'");
    if (f->datatype != PointFieldDesc::kFloat32 || f->count != 1) {
      throw std::invalid_argument(std::string("point cloud: field '") + names[i] +
                                  "' is not one float32");
    }
    if (f->offset + 4 > layout.point_step) {
      throw std::invalid_argument(std::string("point cloud: field '") + names[i] +
                                  "' overruns point_step");
    }
    offsets[i] = f->offset;
  }
  std::vector<XyziPoint> out;
  out.reserve(static_cast<std::size_t>(layout.width) * layout.height);
  for (std::uint32_t r = 0; r < layout.height; ++r) {
    const std::uint8_t* row = data + static_cast<std::size_t>(r) * layout.row_step;
    for (std::uint32_t c = 0; c < layout.width; ++c) {
      const std::uint8_t* p = row + static_cast<std::size_t>(c) * layout.point_step;
      float v[4];
      for (int i = 0; i < 4; ++i) std::memcpy(&v[i], p + offsets[i], sizeof(float));
      out.push_back({v[0], v[1], v[2], v[3]});
    }
  }
  return out;
}

}  // namespace me
