// The whole semantic chain on simulated mixed_terrain frames (shipped network → normals → T^s →
// projection): water and ice points get T^s below rough, and rough below optimal, for >= 90 % of
// the projected points (compared with the median T^s of the class above).
#include "marsupial_explorer/semantics/onnx_segmenter.h"
#include "marsupial_explorer/semantics/semantic_fusion.h"
#include "segmenter_dataset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>

namespace me {
namespace {

const std::string kRoot = ME_SOURCE_DIR;

double median(std::vector<float> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double fractionBelow(const std::vector<float>& v, double threshold) {
  return double(std::count_if(v.begin(), v.end(), [&](float t) { return t < threshold; })) /
         double(v.size());
}

TEST(SimulatedTraversability, ClassesOrderedOnTheMixedTerrainPatches) {
  const World world = World::fromYamlFile(kRoot + "/config/worlds/mixed_terrain.yaml");
  const RgbdModel rgbd;
  OnnxSegmenter seg(OnnxSegmenter::loadConfig(kRoot + "/models/terrain_segmenter.yaml"));
  SemanticFusion fusion{SemanticFusion::Config{}};
  std::array<std::vector<float>, kNumTerrainClasses> t_by_truth;
  Mat3d R_B_C;
  R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  std::uint64_t seed = 2000001;  // not a training seed
  for (double x : {16.5, 19.0, 22.0, 25.0, 28.0}) {
    for (double yaw : {-M_PI / 2, M_PI / 2}) {  // towards asphalt/gravel/sand, towards water/ice
      Transform T_W_C = Transform::Identity();
      T_W_C.linear() = (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) *
                        Eigen::AngleAxisd(25 * M_PI / 180, Vec3d::UnitY()))
                           .toRotationMatrix() *
                       R_B_C;
      T_W_C.translation() = Vec3d(x, 10.0, 0.45);
      const RgbdFrame f = rgbd.render(world, T_W_C, seed++);
      CameraModel::Config cc;
      cc.width = f.K.width;
      cc.height = f.K.height;
      cc.fx = f.K.fx;
      cc.fy = f.K.fy;
      cc.cx = f.K.cx;
      cc.cy = f.K.cy;
      const CameraModel cam(cc);
      const cv::Mat rgb(cc.height, cc.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
      const cv::Mat depth_mm(cc.height, cc.width, CV_16UC1,
                             const_cast<std::uint16_t*>(f.depth_mm.data()));
      const cv::Mat depth_m = depthToMeters(depth_mm, 0.001);
      // "LiDAR" points: the surface behind every 4th pixel, in the camera frame (T_C_L = I).
      std::vector<PointXyzi> points;
      std::vector<std::uint8_t> truth;
      for (int v = 0; v < cc.height; v += 4) {
        for (int u = 0; u < cc.width; u += 4) {
          const float z = depth_m.at<float>(v, u);
          if (!(z > 0.f)) continue;
          const Vec3d p = cam.unproject(Vec2d(u, v)) * z;
          points.push_back({float(p.x()), float(p.y()), float(p.z()), 0.f});
          truth.push_back(f.labels[v * cc.width + u]);
        }
      }
      std::vector<SemanticPoint> out;
      fusion.fuse(seg.segment(rgb), depth_m, cam, T_W_C.linear().transpose() * Vec3d::UnitZ(),
                  points, Transform::Identity(), T_W_C, &out);
      for (std::size_t i = 0; i < out.size(); ++i) {
        if (truth[i] < kNumTerrainClasses && !std::isnan(out[i].traversability)) {
          t_by_truth[truth[i]].push_back(out[i].traversability);
        }
      }
    }
  }
  for (int c = 1; c < kNumTerrainClasses; ++c) {
    ASSERT_GT(t_by_truth[c].size(), 500u) << terrainClassName(TerrainClass(c));
  }
  const double rough = median(t_by_truth[2]), optimal = median(t_by_truth[3]);
  const double water_ice_below = fractionBelow(t_by_truth[1], rough);
  const double rough_below = fractionBelow(t_by_truth[2], optimal);
  std::printf(
      "[ INFO     ] median T^s rough %.3f optimal %.3f; undesirable below rough %.4f (%zu "
      "points), rough below optimal %.4f (%zu points)\n",
      rough, optimal, water_ice_below, t_by_truth[1].size(), rough_below, t_by_truth[2].size());
  EXPECT_GE(water_ice_below, 0.90);
  EXPECT_GE(rough_below, 0.90);
}

}  // namespace
}  // namespace me
