// The elevation node's message conversions, without a roscore: PointCloud2 → points through the
// shared decoder (NaN counted, malformed clouds refused), T^g → OccupancyGrid values, the
// T^g-coloured elevation cloud.
#include "marsupial_explorer/ros/cloud_decode.h"
#include "marsupial_explorer/ros/elevation_conversions.h"

#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace me {
namespace {

sensor_msgs::PointCloud2 makeCloud(const std::vector<Vec3f>& pts) {
  sensor_msgs::PointCloud2 c;
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2Fields(
      4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
      sensor_msgs::PointField::FLOAT32, "intensity", 1, sensor_msgs::PointField::FLOAT32);
  mod.resize(pts.size());
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (const Vec3f& p : pts) {
    *x = p.x();
    *y = p.y();
    *z = p.z();
    ++x, ++y, ++z;
  }
  return c;
}

TEST(ElevationConversions, TheNodesDecoderCountsNaNAndRefusesMalformedClouds) {
  // A cloud as PointCloud2Modifier lays it out, through the decoder the node uses.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto cloud = makeCloud({Vec3f(1, 2, 3), Vec3f(nan, 0, 0), Vec3f(-1, -2, -3)});
  const DecodedCloud pts = decodeCloud(cloud);
  ASSERT_TRUE(pts.ok()) << pts.error;
  EXPECT_EQ(pts.points, (std::vector<Vec3f>{Vec3f(1, 2, 3), Vec3f(-1, -2, -3)}));
  EXPECT_EQ(pts.nonfinite, 1u);

  auto no_z = cloud;
  no_z.fields[2].name = "w";
  EXPECT_EQ(decodeCloud(no_z).error, "no field 'z'");
  auto truncated = cloud;
  truncated.data.resize(truncated.data.size() - 1);
  EXPECT_NE(decodeCloud(truncated).error.find("too short"), std::string::npos);
  auto longer = cloud;
  longer.data.resize(longer.data.size() + 16);
  EXPECT_NE(decodeCloud(longer).error.find("too long"), std::string::npos);
  auto tiny_step = cloud;
  tiny_step.point_step = 8;
  EXPECT_FALSE(decodeCloud(tiny_step).ok());
}

TEST(ElevationConversions, OccupancyIsRiskInPercentAndMinusOneForUnknown) {
  EXPECT_EQ(occupancyFromTraversability(kUnknownF), -1);
  EXPECT_EQ(occupancyFromTraversability(1.0f), 0);
  EXPECT_EQ(occupancyFromTraversability(0.0f), 100);
  EXPECT_EQ(occupancyFromTraversability(0.75f), 25);
  TraversabilityGrid g;
  g.header.frame_id = "odom";
  g.geometry = GridGeometry{Vec2d(-1.0, 2.0), 0.5, 3, 2};
  g.allocate();
  g.elevation = {0.f, 0.1f, kUnknownF, 0.f, 0.f, 0.f};
  g.traversability = {1.f, 0.5f, kUnknownF, 0.f, kUnknownF, 0.9f};
  const auto occ = toOccupancyGrid(g);
  EXPECT_EQ(occ.header.frame_id, "odom");
  EXPECT_EQ(occ.info.width, 3u);
  EXPECT_EQ(occ.info.height, 2u);
  EXPECT_FLOAT_EQ(occ.info.resolution, 0.5f);
  EXPECT_DOUBLE_EQ(occ.info.origin.position.x, -1.0);
  EXPECT_EQ(occ.data, (std::vector<std::int8_t>{0, 50, -1, 100, -1, 10}));

  const auto cloud = toElevationCloud(g);
  EXPECT_EQ(cloud.width, 5u);  // cells with a height
  sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), z(cloud, "z"),
      t(cloud, "traversability");
  sensor_msgs::PointCloud2ConstIterator<float> rgb(cloud, "rgb");
  EXPECT_FLOAT_EQ(*x, -0.75f);  // centre of cell (0, 0)
  EXPECT_FLOAT_EQ(*t, 1.0f);
  std::uint32_t packed;
  std::memcpy(&packed, &*rgb, 4);
  EXPECT_GT((packed >> 8) & 0xff, (packed >> 16) & 0xff);  // T^g = 1 is green, not red
  ++x, ++z, ++t;
  EXPECT_FLOAT_EQ(*z, 0.1f);
}

}  // namespace
}  // namespace me
