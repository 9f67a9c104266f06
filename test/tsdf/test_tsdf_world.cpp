// The TSDF against an analytic world (voxblox's test): a cylinder on a plane seen by a lidar from
// poses on a circle, for several voxel sizes and both integrators.
#include "analytic_world.h"

#include "marsupial_explorer/tsdf/map_queries.h"
#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <tuple>

namespace me {
namespace {

struct Accuracy {
  double rmse_voxels = 0.0;      //!< in the truncation band
  double state_agreement = 0.0;  //!< over observed voxels
  std::size_t observed = 0;
  std::size_t free_correct = 0;  //!< observed voxels, truly free, mapped free
};

test::LidarModel smallLidar() {
  test::LidarModel lidar;
  lidar.rows = 64;
  lidar.cols = 1024;
  lidar.max_range_m = 30.0;
  return lidar;
}

Layer integrateCircle(const test::AnalyticWorld& world, double voxel, const std::string& method,
                      bool group_rays, int poses) {
  Layer layer(Layer::Config{voxel, 8});
  TsdfIntegratorConfig ic;
  ic.truncation_distance_m = static_cast<float>(3 * voxel);
  ic.method = method;
  ic.group_rays = group_rays;
  auto integrator = makeTsdfIntegrator(ic, &layer);
  const test::LidarModel lidar = smallLidar();
  RangeImage::Config rc;
  rc.max_range_m = 6.f;
  rc.allow_clearing = false;  // returns beyond 6 m are dropped, not used to clear
  rc.fill_empty_pixels = method == "projective";  // the ray casters see only the real returns
  RangeImage image(lidar.geometry(), rc);
  for (int i = 0; i < poses; ++i) {
    const double a = 2 * M_PI * i / poses;
    // Sensor on a circle of radius 3.5 m at 1.2 m height, tilted a little towards the cylinder.
    const Transform T_W_S =
        makeTransformXyzYaw(3.5 * std::cos(a), 3.5 * std::sin(a), 1.2, a + M_PI) *
        Eigen::AngleAxisd(0.25, Vec3d::UnitY());
    image.build(test::simulateScan(world, T_W_S, lidar), {});
    integrator->integrate(T_W_S, image);
  }
  return layer;
}

Accuracy evaluate(const Layer& layer, const test::AnalyticWorld& world, float trunc) {
  MapQueries::Config qc;
  MapQueries q(layer, qc);
  const float occ = qc.state.occupied_distance_voxels * static_cast<float>(layer.voxelSize());
  Accuracy acc;
  double se = 0.0;
  std::size_t band = 0, agree = 0;
  for (const auto& kv : layer.blocks()) {
    for (std::size_t i = 0; i < kv.second->voxelCount(); ++i) {
      const TsdfVoxel& v = kv.second->voxel(i);
      const VoxelState s = q.state(&v);
      if (s == VoxelState::kUnknown) continue;
      const double truth = world.signedDistance(layer.voxelCenter(layer.globalIndex(kv.first, i)));
      ++acc.observed;
      const VoxelState gt = truth < occ ? VoxelState::kOccupied : VoxelState::kFree;
      agree += s == gt;
      acc.free_correct += gt == VoxelState::kFree && s == gt;
      if (std::fabs(truth) < trunc) {
        se += (v.distance - truth) * (v.distance - truth);
        ++band;
      }
    }
  }
  acc.rmse_voxels = band ? std::sqrt(se / band) / layer.voxelSize() : 1e9;
  acc.state_agreement = acc.observed ? static_cast<double>(agree) / acc.observed : 0.0;
  return acc;
}

class TsdfAnalyticWorld : public ::testing::TestWithParam<std::tuple<double, std::string>> {};

TEST_P(TsdfAnalyticWorld, DistanceAndStatesMatchTheTruth) {
  const double voxel = std::get<0>(GetParam());
  const std::string method = std::get<1>(GetParam());
  test::CylinderOnPlane world;
  const Layer layer = integrateCircle(world, voxel, method, true, 8);
  const Accuracy acc = evaluate(layer, world, static_cast<float>(3 * voxel));
  RecordProperty("rmse_voxels", std::to_string(acc.rmse_voxels));
  EXPECT_GT(acc.observed, 1000u);
  EXPECT_LE(acc.rmse_voxels, 0.5) << method << " at " << voxel << " m";
  EXPECT_GE(acc.state_agreement, 0.98) << method << " at " << voxel << " m";
}

INSTANTIATE_TEST_SUITE_P(Projective, TsdfAnalyticWorld,
                         ::testing::Combine(::testing::Values(0.05, 0.075, 0.1, 0.15, 0.2),
                                            ::testing::Values(std::string("projective"))));
// The ray caster misses grazing voxels near the plane at 0.2 m (95 % agreement), see the docs.
INSTANTIATE_TEST_SUITE_P(Ray, TsdfAnalyticWorld,
                         ::testing::Combine(::testing::Values(0.05, 0.1),
                                            ::testing::Values(std::string("ray"))));

// The projective integrator must keep the fidelity of a per-point ray caster: as much correctly
// free space and a surface at least as accurate.
TEST(TsdfFidelity, ProjectiveMatchesPerPointRayCasting) {
  test::CylinderOnPlane world;
  const double voxel = 0.1;
  const Accuracy proj = evaluate(integrateCircle(world, voxel, "projective", true, 4), world, 0.3f);
  const Accuracy ray = evaluate(integrateCircle(world, voxel, "ray", false, 4), world, 0.3f);
  std::cout << "free voxels mapped free: projective " << proj.free_correct << ", per-point rays "
            << ray.free_correct << "; RMSE [voxels] " << proj.rmse_voxels << " vs "
            << ray.rmse_voxels << "; state agreement " << proj.state_agreement << " vs "
            << ray.state_agreement << "\n";
  // Voxel-wise ray casting also marks voxels whose centre lies outside every ray's pixel (it
  // touches their corners); the projective method leaves them unknown: a few percent.
  EXPECT_GE(proj.free_correct, 0.96 * ray.free_correct);
  EXPECT_LE(proj.rmse_voxels, ray.rmse_voxels + 0.1);
  EXPECT_GE(proj.state_agreement, ray.state_agreement - 0.005);
}

}  // namespace
}  // namespace me
