// ScanColocalizer on simulated scans of both robots: the ground
// robot's OS1-64 scan in `map` and the aerial robot's own scan, taken from another pose and height
// in the same simulated world, in an `aerial/odom` frame that differs from `map` by a random yaw
// (up to 180°) and translation (up to 5 m). Bound: error < 0.1 m and < 1° in ≥ 95 % of 20 cases.
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/handoff/scan_colocalizer.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/world.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace me {
namespace {

constexpr double kHuskyLidarHeightM = 0.70;  // RobotModel::husky(): LiDAR above base_link

World loadWorld(const std::string& name) {
  return World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/" + name + ".yaml");
}

// Floor height at (x, y) nearest z_ref; NaN when the column has no floor.
double floorAt(const World& world, double x, double y, double z_ref) {
  double best = std::nan(""), best_d = 1e9;
  for (const GroundLevel& l : world.groundLevels(x, y)) {
    if (std::abs(l.z_m - z_ref) < best_d) {
      best_d = std::abs(l.z_m - z_ref);
      best = l.z_m;
    }
  }
  return best;
}

// The valid returns of a scan, moved by T (sensor → the frame the scan is given in).
std::vector<Vec3f> scanIn(const LidarScan& scan, const Transform& T) {
  std::vector<Vec3f> pts;
  pts.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) {
    if (!std::isfinite(p.x)) continue;
    pts.push_back((T * Vec3d(p.x, p.y, p.z)).cast<float>());
  }
  return pts;
}

// The shipped config/aerial/handoff.yaml's `colocalizer:` block (what graph_handoff_node runs),
// or the file in ME_HANDOFF_YAML; every key must be known.
ScanColocalizerConfig shippedConfig() {
  const char* env = std::getenv("ME_HANDOFF_YAML");
  const std::string path = env ? env : std::string(ME_SOURCE_DIR) + "/config/aerial/handoff.yaml";
  const YAML::Node c = YAML::LoadFile(path)["colocalizer"];
  ScanColocalizerConfig cfg;
  auto& r = cfg.ransac;
  const std::map<std::string, std::function<void(const YAML::Node&)>> set = {
      {"max_range_m", [&](const YAML::Node& v) { cfg.max_range_m = v.as<double>(); }},
      {"feature_voxel_size_m",
       [&](const YAML::Node& v) { cfg.feature_voxel_size_m = v.as<double>(); }},
      {"normal_radius_m", [&](const YAML::Node& v) { cfg.normal_radius_m = v.as<double>(); }},
      {"feature_radius_m", [&](const YAML::Node& v) { cfg.feature_radius_m = v.as<double>(); }},
      {"mutual_matches", [&](const YAML::Node& v) { cfg.mutual_matches = v.as<bool>(); }},
      {"ransac_max_iterations", [&](const YAML::Node& v) { r.max_iterations = v.as<int>(); }},
      {"ransac_confidence", [&](const YAML::Node& v) { r.confidence = v.as<double>(); }},
      {"ransac_inlier_distance_m",
       [&](const YAML::Node& v) { r.inlier_distance_m = v.as<double>(); }},
      {"ransac_edge_similarity", [&](const YAML::Node& v) { r.edge_similarity = v.as<double>(); }},
      {"ransac_min_inliers", [&](const YAML::Node& v) { r.min_inliers = v.as<int>(); }},
      {"voxel_size_m", [&](const YAML::Node& v) { cfg.voxel_size_m = v.as<double>(); }},
      {"gicp_max_correspondence_m",
       [&](const YAML::Node& v) { cfg.gicp_max_correspondence_m = v.as<double>(); }},
      {"gicp_iterations", [&](const YAML::Node& v) { cfg.gicp_iterations = v.as<int>(); }},
      {"inlier_distance_m", [&](const YAML::Node& v) { cfg.inlier_distance_m = v.as<double>(); }},
      {"accept_inlier_fraction",
       [&](const YAML::Node& v) { cfg.accept_inlier_fraction = v.as<double>(); }},
      {"accept_rmse_m", [&](const YAML::Node& v) { cfg.accept_rmse_m = v.as<double>(); }},
      {"min_points", [&](const YAML::Node& v) { cfg.min_points = v.as<std::size_t>(); }}};
  for (const auto& kv : c) {
    const std::string key = kv.first.as<std::string>();
    const auto it = set.find(key);
    if (it == set.end()) {
      ADD_FAILURE() << path << ": unknown colocalizer key " << key;
    } else {
      it->second(kv.second);
    }
  }
  return cfg;
}

struct Spot {
  const char* world;
  double x, y;  // the ground robot's position on the floor [m]
};

// Where the ground robot stands at mission start: junctions, stair feet, tunnel ends and bends —
// the places of the shipped worlds where a deployment can begin.
const std::vector<Spot> kSpots = {{"tunnel_junction", 3.0, 0.0},   {"tunnel_junction", 0.5, 1.0},
                                  {"tunnel_junction", 19.0, 0.5},  {"tunnel_junction", -4.0, 12.0},
                                  {"tunnel_junction", 6.0, -11.0}, {"stairs_gallery", 2.0, 0.0},
                                  {"stairs_gallery", 12.0, 1.0},   {"stairs_gallery", 26.0, 0.0},
                                  {"stairs_gallery", 12.0, 6.0},   {"stairs_gallery", 21.0, 0.5}};

TEST(ColocalizeSim, RecoversTheAerialOdomFrameFromBothRobotsScans) {
  const World worlds[] = {loadWorld("tunnel_junction"), loadWorld("stairs_gallery")};
  const LidarModel lidar;  // both robots carry an OS1-64 (DESIGN.md §1)
  const ScanColocalizer colocalizer(shippedConfig());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), yaw(-M_PI, M_PI);
  constexpr int kCases = 20;
  int good = 0;
  double worst_time_s = 0.0, worst_dt = 0.0, worst_dr = 0.0;
  for (int i = 0; i < kCases; ++i) {
    const Spot& spot = kSpots[static_cast<std::size_t>(i) % kSpots.size()];
    const World& world = worlds[std::string(spot.world) == "tunnel_junction" ? 0 : 1];
    const double floor_z = floorAt(world, spot.x, spot.y, 0.0);
    ASSERT_TRUE(std::isfinite(floor_z)) << spot.world << " " << spot.x << " " << spot.y;
    // map = the ground robot's odometry at start: its base_link on the floor, any heading.
    const Transform T_W_map = makeTransformXyzYaw(spot.x, spot.y, floor_z, yaw(rng));
    const Transform T_map_Sg = makeTransformXyzYaw(0.0, 0.0, kHuskyLidarHeightM, 0.0);
    // The aerial robot: up to 2 m beside the Husky and 0.3-1.5 m above its LiDAR, in free space
    // at least 0.4 m from any surface, with its own heading.
    Transform T_W_Sa = Transform::Identity();
    for (int attempt = 0;; ++attempt) {
      ASSERT_LT(attempt, 200) << "no free aerial pose near " << spot.world;
      const Vec3d p = (T_W_map * T_map_Sg).translation() +
                      Vec3d(2.0 * unit(rng), 2.0 * unit(rng), 0.9 + 0.6 * unit(rng));
      if (world.signedDistance(p) < 0.4) continue;
      T_W_Sa = makeTransformXyzYaw(p.x(), p.y(), p.z(), yaw(rng));
      break;
    }
    // aerial/odom differs from map by any yaw and up to 5 m (its odometry started elsewhere).
    const double r = 5.0 * std::sqrt(0.5 * (unit(rng) + 1.0)), a = yaw(rng);
    const Transform T_map_aodom =
        makeTransformXyzYaw(r * std::cos(a), r * std::sin(a), 0.5 * unit(rng), yaw(rng));
    const Transform T_aodom_Sa = (T_W_map * T_map_aodom).inverse() * T_W_Sa;

    const auto ground = scanIn(lidar.scan(world, T_W_map * T_map_Sg, 100 + i), T_map_Sg);
    const auto aerial = scanIn(lidar.scan(world, T_W_Sa, 200 + i), T_aodom_Sa);
    const ColocalizationResult res = colocalizer.align(aerial, ground);  // source aerial → map
    worst_time_s = std::max(worst_time_s, res.time_s);
    const double dt = (res.T_target_source.translation() - T_map_aodom.translation()).norm();
    const double dr = rotationDistance(res.T_target_source, T_map_aodom);
    const bool close = dt < 0.1 && dr < M_PI / 180.0;
    if (res.success && close) {
      ++good;
      worst_dt = std::max(worst_dt, dt);
      worst_dr = std::max(worst_dr, dr);
    } else {  // allowed in 1 of the 20 cases: reported, counted below
      std::cout << "case " << i << " (" << spot.world << " " << spot.x << ", " << spot.y
                << "): " << res.message << " dt " << dt << " m, dr " << dr * 180.0 / M_PI << " deg"
                << std::endl;
    }
    // A refusal or a near miss may be in the 5 %; an accepted gross error never.
    EXPECT_FALSE(res.success && (dt > 0.5 || dr > 5.0 * M_PI / 180.0))
        << "case " << i << " accepted a wrong transform: dt " << dt << " m, dr " << dr;
  }
  EXPECT_GE(good, 19) << "of " << kCases;
  RecordProperty("good", good);
  RecordProperty("worst_time_s", std::to_string(worst_time_s));
  RecordProperty("worst_dt_m", std::to_string(worst_dt));
  RecordProperty("worst_dr_deg", std::to_string(worst_dr * 180.0 / M_PI));
  std::printf(
      "co-localization on simulated scans: %d/%d within 0.1 m / 1 deg; worst of the good: "
      "%.3f m, %.3f deg; slowest %.2f s\n",
      good, kCases, worst_dt, worst_dr * 180.0 / M_PI, worst_time_s);
}

}  // namespace
}  // namespace me
