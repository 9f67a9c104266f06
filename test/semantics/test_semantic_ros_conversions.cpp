// semantic_fusion_node's message conversions, without a master: CameraInfo checks, image
// encodings, PointCloud2 in and out.
#include "marsupial_explorer/ros/semantic_conversions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace me {
namespace {

sensor_msgs::CameraInfo info() {
  sensor_msgs::CameraInfo m;
  m.width = 4;
  m.height = 2;
  m.K = {100, 0, 1.5, 0, 100, 0.5, 0, 0, 1};
  m.distortion_model = "Brown Conrady";  // the RealSense recorder's name; zero D is accepted
  m.D = {0, 0, 0, 0, 0};
  return m;
}

sensor_msgs::Image image(const std::string& encoding, int bytes_per_pixel) {
  sensor_msgs::Image m;
  m.width = 4;
  m.height = 2;
  m.encoding = encoding;
  m.step = 4 * bytes_per_pixel;
  m.data.assign(m.step * 2, 0);
  return m;
}

TEST(SemanticConversions, CameraInfoIsCheckedAndNamed) {
  const auto c = cameraConfigFromMsg(info());
  EXPECT_DOUBLE_EQ(c.fx, 100.0);
  EXPECT_DOUBLE_EQ(c.cx, 1.5);
  EXPECT_TRUE(c.distortion.empty());
  auto m = info();
  m.K[0] = 0.0;
  try {
    cameraConfigFromMsg(m);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("zero or invalid focal length"), std::string::npos);
  }
  m = info();
  m.D = {0.1, 0, 0, 0, 0};
  EXPECT_THROW(cameraConfigFromMsg(m), std::invalid_argument);  // unknown model with distortion
  m.distortion_model = "plumb_bob";
  EXPECT_EQ(cameraConfigFromMsg(m).distortion.size(), 5u);
}

TEST(SemanticConversions, ImagesByEncoding) {
  auto bgr = image("bgr8", 3);
  bgr.data[0] = 10;  // B of pixel 0
  bgr.data[2] = 30;  // R
  const cv::Mat rgb = rgbFromMsg(bgr);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0)[0], 30);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0)[2], 10);
  auto d16 = image("16UC1", 2);
  const std::uint16_t mm = 1234;
  std::memcpy(d16.data.data() + 2, &mm, 2);
  EXPECT_FLOAT_EQ(depthFromMsg(d16, 0.001).at<float>(0, 1), 1.234f);
  EXPECT_EQ(labelIdsFromMsg(image("mono16", 2)).type(), CV_16UC1);
  EXPECT_EQ(labelIdsFromMsg(image("mono8", 1)).type(), CV_8UC1);
  for (const auto& bad : {image("yuv422", 2), image("32FC1", 4)}) {
    try {
      rgbFromMsg(bad);
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("unknown encoding '" + bad.encoding + "'"),
                std::string::npos);
    }
  }
  EXPECT_THROW(depthFromMsg(image("rgb8", 3), 0.001), std::invalid_argument);
  auto short_data = image("rgb8", 3);
  short_data.data.resize(5);
  EXPECT_THROW(rgbFromMsg(short_data), std::invalid_argument);
}

TEST(SemanticConversions, CloudsInAndOut) {
  std::vector<SemanticPoint> pts(2);
  pts[0] = SemanticPoint{1, 2, 3, 4, 0.5f, 2};
  std_msgs::Header h;
  h.frame_id = "map";
  const sensor_msgs::PointCloud2 m = toMsg(pts, h);
  ASSERT_EQ(m.fields.size(), 6u);
  EXPECT_EQ(m.fields[4].name, "traversability");
  EXPECT_EQ(m.fields[5].name, "label");
  EXPECT_EQ(m.data[m.point_step + 20], kNoTerrainClass);
  const auto back = lidarPointsFromMsg(m);  // x y z intensity read back
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FLOAT_EQ(back[0].z, 3.f);
  EXPECT_FLOAT_EQ(back[0].intensity, 4.f);
  std::vector<SemanticPoint> with_nan = pts;
  with_nan.push_back(SemanticPoint{std::nanf(""), 0, 0, 7, 0.5f, 2});
  std::size_t nonfinite = 0;
  EXPECT_EQ(lidarPointsFromMsg(toMsg(with_nan, h), &nonfinite).size(), 2u);  // NaN dropped
  EXPECT_EQ(nonfinite, 1u);
  sensor_msgs::PointCloud2 no_z = m;
  no_z.fields.erase(no_z.fields.begin() + 2);
  EXPECT_THROW(lidarPointsFromMsg(no_z), std::invalid_argument);
  sensor_msgs::PointCloud2 truncated = m;
  truncated.data.resize(10);
  EXPECT_THROW(lidarPointsFromMsg(truncated), std::invalid_argument);
}

}  // namespace
}  // namespace me
