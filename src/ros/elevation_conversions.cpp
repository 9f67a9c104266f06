#include "marsupial_explorer/ros/elevation_conversions.h"

#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/ros/conversions.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace me {

namespace {

std::uint32_t floatFieldOffset(const sensor_msgs::PointCloud2& cloud, const char* name) {
  for (const auto& f : cloud.fields) {
    if (f.name != name) continue;
    if (f.datatype != sensor_msgs::PointField::FLOAT32) {
      throw std::invalid_argument(std::string("PointCloud2 field '") + name + "' is not float32");
    }
    return f.offset;
  }
  throw std::invalid_argument(std::string("PointCloud2 has no field '") + name + "'");
}

}  // namespace

std::vector<Vec3f> pointsFromCloud(const sensor_msgs::PointCloud2& cloud) {
  const std::uint32_t ox = floatFieldOffset(cloud, "x");
  const std::uint32_t oy = floatFieldOffset(cloud, "y");
  const std::uint32_t oz = floatFieldOffset(cloud, "z");
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  const std::size_t step = cloud.point_step;
  if (cloud.is_bigendian) throw std::invalid_argument("PointCloud2 is big-endian");
  if (step < 12 || std::max({ox, oy, oz}) + 4 > step) {
    throw std::invalid_argument("PointCloud2 point_step too small for its fields");
  }
  if (cloud.height > 0 && cloud.row_step < cloud.width * step) {
    throw std::invalid_argument("PointCloud2 row_step too small");
  }
  if (cloud.data.size() < static_cast<std::size_t>(cloud.row_step) * cloud.height) {
    throw std::invalid_argument("PointCloud2 data shorter than row_step · height");
  }
  std::vector<Vec3f> points;
  points.reserve(n);
  for (std::uint32_t row = 0; row < cloud.height; ++row) {
    const std::uint8_t* p = cloud.data.data() + static_cast<std::size_t>(row) * cloud.row_step;
    for (std::uint32_t i = 0; i < cloud.width; ++i, p += step) {
      float x, y, z;
      std::memcpy(&x, p + ox, 4);
      std::memcpy(&y, p + oy, 4);
      std::memcpy(&z, p + oz, 4);
      points.emplace_back(x, y, z);
    }
  }
  return points;
}

std::int8_t occupancyFromTraversability(float t) {
  if (std::isnan(t)) return -1;
  return static_cast<std::int8_t>(std::lround(100.0 * (1.0 - std::clamp(t, 0.f, 1.f))));
}

nav_msgs::OccupancyGrid toOccupancyGrid(const TraversabilityGrid& g) {
  nav_msgs::OccupancyGrid m;
  m.header = toMsg(g.header);
  m.info.map_load_time = m.header.stamp;
  m.info.resolution = static_cast<float>(g.geometry.resolution_m);
  m.info.width = static_cast<std::uint32_t>(g.geometry.size_x);
  m.info.height = static_cast<std::uint32_t>(g.geometry.size_y);
  m.info.origin.position.x = g.geometry.origin_m.x();
  m.info.origin.position.y = g.geometry.origin_m.y();
  m.info.origin.position.z = g.origin_z_m;
  m.info.origin.orientation.w = 1.0;
  m.data.resize(g.traversability.size());
  std::transform(g.traversability.begin(), g.traversability.end(), m.data.begin(),
                 occupancyFromTraversability);
  return m;
}

sensor_msgs::PointCloud2 toElevationCloud(const TraversabilityGrid& g) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header = toMsg(g.header);
  std::size_t known = 0;
  for (float h : g.elevation) known += !std::isnan(h);
  sensor_msgs::PointCloud2Modifier mod(cloud);
  mod.setPointCloud2Fields(
      5, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
      sensor_msgs::PointField::FLOAT32, "rgb", 1, sensor_msgs::PointField::FLOAT32,
      "traversability", 1, sensor_msgs::PointField::FLOAT32);
  mod.resize(known);
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  sensor_msgs::PointCloud2Iterator<float> rgb(cloud, "rgb"), t(cloud, "traversability");
  for (int iy = 0; iy < g.geometry.size_y; ++iy) {
    for (int ix = 0; ix < g.geometry.size_x; ++ix) {
      const std::size_t i = g.index(ix, iy);
      if (std::isnan(g.elevation[i])) continue;
      const Vec2d c = g.geometry.cellCenter(ix, iy);
      *x = static_cast<float>(c.x());
      *y = static_cast<float>(c.y());
      *z = static_cast<float>(g.origin_z_m + g.elevation[i]);
      const Rgb col = traversabilityColor(g.traversability[i]);
      const std::uint32_t packed = (static_cast<std::uint32_t>(std::lround(col.r * 255)) << 16) |
                                   (static_cast<std::uint32_t>(std::lround(col.g * 255)) << 8) |
                                   static_cast<std::uint32_t>(std::lround(col.b * 255));
      std::memcpy(&*rgb, &packed, 4);
      *t = g.traversability[i];
      ++x, ++y, ++z, ++rgb, ++t;
    }
  }
  return cloud;
}

}  // namespace me
