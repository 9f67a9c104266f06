// Projection (paper eq. 3) of synthetic points with known pixels, with and without distortion;
// occlusion against the depth image; points outside the image keep NaN.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/semantics/semantic_projector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace me {
namespace {

CameraModel::Config cameraConfig(bool distorted) {
  CameraModel::Config c;
  c.width = 640;
  c.height = 480;
  c.fx = 613.2;
  c.fy = 613.4;
  c.cx = 319.9;
  c.cy = 239.2;
  c.distortion_model = "plumb_bob";
  c.distortion = distorted ? std::vector<double>{-0.28, 0.09, 0.001, -0.0005, -0.012}
                           : std::vector<double>{0, 0, 0, 0, 0};
  return c;
}

// T_C_L: LiDAR x forward, z up → optical z forward, y down; LiDAR 10 cm above, 5 cm behind.
Transform cameraFromLidar() {
  Mat3d R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Transform T = Transform::Identity();
  T.linear() = R;
  T.translation() = R * Vec3d(-0.05, 0.0, 0.10) * -1.0;
  return T;
}

SemanticFrame uniformFrame(const CameraModel& cam, float t, std::uint8_t label, float depth) {
  SemanticFrame f;
  f.traversability = cv::Mat(cam.height(), cam.width(), CV_32FC1, cv::Scalar(t));
  f.labels = cv::Mat(cam.height(), cam.width(), CV_8UC1, cv::Scalar(label));
  if (depth > 0) f.depth_m = cv::Mat(cam.height(), cam.width(), CV_32FC1, cv::Scalar(depth));
  return f;
}

class Projection : public ::testing::TestWithParam<bool> {};

TEST_P(Projection, KnownPixelsReprojectWithinHalfAPixel) {
  const CameraModel cam(cameraConfig(GetParam()));
  const Transform T_C_L = cameraFromLidar();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(5, 634), v(5, 474), d(0.5, 30);
  double max_err = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2d uv(u(rng), v(rng));
    const Vec3d p_C = cam.unproject(uv) * d(rng);  // a point on the pixel's ray
    const Vec3d p_L = T_C_L.inverse() * p_C;
    Vec2d got;
    ASSERT_TRUE(cam.project(T_C_L * p_L, &got));
    max_err = std::max(max_err, (got - uv).norm());
  }
  EXPECT_LT(max_err, 0.5);
  EXPECT_EQ(cam.hasDistortion(), GetParam());
}

TEST_P(Projection, PointsGetThePixelValueAndWorldCoordinates) {
  const CameraModel cam(cameraConfig(GetParam()));
  const Transform T_C_L = cameraFromLidar();
  const Transform T_W_L = makeTransformXyzYaw(10.0, -2.0, 0.5, 0.3);
  SemanticFrame frame = uniformFrame(cam, 0.5f, 2, 0.0f);
  frame.traversability.at<float>(100, 200) = 0.9f;
  frame.labels.at<std::uint8_t>(100, 200) = 3;
  const Vec3d p_C = cam.unproject(Vec2d(200.2, 99.8)) * 4.0;
  std::vector<PointXyzi> in;
  const Vec3d p_L = T_C_L.inverse() * p_C;
  in.push_back({float(p_L.x()), float(p_L.y()), float(p_L.z()), 7.f});
  in.push_back({-5.f, 0.f, 0.f, 1.f});  // behind the camera
  in.push_back({5.f, 50.f, 0.f, 1.f});  // far to the left, outside the image
  in.push_back({NAN, 0.f, 0.f, 1.f});   // invalid
  const SemanticProjector projector{SemanticProjector::Config{}};
  std::vector<SemanticPoint> out;
  const ProjectionStats s = projector.project(in, T_C_L, T_W_L, cam, frame, &out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(s.points, 4u);
  EXPECT_EQ(s.in_image, 1u);
  EXPECT_EQ(s.labelled, 1u);
  EXPECT_FLOAT_EQ(out[0].traversability, 0.9f);
  EXPECT_EQ(out[0].label, 3);
  EXPECT_FLOAT_EQ(out[0].intensity, 7.f);
  const Vec3d p_W = T_W_L * p_L;
  EXPECT_NEAR(out[0].x, p_W.x(), 1e-4);
  EXPECT_NEAR(out[0].y, p_W.y(), 1e-4);
  EXPECT_NEAR(out[0].z, p_W.z(), 1e-4);
  for (int i = 1; i < 4; ++i) {
    EXPECT_TRUE(std::isnan(out[i].traversability)) << i;
    EXPECT_EQ(out[i].label, kNoTerrainClass) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutDistortion, Projection, ::testing::Bool());

TEST(SemanticProjector, OccludedPointsGetNoLabel) {
  const CameraModel cam(cameraConfig(true));
  const Transform T_C_L = cameraFromLidar();
  const SemanticFrame frame = uniformFrame(cam, 0.8f, 3, 3.0f);  // a wall 3 m ahead
  SemanticProjector::Config config;
  config.occlusion_tolerance_m = 0.1;
  config.occlusion_tolerance_rel = 0.0;
  const SemanticProjector projector(config);
  std::vector<PointXyzi> in;
  for (double depth : {1.0, 2.95, 3.05, 3.2, 6.0}) {
    const Vec3d p_L = T_C_L.inverse() * (cam.unproject(Vec2d(320, 240)) * depth);
    in.push_back({float(p_L.x()), float(p_L.y()), float(p_L.z()), 0.f});
  }
  std::vector<SemanticPoint> out;
  const ProjectionStats s = projector.project(in, T_C_L, Transform::Identity(), cam, frame, &out);
  EXPECT_EQ(s.in_image, 5u);
  EXPECT_EQ(s.occluded, 2u);
  EXPECT_EQ(s.labelled, 3u);
  EXPECT_EQ(out[0].label, 3);
  EXPECT_EQ(out[1].label, 3);
  EXPECT_EQ(out[2].label, 3);  // within the tolerance
  EXPECT_EQ(out[3].label, kNoTerrainClass);
  EXPECT_TRUE(std::isnan(out[3].traversability));
  EXPECT_EQ(out[4].label, kNoTerrainClass);
}

TEST(SemanticProjector, MissingDepthFollowsTheConfig) {
  const CameraModel cam(cameraConfig(false));
  SemanticFrame frame = uniformFrame(cam, 0.8f, 3, 0.0f);
  frame.depth_m = cv::Mat::zeros(cam.height(), cam.width(), CV_32FC1);  // no returns at all
  const std::vector<PointXyzi> in = {{0.f, 0.f, 5.f, 0.f}};             // on the optical axis
  std::vector<SemanticPoint> out;
  SemanticProjector::Config config;
  EXPECT_EQ(SemanticProjector(config)
                .project(in, Transform::Identity(), Transform::Identity(), cam, frame, &out)
                .labelled,
            1u);
  config.occlusion_without_depth = false;
  EXPECT_EQ(SemanticProjector(config)
                .project(in, Transform::Identity(), Transform::Identity(), cam, frame, &out)
                .occluded,
            1u);
}

TEST(CameraModel, RefusesBadIntrinsics) {
  CameraModel::Config c = cameraConfig(false);
  c.fx = 0.0;
  EXPECT_THROW(CameraModel{c}, ConfigError);
  c = cameraConfig(false);
  c.distortion_model = "fisheye";
  EXPECT_THROW(CameraModel{c}, ConfigError);
  c = cameraConfig(false);
  c.distortion = {0.1, 0.2};
  EXPECT_THROW(CameraModel{c}, ConfigError);
}

}  // namespace
}  // namespace me
