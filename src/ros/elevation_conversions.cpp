#include "marsupial_explorer/ros/elevation_conversions.h"

#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/ros/conversions.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace me {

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
