// The semantic TSDF on simulated data: generates a stairs_gallery bag with make_bag at test time (a
// fixed seed, a route from x = 22 m towards the stair foot so the camera sees tunnel floor and
// stairs), replays its /tf_static, /tf, camera and LiDAR messages in bag order through the running
// semantic_fusion_node (ONNX network) and trav_tsdf_node, saves the map and checks the fused T^s
// of occupied floor voxels against the simulator's GroundTruth: the stairs (concrete,
// untraversable) low, the dirt tunnel floor (optimal, flat) high.
#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/world.h"
#include "marsupial_explorer/tsdf/map_io.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <marsupial_explorer/SaveMap.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <string>

namespace {

namespace mmsg = ::marsupial_explorer;

// The stairs of config/worlds/stairs_gallery.yaml: from x = 30 m, 15 steps of 0.27 m run, 4 m wide.
constexpr double kStairsX0 = 30.0, kStairsX1 = 30.0 + 15 * 0.27, kStairsHalfWidth = 2.0;
// Thresholds on the mean fused T^s (class alpha: untraversable 0, optimal 1; config/ground).
constexpr double kMaxStairsMean = 0.3, kMinFloorMean = 0.7;
constexpr std::size_t kMinVoxels = 30;

std::mutex g_mutex;
std::map<std::string, std::string> g_diag;  // trav_tsdf_node's diagnostics, key → value

double diag(const std::string& key) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const auto it = g_diag.find(key);
  return it == g_diag.end() ? -1.0 : std::stod(it->second);
}

void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
  for (const auto& st : m->status) {
    if (st.name.find("traversability TSDF") == std::string::npos) continue;
    std::lock_guard<std::mutex> lock(g_mutex);
    for (const auto& kv : st.values) g_diag[kv.key] = kv.value;
  }
}

bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::WallTime::now() < end && ros::ok()) {
    if (done()) return true;
    ros::WallDuration(0.05).sleep();
  }
  return done();
}

struct Means {
  double sum = 0.0;
  std::size_t n = 0;
  double mean() const { return n ? sum / static_cast<double>(n) : std::nan(""); }
};

TEST(TravTsdfStairs, StairVoxelsLowTunnelFloorHigh) {
  ros::NodeHandle nh, pnh("~");
  double duration_s = 4.0;
  pnh.param("duration_s", duration_s, 4.0);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::Subscriber diag_sub = nh.subscribe("/diagnostics", 20, &onDiagnostics);
  std::map<std::string, ros::Publisher> pubs;
  pubs["/tf"] = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  pubs["/tf_static"] = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  const std::string color = "/ground/camera/color/image_raw",
                    info = "/ground/camera/color/camera_info",
                    depth = "/ground/camera/aligned_depth_to_color/image_raw",
                    lidar = "/ground/lidar/points";
  pubs[color] = nh.advertise<sensor_msgs::Image>(color, 10);
  pubs[info] = nh.advertise<sensor_msgs::CameraInfo>(info, 10);
  pubs[depth] = nh.advertise<sensor_msgs::Image>(depth, 10);
  pubs[lidar] = nh.advertise<sensor_msgs::PointCloud2>(lidar, 5);

  char dir_template[] = "/tmp/me_trav_tsdf_stairs_XXXXXX";
  ASSERT_NE(mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const std::string route = dir + "/route.yaml", bag_path = dir + "/run.bag";
  std::ofstream(route) << "waypoints: [[22.0, 0.0], [28.5, 0.0]]\nspeed_mps: 1.0\n";
  const std::string cmd = std::string(ME_MAKE_BAG) + " --world stairs_gallery --route " + route +
                          " --seed 7 --duration " + std::to_string(duration_s) + " --out " +
                          bag_path + " >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  // Both nodes are up once they subscribe their inputs.
  ASSERT_TRUE(waitFor([&] { return pubs[lidar].getNumSubscribers() > 0; }, 30.0))
      << "semantic_fusion_node does not subscribe " << lidar;
  ASSERT_TRUE(waitFor([&] { return pubs[color].getNumSubscribers() > 0; }, 30.0));
  ASSERT_TRUE(waitFor([] { return diag("clouds_integrated") >= 0.0; }, 30.0))
      << "no diagnostics from trav_tsdf_node";

  std::size_t clouds = 0;
  {
    rosbag::Bag bag(bag_path);
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      if (m.getTopic() == "/tf_static") pubs["/tf_static"].publish(m);
    }
    ros::WallDuration(0.3).sleep();
    for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
      const auto it = pubs.find(m.getTopic());
      if (it == pubs.end() || m.getTopic() == "/tf_static") continue;
      if (m.getTopic() == lidar) {
        ros::WallDuration(0.05).sleep();  // the image set and TF of this stamp are processed
        it->second.publish(m);
        ++clouds;
        ros::WallDuration(0.15).sleep();  // the nodes' queues hold a few clouds
      } else {
        it->second.publish(m);
        if (m.getTopic() == depth) ros::WallDuration(0.02).sleep();
      }
    }
  }
  ASSERT_GT(clouds, 25u);
  // Integration has finished once the count stops changing for 3 s.
  double last = -1.0;
  ros::WallTime since = ros::WallTime::now();
  while ((ros::WallTime::now() - since).toSec() < 3.0 && ros::ok()) {
    const double n = diag("clouds_integrated");
    if (n != last) {
      last = n;
      since = ros::WallTime::now();
    }
    ros::WallDuration(0.1).sleep();
  }
  // Clouds without a recent image set are dropped by semantic_fusion_node; most must get through.
  EXPECT_GE(last, 0.8 * static_cast<double>(clouds)) << last << " of " << clouds;
  EXPECT_EQ(diag("clouds_dropped"), 0.0);

  mmsg::SaveMap save;
  save.request.path = dir + "/map.tsdf";
  ASSERT_TRUE(ros::service::waitForService("save_map", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("save_map", save));
  ASSERT_TRUE(save.response.success) << save.response.message;
  me::Layer layer(me::Layer::Config{0.1, 8});
  me::loadLayer(save.request.path, &layer);

  const me::World world =
      me::World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/stairs_gallery.yaml");
  const me::GroundTruth truth(world);
  Means stairs, floor;
  std::size_t with_ts = 0;
  for (const auto& kv : layer.blocks()) {
    for (std::size_t i = 0; i < kv.second->voxelCount(); ++i) {
      const me::TsdfVoxel& v = kv.second->voxel(i);
      // Occupied (shipped state thresholds: weight >= 1e-4, distance < half a voxel) with T^s.
      if (!(v.weight >= 1e-4f) || !(v.distance < 0.05f) || !(v.traversability_weight > 0.f)) {
        continue;
      }
      ++with_ts;
      const me::Vec3d c = layer.voxelCenter(layer.globalIndex(kv.first, i));
      // A floor voxel: the true floor nearest in height lies within 0.15 m of its centre.
      const auto level = truth.level(c.x(), c.y(), c.z());
      if (!level || std::fabs(c.z() - level->z_m) > 0.15) continue;
      const bool in_stairs = c.x() >= kStairsX0 && c.x() <= kStairsX1 &&
                             std::fabs(c.y()) < kStairsHalfWidth && level->z_m > 0.1;
      if (in_stairs && level->terrain_class == me::TerrainClass::kUntraversable) {
        stairs.sum += v.traversability;
        ++stairs.n;
      } else if (level->terrain_class == me::TerrainClass::kOptimal &&
                 std::fabs(level->z_m) < 0.1 && c.x() < 26.0) {
        floor.sum += v.traversability;
        ++floor.n;
      }
    }
  }
  std::printf(
      "[trav_tsdf_stairs] %zu clouds integrated of %zu sent; %zu occupied voxels with T^s; "
      "stairs: %zu voxels, mean T^s %.3f (<= %.2f); tunnel floor: %zu voxels, mean T^s "
      "%.3f (>= %.2f)\n",
      static_cast<std::size_t>(last), clouds, with_ts, stairs.n, stairs.mean(), kMaxStairsMean,
      floor.n, floor.mean(), kMinFloorMean);
  ASSERT_GE(stairs.n, kMinVoxels) << "the camera saw too little of the stairs";
  ASSERT_GE(floor.n, kMinVoxels) << "the camera saw too little of the tunnel floor";
  EXPECT_LE(stairs.mean(), kMaxStairsMean);
  EXPECT_GE(floor.mean(), kMinFloorMean);
  spinner.stop();
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_trav_tsdf_stairs");
  return RUN_ALL_TESTS();
}
