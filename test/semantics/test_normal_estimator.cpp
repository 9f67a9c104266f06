// Normals from a synthetic depth image of a plane at a known tilt: θ within 1° (TEST_P over tilts,
// with and without lens distortion and with depth noise).
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/semantics/normal_estimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace me {
namespace {

constexpr double kDeg = M_PI / 180.0;

CameraModel makeCamera(bool distorted) {
  CameraModel::Config c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 520.0;
  c.cx = 319.5;
  c.cy = 239.5;
  c.distortion_model = "plumb_bob";
  c.distortion =
      distorted ? std::vector<double>{-0.2, 0.05, 0.0005, 0.0003, 0.0} : std::vector<double>{};
  return CameraModel(c);
}

struct PlaneCase {
  double tilt_deg;
  bool distorted;
  double noise_m;
};
void PrintTo(const PlaneCase& c, std::ostream* os) {
  *os << c.tilt_deg << " deg" << (c.distorted ? ", distorted" : "") << ", noise " << c.noise_m;
}

class PlaneTilt : public ::testing::TestWithParam<PlaneCase> {};

TEST_P(PlaneTilt, SlopeWithinOneDegree) {
  const PlaneCase pc = GetParam();
  const CameraModel cam = makeCamera(pc.distorted);
  // Camera pitched 30° down; the ground is tilted by tilt_deg about a horizontal axis.
  const double pitch = 30 * kDeg;
  const Vec3d up_C(0.0, -std::cos(pitch), -std::sin(pitch));
  const Vec3d axis = up_C.cross(Vec3d(0.3, 0.0, 1.0)).normalized();
  const Vec3d n_C = Eigen::AngleAxisd(-pc.tilt_deg * kDeg, axis) * up_C;  // facing the camera
  const double height_m = 1.2;
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, static_cast<float>(pc.noise_m));
  cv::Mat depth(cam.height(), cam.width(), CV_32FC1, cv::Scalar(0.f));
  for (int v = 0; v < cam.height(); ++v) {
    for (int u = 0; u < cam.width(); ++u) {
      const Vec3d ray = cam.unproject(Vec2d(u, v));
      const double denom = n_C.dot(ray);
      if (denom >= -1e-3) continue;
      const double z = -height_m / denom;  // ray z = 1, so t is the depth
      if (z < 8.0) depth.at<float>(v, u) = static_cast<float>(z) + noise(rng);
    }
  }
  NormalEstimator estimator{NormalEstimator::Config{}};
  cv::Mat slope, normals;
  estimator.computeSlope(depth, cam, up_C, &slope, &normals);
  std::vector<float> errors;
  for (int v = 0; v < slope.rows; ++v) {
    for (int u = 0; u < slope.cols; ++u) {
      const float s = slope.at<float>(v, u);
      if (std::isfinite(s)) errors.push_back(std::abs(s - float(pc.tilt_deg * kDeg)));
    }
  }
  ASSERT_GT(errors.size(), 30000u) << "too few pixels with a normal";
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 1.0 * kDeg) << "median error";
  if (pc.noise_m == 0.0)
    EXPECT_LT(errors.back(), 1.0 * kDeg) << "max error";
  else
    EXPECT_LT(errors[errors.size() * 90 / 100], 1.0 * kDeg) << "90th percentile";
}

INSTANTIATE_TEST_SUITE_P(Tilts, PlaneTilt,
                         ::testing::Values(PlaneCase{0, false, 0}, PlaneCase{10, false, 0},
                                           PlaneCase{20, false, 0}, PlaneCase{35, false, 0},
                                           PlaneCase{50, false, 0}, PlaneCase{15, true, 0},
                                           PlaneCase{40, true, 0}, PlaneCase{25, false, 0.001}));

TEST(NormalEstimator, NoDepthGivesNoSlopeAndWrongSizeThrows) {
  const CameraModel cam = makeCamera(false);
  NormalEstimator estimator{NormalEstimator::Config{}};
  cv::Mat slope;
  estimator.computeSlope(cv::Mat::zeros(480, 640, CV_32FC1), cam, Vec3d(0, -1, 0), &slope);
  EXPECT_EQ(cv::countNonZero(slope == slope), 0);  // all NaN
  EXPECT_THROW(
      estimator.computeSlope(cv::Mat::zeros(240, 320, CV_32FC1), cam, Vec3d(0, -1, 0), &slope),
      std::invalid_argument);
  EXPECT_THROW(
      estimator.computeSlope(cv::Mat::zeros(480, 640, CV_16UC1), cam, Vec3d(0, -1, 0), &slope),
      std::invalid_argument);
}

TEST(NormalEstimator, DepthToMeters) {
  cv::Mat mm(2, 2, CV_16UC1, cv::Scalar(1500));
  const cv::Mat m = depthToMeters(mm, 0.001);
  EXPECT_EQ(m.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(m.at<float>(1, 1), 1.5f);
  EXPECT_THROW(depthToMeters(cv::Mat(2, 2, CV_8UC1)), std::invalid_argument);
}

TEST(NormalEstimator, RejectsBadConfig) {
  NormalEstimator::Config c;
  c.max_depth_m = 0.05;
  EXPECT_THROW(NormalEstimator{c}, ConfigError);
}

}  // namespace
}  // namespace me
