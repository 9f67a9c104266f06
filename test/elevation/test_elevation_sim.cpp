// The elevation map on simulated bags (the node's parsing and update sequence, no roscore):
// make_bag's writer drives the Husky through stairs_gallery and mixed_terrain, the bag is read back
// with rosbag and every cloud goes through the node's PointCloud2 parser and update sequence (move,
// integrate, updateChanged) with the shipped Husky parameters. The traversable / untraversable
// split of T^g is compared with the simulator's exact geometry on every cell with a known T^g; the
// stairs must be untraversable. Also: the node's parser reads the real Luminar clouds and the
// simulated ones exactly as the simulator's field-descriptor parser does.
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/elevation/elevation_params.h"
#include "marsupial_explorer/ros/cloud_decode.h"
#include "marsupial_explorer/ros/elevation_conversions.h"
#include "marsupial_explorer/ros/sim_bag_writer.h"
#include "marsupial_explorer/ros/sim_conversions.h"
#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"

#include <geometry_msgs/Transform.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <unordered_map>

#include <unistd.h>

namespace me {
namespace {

const std::string kWorlds = std::string(ME_SOURCE_DIR) + "/config/worlds/";

Transform toEigen(const geometry_msgs::Transform& t) {
  Transform T = Transform::Identity();
  T.translation() = Vec3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() =
      Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).toRotationMatrix();
  return T;
}

/// Ground truth of one map cell, from the world's exact geometry (cached per global cell).
class CellTruth {
 public:
  CellTruth(const World& world, const ElevationMap& map) : gt_(world), map_(map) {}

  /// The floors of the column at the centre of global cell (gx, gy), bottom up.
  const std::vector<GroundLevel>& levels(int gx, int gy) {
    const std::int64_t key = (static_cast<std::int64_t>(gx) << 32) ^ static_cast<std::uint32_t>(gy);
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      const double r = map_.resolution();
      it = cache_.emplace(key, gt_.levels((gx + 0.5) * r, (gy + 0.5) * r)).first;
    }
    return it->second;
  }
  /// The floor of (gx, gy) nearest z_m, or nullptr.
  const GroundLevel* nearest(int gx, int gy, double z_m) {
    const GroundLevel* best = nullptr;
    for (const GroundLevel& g : levels(gx, gy)) {
      if (!best || std::abs(g.z_m - z_m) < std::abs(best->z_m - z_m)) best = &g;
    }
    return best;
  }

 private:
  GroundTruth gt_;
  const ElevationMap& map_;
  std::unordered_map<std::int64_t, std::vector<GroundLevel>> cache_;
};

struct Agreement {
  std::size_t known = 0;           //!< cells with a known T^g
  std::size_t agree = 0;           //!< T^g > 0 exactly where the truth is drivable
  std::size_t missed_hazard = 0;   //!< T^g > 0 on untraversable truth
  std::size_t false_hazard = 0;    //!< T^g = 0 on drivable truth
  std::size_t no_floor = 0;        //!< no true floor within 0.25 m of the mapped height
  std::size_t stairs = 0;          //!< known cells on a stair tread
  std::size_t stairs_blocked = 0;  //!< ... with T^g = 0
  IntegrationStats points;         //!< of every cloud
  std::string summary() const {
    return "points " + std::to_string(points.received) + " (fused " + std::to_string(points.fused) +
           ", gated " + std::to_string(points.gated) + ", outside band " +
           std::to_string(points.outside_band) + "), known " + std::to_string(known) + ", agree " +
           std::to_string(agree) + ", missed hazards " + std::to_string(missed_hazard) +
           ", false hazards " + std::to_string(false_hazard) +
           " (no true floor at the mapped height: " + std::to_string(no_floor) + "), stair cells " +
           std::to_string(stairs) + " blocked " + std::to_string(stairs_blocked);
  }
};

/// The true geometric split at a cell: the floor nearest the mapped height is drivable when its
/// slope is at most s_crit and the floors in the map's step window (same cells) differ by at
/// most h_crit; a window cell without a floor near it is a wall or a drop (unbounded step).
/// A mapped height with no true floor within 0.25 m (a wall or an overhang) is not drivable.
void compare(const ElevationMap& map, const TerrainRisk& risk, CellTruth* truth,
             const std::function<bool(const Vec3d&)>& on_stairs, Agreement* a) {
  const TerrainRisk::Config& rc = risk.config();
  const int half = risk.stepHalfCells(map.resolution());
  const double level_search = 1.0;  // GroundTruth's default: a neighbour floor this close in z
  const CellRegion region = map.region();
  for (int gy = region.y_begin; gy < region.y_end; ++gy) {
    for (int gx = region.x_begin; gx < region.x_end; ++gx) {
      const float t = map.at(ElevationMap::kTraversability, gx, gy);
      if (std::isnan(t)) continue;
      const double z_map = map.at(ElevationMap::kElevation, gx, gy);
      ++a->known;
      const GroundLevel* centre = truth->nearest(gx, gy, z_map);
      bool drivable = false;
      if (!centre || std::abs(centre->z_m - z_map) > 0.25) {
        ++a->no_floor;
      } else {
        double lo = centre->z_m, hi = centre->z_m;
        for (int dy = -half; dy <= half && hi - lo <= rc.h_crit_m; ++dy) {
          for (int dx = -half; dx <= half; ++dx) {
            if (!region.contains(gx + dx, gy + dy)) continue;  // the map's window is clipped too
            const GroundLevel* g = truth->nearest(gx + dx, gy + dy, centre->z_m);
            if (!g || std::abs(g->z_m - centre->z_m) > level_search) {
              hi = std::numeric_limits<double>::infinity();
              break;
            }
            lo = std::min(lo, g->z_m);
            hi = std::max(hi, g->z_m);
          }
        }
        const double slope = std::acos(std::clamp(centre->normal_W.z(), -1.0, 1.0));
        drivable = slope <= rc.s_crit_rad && hi - lo <= rc.h_crit_m;
        const double r = map.resolution();
        if (on_stairs(Vec3d((gx + 0.5) * r, (gy + 0.5) * r, centre->z_m))) {
          ++a->stairs;
          a->stairs_blocked += t == 0.f;
        }
      }
      const bool mapped_drivable = t > 0.f;
      if (mapped_drivable == drivable) {
        ++a->agree;
      } else if (mapped_drivable) {
        ++a->missed_hazard;
      } else {
        ++a->false_hazard;
      }
    }
  }
}

/// Writes a bag of the Husky driving `waypoints` (LiDAR at lidar_hz, the camera almost off),
/// replays its clouds into a map with the shipped parameters, and compares the map with the
/// truth after every `compare_every` clouds and after the last one.
Agreement runOnSimBag(const std::string& world_name, const std::vector<Vec2d>& waypoints,
                      double lidar_hz, int compare_every,
                      const std::function<bool(const Vec3d&)>& on_stairs) {
  const std::string dir = ::testing::TempDir();
  const std::string tag = world_name + "_" + std::to_string(::getpid());
  const std::string route = dir + "/me_elev_route_" + tag + ".yaml";
  {
    std::ofstream f(route);
    f << "waypoints: [";
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      f << (i ? ", " : "") << "[" << waypoints[i].x() << ", " << waypoints[i].y() << "]";
    }
    f << "]\nspeed_mps: 0.5\n";
  }
  double length = 0.0;
  for (std::size_t i = 1; i < waypoints.size(); ++i)
    length += (waypoints[i] - waypoints[i - 1]).norm();

  SimBagConfig c;
  c.world_file = kWorlds + world_name + ".yaml";
  c.route = route;
  c.out = dir + "/me_elev_" + tag + ".bag";
  c.duration_s = length / 0.5 + 0.5;
  c.seed = 3;
  c.lidar_rate_hz = lidar_hz;
  c.camera_rate_hz = 1.0 / (c.duration_s + 1.0);  // one frame: the camera is not under test
  c.compression = "none";
  writeSimBag(c);

  ElevationParams params;
  loadParametersYaml(std::string(ME_SOURCE_DIR) + "/config/ground/elevation.yaml", &params);
  ElevationMap map(params.map);
  TerrainRisk risk(params.risk);
  const World world = World::fromYamlFile(c.world_file);
  CellTruth truth(world, map);
  Agreement a;

  rosbag::Bag bag(c.out);
  // Pass 1: the TF tree (base_link -> lidar static, odom -> base_link per odometry stamp).
  Transform T_B_L = Transform::Identity();
  std::map<std::uint64_t, Transform> T_O_B;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}))) {
    const auto tf = m.instantiate<tf2_msgs::TFMessage>();
    for (const auto& t : tf->transforms) {
      if (t.header.frame_id == kSimOdomFrame && t.child_frame_id == kSimBaseFrame) {
        T_O_B[t.header.stamp.toNSec()] = toEigen(t.transform);
      } else if (t.header.frame_id == kSimBaseFrame && t.child_frame_id == kSimLidarFrame) {
        T_B_L = toEigen(t.transform);
      }
    }
  }
  // Pass 2: the clouds, as elevation_mapping_node handles them (base_to_ground_m = 0).
  int clouds = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(kSimLidarTopic))) {
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    EXPECT_EQ(cloud->header.frame_id, kSimLidarFrame);
    const auto it = T_O_B.find(cloud->header.stamp.toNSec());
    if (it == T_O_B.end()) {
      ADD_FAILURE() << "no odometry at the cloud's stamp " << cloud->header.stamp;
      continue;
    }
    const Transform& T_M_B = it->second;
    map.moveTo(T_M_B.translation().head<2>());
    a.points += map.integrate(decodeCloud(*cloud).points, T_M_B * T_B_L, T_M_B.translation().z());
    risk.updateChanged(&map);
    if (++clouds % compare_every == 0) compare(map, risk, &truth, on_stairs, &a);
  }
  if (clouds % compare_every != 0) compare(map, risk, &truth, on_stairs, &a);
  bag.close();
  std::remove(c.out.c_str());
  std::remove(route.c_str());
  EXPECT_GE(clouds, static_cast<int>(length / 0.5 * lidar_hz));
  return a;
}

TEST(ElevationOnSimBags, StairsGalleryMatchesTheTruthAndTheStairsAreUntraversable) {
  // Down the main tunnel past the boulder to the foot of the 36.5° stairs (x = 30 m).
  const auto on_stairs = [](const Vec3d& p) {
    return p.x() > 30.0 && p.x() < 34.5 && std::abs(p.y()) < 2.0 && p.z() > 0.05;
  };
  const Agreement a = runOnSimBag("stairs_gallery", {{15.0, 0.0}, {28.5, 0.0}}, 2.0, 9, on_stairs);
  RecordProperty("summary", a.summary());
  std::cout << "stairs_gallery: " << a.summary() << "\n";
  ASSERT_GT(a.known, 20000u);
  EXPECT_GE(double(a.agree) / a.known, 0.95) << a.summary();
  ASSERT_GE(a.stairs, 100u) << "the stairs were not mapped: " << a.summary();
  EXPECT_EQ(a.stairs_blocked, a.stairs) << "some stair cells are traversable: " << a.summary();
}

TEST(ElevationOnSimBags, MixedTerrainRampsMatchTheTruth) {
  // Past the feet of the 35°, 30°, 20° and 10° ramps (x = 4 m, centred at y = 17.5 .. 2).
  const Agreement a = runOnSimBag("mixed_terrain", {{2.0, 18.5}, {2.0, 1.5}}, 2.0, 10,
                                  [](const Vec3d&) { return false; });
  RecordProperty("summary", a.summary());
  std::cout << "mixed_terrain: " << a.summary() << "\n";
  ASSERT_GT(a.known, 20000u);
  EXPECT_GE(double(a.agree) / a.known, 0.95) << a.summary();
}

TEST(ElevationCloudParser, RealAndSimulatedCloudsReadAsTheSharedFieldParserReadsThem) {
  std::vector<sensor_msgs::PointCloud2> clouds;
  rosbag::Bag bag(std::string(ME_SHARED_DATA_DIR) + "/luminar_highway_lidar.bag");
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery("/luminar_pointcloud"))) {
    clouds.push_back(*m.instantiate<sensor_msgs::PointCloud2>());
  }
  ASSERT_EQ(clouds.size(), 5u);
  const World w = World::fromYamlFile(kWorlds + "stairs_gallery.yaml");
  const Transform T_W_L = makeTransformXyzYaw(22.0, 0.0, 0.0, 0.0) * RobotModel::husky().T_B_L();
  clouds.push_back(toPointCloud2(LidarModel().scan(w, T_W_L, 1), kSimLidarFrame, ros::Time(1e3)));
  for (const sensor_msgs::PointCloud2& c : clouds) {
    SCOPED_TRACE(c.header.frame_id);
    const DecodedCloud ours = decodeCloud(c);  // the elevation node's parser
    ASSERT_TRUE(ours.ok()) << ours.error;
    const std::vector<XyziPoint> ref = readXyzi(layoutOf(c), c.data.data(), c.data.size());
    std::size_t finite = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      if (!Vec3f(ref[i].x, ref[i].y, ref[i].z).allFinite()) continue;
      ASSERT_LT(finite, ours.points.size());
      ASSERT_EQ(ours.points[finite], Vec3f(ref[i].x, ref[i].y, ref[i].z)) << "point " << i;
      ++finite;
    }
    EXPECT_EQ(ours.points.size(), finite);
    EXPECT_EQ(ours.nonfinite, ref.size() - finite);
    EXPECT_GT(finite, 30000u);
  }
}

}  // namespace
}  // namespace me
