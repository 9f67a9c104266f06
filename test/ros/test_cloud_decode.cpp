// decodeCloud(): a valid cloud comes back exactly (float32 and float64, organised, padded rows,
// extra fields of other types); NaN points are dropped and counted; every malformed shape or
// field layout is refused with a reason before a byte is read.
#include "marsupial_explorer/ros/cloud_decode.h"

#include <gtest/gtest.h>
#include <sensor_msgs/PointField.h>

#include <chrono>
#include <cstring>
#include <limits>
#include <random>

namespace me {
namespace {

using sensor_msgs::PointField;

PointField field(const std::string& name, std::uint32_t offset, std::uint8_t datatype) {
  PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = datatype;
  f.count = 1;
  return f;
}

/// x y z intensity (float32) and ring (uint16) at offsets 0 4 8 12 16, point_step 20; `pad`
/// bytes at the end of each of `rows` rows.
sensor_msgs::PointCloud2 makeCloud(const std::vector<Vec3f>& pts, std::uint32_t rows = 1,
                                   std::uint32_t pad = 0) {
  sensor_msgs::PointCloud2 m;
  m.height = rows;
  m.width = static_cast<std::uint32_t>(pts.size()) / rows;
  m.fields = {field("x", 0, PointField::FLOAT32), field("y", 4, PointField::FLOAT32),
              field("z", 8, PointField::FLOAT32), field("intensity", 12, PointField::FLOAT32),
              field("ring", 16, PointField::UINT16)};
  m.point_step = 20;
  m.row_step = m.width * m.point_step + pad;
  m.data.assign(static_cast<std::size_t>(m.row_step) * m.height, 0xab);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::uint8_t* p = m.data.data() + (i / m.width) * m.row_step + (i % m.width) * m.point_step;
    const float v[4] = {pts[i].x(), pts[i].y(), pts[i].z(), 0.5f * static_cast<float>(i)};
    std::memcpy(p, v, sizeof v);
    const std::uint16_t ring = static_cast<std::uint16_t>(i % m.width);
    std::memcpy(p + 16, &ring, 2);
  }
  return m;
}

const std::vector<Vec3f> kPoints = {{1.5f, -2.f, 3.25f}, {0.f, 0.f, 0.f}, {-7.f, 8.f, 9.f},
                                    {1e5f, -1e-3f, 2.f}, {4.f, 5.f, 6.f}, {-1.f, -1.f, -1.f}};

TEST(CloudDecode, ValidCloudRoundTripsExactlyWithItsExtraFields) {
  const auto c = decodeCloud(makeCloud(kPoints, 2, 4),
                             {{"intensity", true}, {"ring", false}, {"class", false}});
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_EQ(c.rows, 2u);
  EXPECT_EQ(c.cols, 3u);
  EXPECT_EQ(c.points, kPoints);
  EXPECT_EQ(c.nonfinite, 0u);
  ASSERT_EQ(c.extra.size(), 3u);
  EXPECT_EQ(c.extra[0], (std::vector<float>{0.f, 0.5f, 1.f, 1.5f, 2.f, 2.5f}));
  EXPECT_EQ(c.extra[1], (std::vector<float>{0, 1, 2, 0, 1, 2}));
  EXPECT_TRUE(c.extra[2].empty());  // optional and absent
}

TEST(CloudDecode, Float64CoordinatesAreRead) {
  sensor_msgs::PointCloud2 m;
  m.height = 1;
  m.width = 2;
  m.fields = {field("x", 0, PointField::FLOAT64), field("y", 8, PointField::FLOAT64),
              field("z", 16, PointField::FLOAT64)};
  m.point_step = 24;
  m.row_step = 48;
  const double v[6] = {1.25, -2.5, 3.0, 1e300, 0.0, 0.0};  // 1e300 is no float: dropped
  m.data.resize(48);
  std::memcpy(m.data.data(), v, sizeof v);
  const auto c = decodeCloud(m);
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_EQ(c.points, (std::vector<Vec3f>{{1.25f, -2.5f, 3.f}}));
  EXPECT_EQ(c.nonfinite, 1u);
}

TEST(CloudDecode, NonFinitePointsAreDroppedAndCounted) {
  std::vector<Vec3f> pts = kPoints;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pts[1] = Vec3f(nan, nan, nan);
  pts[4] = Vec3f(0.f, std::numeric_limits<float>::infinity(), 0.f);
  const auto c = decodeCloud(makeCloud(pts), {{"intensity", false}});
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_EQ(c.points, (std::vector<Vec3f>{kPoints[0], kPoints[2], kPoints[3], kPoints[5]}));
  EXPECT_EQ(c.extra[0], (std::vector<float>{0.f, 1.f, 1.5f, 2.5f}));  // kept points only
  EXPECT_EQ(c.nonfinite, 2u);
}

std::string errorOf(const sensor_msgs::PointCloud2& m, const std::vector<CloudField>& extra = {}) {
  const DecodedCloud c = decodeCloud(m, extra);
  EXPECT_TRUE(c.points.empty());
  return c.error;
}

TEST(CloudDecode, ShortAndLongDataAreRefused) {
  auto m = makeCloud(kPoints);
  m.data.resize(m.data.size() - 1);
  EXPECT_EQ(errorOf(m), "data has 119 bytes, row_step 120 x height 1 = 120 (too short)");
  m = makeCloud(kPoints);
  m.data.clear();  // the graph_handoff crash: width x height points, no bytes
  EXPECT_NE(errorOf(m).find("(too short)"), std::string::npos);
  m = makeCloud(kPoints);
  m.data.resize(m.data.size() + 20);
  EXPECT_EQ(errorOf(m), "data has 140 bytes, row_step 120 x height 1 = 120 (too long)");
  m = makeCloud(kPoints);
  m.height = 0xffffffffu;  // row_step x height overflows 32 bits: still refused, no allocation
  EXPECT_NE(errorOf(m).find("(too short)"), std::string::npos);
  m = makeCloud(kPoints);
  m.row_step = 100;
  EXPECT_EQ(errorOf(m), "row_step 100 < width 6 x point_step 20");
  m = makeCloud(kPoints);
  m.is_bigendian = true;
  EXPECT_NE(errorOf(m).find("big-endian"), std::string::npos);
}

TEST(CloudDecode, MissingOrWrongFieldsAreRefused) {
  auto m = makeCloud(kPoints);
  m.fields[2].name = "w";
  EXPECT_EQ(errorOf(m), "no field 'z'");
  m = makeCloud(kPoints);
  EXPECT_EQ(errorOf(m, {{"traversability", true}}), "no field 'traversability'");
  m = makeCloud(kPoints);
  m.fields[0].datatype = PointField::UINT32;
  EXPECT_EQ(errorOf(m), "field 'x' has datatype 6, not float32 (7) or float64 (8)");
  m = makeCloud(kPoints);
  m.fields[1].datatype = 42;
  EXPECT_EQ(errorOf(m), "field 'y' has unknown datatype 42");
  m = makeCloud(kPoints);
  m.fields[2].datatype = PointField::FLOAT64;  // 8 bytes from offset 8: still inside 20
  EXPECT_TRUE(decodeCloud(m).ok());
  m.fields[2].offset = 16;
  EXPECT_EQ(errorOf(m), "field 'z' (offset 16, 8 bytes) lies beyond point_step 20");
  m = makeCloud(kPoints);
  m.fields[3].offset = 1000000;
  EXPECT_EQ(errorOf(m, {{"intensity", false}}),
            "field 'intensity' (offset 1000000, 4 bytes) lies beyond point_step 20");
  m = makeCloud(kPoints);
  m.fields[4].count = 3;  // 3 x uint16 from offset 16
  EXPECT_NE(errorOf(m, {{"ring", false}}).find("lies beyond point_step"), std::string::npos);
  m = makeCloud(kPoints);
  m.point_step = 8;
  m.row_step = 8 * m.width;
  m.data.resize(m.row_step);
  EXPECT_EQ(errorOf(m), "field 'z' (offset 8, 4 bytes) lies beyond point_step 8");
}

TEST(CloudDecode, AnEmptyCloudIsValidAndEmpty) {
  const auto c = decodeCloud(makeCloud({}));
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_TRUE(c.points.empty());
  EXPECT_EQ(c.nonfinite, 0u);
}

// Seeded mutations of a valid cloud's shape, fields and data size: each is decoded or refused,
// never a crash; a decoded one accounts for every point.
// Found by fuzz_cloud_decode (docs/fuzzing.md): width 0 and row_step 0 make any height consistent
// with empty data, and the decoder walked all 2.6e9 rows of no points (a timeout of the fuzzer,
// seconds of a node's callback). A cloud without points is decoded at once.
TEST(CloudDecode, NoPointsInBillionsOfRowsIsDecodedAtOnce) {
  sensor_msgs::PointCloud2 m = makeCloud({});
  m.width = 0;
  m.height = 0x9f000000u;
  m.point_step = 0x28000000u;
  m.row_step = 0;
  m.data.clear();
  const auto t0 = std::chrono::steady_clock::now();
  const DecodedCloud c = decodeCloud(m, {{"intensity", true}});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.01);
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_TRUE(c.points.empty());
  EXPECT_EQ(c.rows, 0x9f000000u);
  EXPECT_EQ(c.cols, 0u);
  ASSERT_EQ(c.extra.size(), 1u);  // one (empty) column per extra field, as for any cloud
  EXPECT_TRUE(c.extra[0].empty());
}

TEST(CloudDecode, MutatedCloudsAreDecodedOrRefused) {
  std::mt19937 rng(21);
  const auto pick = [&](std::uint32_t a, std::uint32_t b) { return a + rng() % (b - a + 1); };
  std::size_t ok = 0, refused = 0;
  for (int i = 0; i < 2000; ++i) {
    auto m = makeCloud(kPoints, 2);
    switch (rng() % 6) {
      case 0:
        m.width = pick(0, 10), m.height = pick(0, 4);
        break;
      case 1:
        m.point_step = pick(0, 40);
        break;
      case 2:
        m.row_step = pick(0, 200);
        break;
      case 3:
        m.fields[rng() % m.fields.size()].offset = pick(0, 24);
        break;
      case 4:
        m.fields[rng() % m.fields.size()].datatype = static_cast<std::uint8_t>(pick(0, 9));
        break;
      default:
        m.data.resize(pick(0, 200));
    }
    const auto c = decodeCloud(m, {{"intensity", false}, {"ring", false}});
    if (!c.ok()) {
      ++refused;
      continue;
    }
    ++ok;
    EXPECT_EQ(c.points.size() + c.nonfinite, std::size_t(m.width) * m.height);
  }
  EXPECT_GT(ok, 0u);
  EXPECT_GT(refused, 0u);
}

}  // namespace
}  // namespace me
