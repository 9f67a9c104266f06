// LidarModel, RgbdModel, robot models, odometry and trajectories against the world's ground truth.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/point_cloud_fields.h"
#include "marsupial_explorer/sim/rgbd_model.h"
#include "marsupial_explorer/sim/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

namespace me {
namespace {

const World& stairsGallery() {
  static const World w =
      World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/stairs_gallery.yaml");
  return w;
}

Transform lidarPose() {
  return makeTransformXyzYaw(22.0, 0.3, 0.0, 0.2) * RobotModel::husky().T_B_L();
}

TEST(LidarModel, OrganisedOusterLayout) {
  const LidarModel lidar;
  const LidarScan s = lidar.scan(stairsGallery(), lidarPose(), 1);
  ASSERT_EQ(s.height, 64);
  ASSERT_EQ(s.width, 1024);
  ASSERT_EQ(s.points.size(), 64u * 1024u);
  EXPECT_GT(s.validCount(), 60000u);  // a closed tunnel: nearly every beam returns
  EXPECT_EQ(s.points[5 * 1024 + 7].ring, 5);
  EXPECT_EQ(s.points[0].t_ns, 0u);
  EXPECT_EQ(s.points[1023].t_ns, static_cast<std::uint32_t>(std::llround(0.1e9 * 1023 / 1024)));
  // Top ring looks up 22.5°, bottom ring down 22.5°.
  EXPECT_NEAR(std::asin(lidar.direction(0, 0).z()), 22.5 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(std::asin(lidar.direction(63, 0).z()), -22.5 * M_PI / 180.0, 1e-12);
  for (const LidarPoint& p : s.points) {
    if (!std::isfinite(p.x)) {
      EXPECT_EQ(p.intensity, 0.0f);
      continue;
    }
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    EXPECT_GE(r, 0.3);
    EXPECT_LE(r, 50.0);
  }
  // Same seed, same scan; another seed, other noise.
  const LidarScan again = lidar.scan(stairsGallery(), lidarPose(), 1);
  const LidarScan other = lidar.scan(stairsGallery(), lidarPose(), 2);
  auto same = [](const LidarScan& a, const LidarScan& b) {
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      const LidarPoint &p = a.points[k], &q = b.points[k];
      if (std::memcmp(&p.x, &q.x, 4) || std::memcmp(&p.y, &q.y, 4) || std::memcmp(&p.z, &q.z, 4) ||
          p.intensity != q.intensity) {
        return false;
      }
    }
    return true;
  };
  EXPECT_TRUE(same(s, again));
  EXPECT_FALSE(same(s, other));
}

TEST(LidarModel, FirstReturnIsTheSignedDistanceZeroCrossing) {
  LidarModel::Config c;
  c.range_noise_m = 0.0;
  c.dropout_probability = 0.0;
  c.beams = 16;
  c.columns = 128;
  const LidarModel lidar(c);
  const World& w = stairsGallery();
  const Transform T = lidarPose();
  const LidarScan s = lidar.scan(w, T, 3);
  int checked = 0;
  for (int row = 0; row < c.beams; ++row) {
    for (int col = 0; col < c.columns; ++col) {
      const LidarPoint& p = s.points[row * c.columns + col];
      if (!std::isfinite(p.x)) continue;
      const Vec3d d_W = T.linear() * lidar.direction(row, col);
      const double r = Vec3d(p.x, p.y, p.z).norm();
      const Vec3d o = T.translation();
      // Free just before the return, matter just after it; the SDF is positive all the way.
      EXPECT_GT(w.signedDistance(o + (r - 1e-3) * d_W), 0.0) << row << "," << col;
      EXPECT_LE(w.signedDistance(o + (r + 1e-3) * d_W), 0.0) << row << "," << col;
      for (double t = 0.0; t < r - 1e-3; t += 0.25) {
        ASSERT_GT(w.signedDistance(o + t * d_W), 0.0) << "earlier crossing at " << t;
      }
      // Bisection of the SDF along the beam finds the same range within 1 mm.
      double lo = 0.0, hi = r + 1e-3;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (w.signedDistance(o + mid * d_W) > 0.0 ? lo : hi) = mid;
      }
      EXPECT_NEAR(lo, r, 1e-3);
      ++checked;
    }
  }
  EXPECT_GT(checked, 1800);
}

TEST(LidarModel, NoiseHasTheConfiguredSigma) {
  const World w = World::fromYamlString(
      "name: box\nstart: {position: [0, 0, -10]}\nchambers: [{min: [-10, -10, -10], max: [10, 10, "
      "10]}]\n");
  const LidarModel lidar;
  const Transform T = Transform::Identity();
  const std::vector<double> truth = lidar.trueRanges(w, T);
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0, dropped = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const LidarScan s = lidar.scan(w, T, seed);
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      const LidarPoint& p = s.points[k];
      if (!std::isfinite(p.x)) {
        ++dropped;
        continue;
      }
      const double e = Vec3d(p.x, p.y, p.z).norm() - truth[k];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 1e-3);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.015, 0.0015);
  EXPECT_NEAR(static_cast<double>(dropped) / (n + dropped), 0.005, 0.002);
}

TEST(RgbdModel, DepthIntrinsicsAndLabels) {
  const World w = World::fromYamlString(R"(
name: wall
start: {position: [0, 0, 0]}
chambers: [{min: [-1, -5, 0], max: [4, 5, 6], floor_material: water}]
)");
  const RgbdModel cam;
  const CameraIntrinsics& K = cam.intrinsics();
  EXPECT_NEAR(K.fx, 320.0 / std::tan(34.5 * M_PI / 180.0), 1e-9);
  EXPECT_NEAR(K.fy, 240.0 / std::tan(21.0 * M_PI / 180.0), 1e-9);
  // Looking along +x at the wall x = 4 from x = 0, 1 m up: depth = 4 m everywhere on the wall.
  Transform level = Transform::Identity();  // optical frame looking along +x, level
  level.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  level.translation() = Vec3d(0.0, 0.0, 1.0);
  const RgbdFrame f = cam.render(w, level, 9);
  ASSERT_EQ(f.rgb.size(), 640u * 480u * 3u);
  const std::uint16_t centre = f.depth_mm[240 * 640 + 320];
  EXPECT_NEAR(centre, 4000, 60);  // sigma = 0.001 · 16 = 1.6 cm
  double mean = 0.0;
  int n = 0;
  for (int v = 220; v < 260; ++v) {
    for (int u = 280; u < 360; ++u) {
      mean += f.depth_mm[v * 640 + u];
      ++n;
      EXPECT_EQ(f.labels[v * 640 + u], static_cast<std::uint8_t>(TerrainClass::kUntraversable));
    }
  }
  EXPECT_NEAR(mean / n, 4000.0, 5.0);
  EXPECT_EQ(f.labels[479 * 640 + 320], static_cast<std::uint8_t>(TerrainClass::kUndesirable));
  // The wall is lit by the headlight: brighter in the middle than the distant floor corners.
  EXPECT_GT(f.rgb[3 * (240 * 640 + 320)], 30);
  const RgbdFrame again = cam.render(w, level, 9);
  EXPECT_EQ(f.rgb, again.rgb);
  EXPECT_EQ(f.depth_mm, again.depth_mm);
}

TEST(RgbdModel, TextureIsWorldFixedAndBounded) {
  for (int i = 0; i < 1000; ++i) {
    const Vec3d p(0.37 * i, -0.11 * i, 0.05 * i);
    const double t = RgbdModel::texture(p, 0.2, 0.3);
    EXPECT_GE(t, 0.7);
    EXPECT_LE(t, 1.3);
    EXPECT_EQ(t, RgbdModel::texture(p, 0.2, 0.3));
  }
}

TEST(RobotModel, HuskyAndAerial) {
  const RobotModel h = RobotModel::husky();
  EXPECT_DOUBLE_EQ(h.config.length_m, 0.99);
  EXPECT_DOUBLE_EQ(h.config.width_m, 0.67);
  EXPECT_DOUBLE_EQ(h.config.height_m, 0.39);
  EXPECT_DOUBLE_EQ(RobotModel::aerial().config.diameter_m, 0.5);
  EXPECT_TRUE(isValidTransform(h.T_B_C()));
  // The optical z axis points forward and a little down.
  const Vec3d z_B = h.T_B_C().linear() * Vec3d::UnitZ();
  EXPECT_GT(z_B.x(), 0.95);
  EXPECT_LT(z_B.z(), 0.0);
  RobotModel bad;
  bad.config.width_m = -1.0;
  EXPECT_THROW(bad.config.validate(), ConfigError);
}

TEST(Odometry, ExactWithoutNoiseAndDriftsWithIt) {
  OdometryModel exact({}, 1);
  OdometryModel::Config noisy_c;
  noisy_c.scale_noise = 0.02;
  noisy_c.yaw_noise_rad_per_m = 0.01;
  OdometryModel noisy(noisy_c, 1);
  Transform last_noisy;
  for (int i = 0; i <= 200; ++i) {
    const Transform T = makeTransformXyzYaw(0.1 * i, 0.0, 0.0, 0.0);
    EXPECT_TRUE(exact.update(T).isApprox(T));
    last_noisy = noisy.update(T);
  }
  EXPECT_GT((last_noisy.translation() - Vec3d(20.0, 0.0, 0.0)).norm(), 0.01);
}

TEST(GroundTrajectory, FollowsTheFloorAndTheRoute) {
  const World& w = stairsGallery();
  const GroundTruth gt(w);
  const GroundTrajectory traj(gt, RobotModel::husky(), w.info().route, 0.0, {});
  EXPECT_GT(traj.lengthM(), 40.0);
  const Transform start = traj.pose(0.0);
  EXPECT_NEAR(start.translation().x(), 2.0, 1e-9);
  EXPECT_NEAR(start.translation().z(), 0.0, 1e-9);
  const Transform later = traj.pose(10.0);  // 5 m along the route
  EXPECT_NEAR(later.translation().x(), 7.0, 1e-9);
  EXPECT_TRUE(isValidTransform(later));
  EXPECT_TRUE(traj.pose(1e4).isApprox(traj.pose(traj.durationS())));
}

TEST(PointCloudFields, RejectsBadLayouts) {
  PointCloudLayout l;
  l.width = 2;
  l.point_step = 16;
  l.row_step = 32;
  l.fields = {{"x", 0, PointFieldDesc::kFloat32, 1},
              {"y", 4, PointFieldDesc::kFloat32, 1},
              {"z", 8, PointFieldDesc::kFloat32, 1},
              {"intensity", 12, PointFieldDesc::kFloat32, 1}};
  std::vector<std::uint8_t> data(32, 0);
  const float v = 2.5f;
  std::memcpy(&data[16 + 8], &v, 4);
  const auto pts = readXyzi(l, data.data(), data.size());
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1].z, 2.5f);
  EXPECT_THROW(readXyzi(l, data.data(), 31), std::invalid_argument);
  l.fields[3].datatype = PointFieldDesc::kUint16;
  EXPECT_THROW(readXyzi(l, data.data(), data.size()), std::invalid_argument);
  l.fields.pop_back();
  EXPECT_THROW(readXyzi(l, data.data(), data.size()), std::invalid_argument);
}

}  // namespace
}  // namespace me
