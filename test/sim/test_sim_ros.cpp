// The ROS side of the simulator without a master: the real Luminar bag and our simulated cloud
// read through the same PointCloud2 field parser, message conversions, and make_bag determinism.
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/ros/sim_conversions.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/robot_model.h"

#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

namespace me {
namespace {

TEST(SimRos, RealLuminarBagThroughTheSharedFieldParser) {
  rosbag::Bag bag(std::string(ME_SHARED_DATA_DIR) + "/luminar_highway_lidar.bag");
  rosbag::View view(bag, rosbag::TopicQuery("/luminar_pointcloud"));
  int clouds = 0;
  for (const rosbag::MessageInstance& mi : view) {
    const auto msg = mi.instantiate<sensor_msgs::PointCloud2>();
    ASSERT_TRUE(msg);
    const PointCloudLayout layout = layoutOf(*msg);
    EXPECT_EQ(layout.find("intensity")->offset, 16u);  // not packed right after z
    const std::vector<XyziPoint> pts = readXyzi(layout, msg->data.data(), msg->data.size());
    EXPECT_GT(pts.size(), 30000u);
    // The road is the most populated 0.1 m height bin near the sensor (data README: z ≈ -3.1 m).
    std::vector<int> histogram(100, 0);  // z in [-5, 5)
    for (const XyziPoint& p : pts) {
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.intensity));
      const int bin = static_cast<int>(std::floor((p.z + 5.0f) * 10.0f));
      if (std::hypot(p.x, p.y) < 40.0f && bin >= 0 && bin < 100) ++histogram[bin];
    }
    const auto mode = std::max_element(histogram.begin(), histogram.end()) - histogram.begin();
    EXPECT_NEAR(-5.0 + 0.1 * (mode + 0.5), -3.1, 0.3);
    ++clouds;
  }
  EXPECT_EQ(clouds, 5);
}

TEST(SimRos, SimulatedCloudThroughTheSharedFieldParser) {
  const World w =
      World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/tunnel_junction.yaml");
  const LidarScan scan =
      LidarModel().scan(w, makeTransformXyzYaw(3, 0, 0, 0) * RobotModel::husky().T_B_L(), 4);
  const sensor_msgs::PointCloud2 msg = toPointCloud2(scan, "ground/lidar", ros::Time(5.0));
  EXPECT_EQ(msg.height, 64u);
  EXPECT_EQ(msg.width, 1024u);
  EXPECT_FALSE(msg.is_dense);
  const std::vector<XyziPoint> pts = readXyzi(layoutOf(msg), msg.data.data(), msg.data.size());
  ASSERT_EQ(pts.size(), scan.points.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const LidarPoint& p = scan.points[k];
    if (!std::isfinite(p.x)) {
      EXPECT_TRUE(std::isnan(pts[k].x));
      continue;
    }
    EXPECT_EQ(pts[k].x, p.x);
    EXPECT_EQ(pts[k].z, p.z);
    EXPECT_EQ(pts[k].intensity, p.intensity);
  }
  std::uint16_t ring;
  std::memcpy(&ring, msg.data.data() + (7 * 1024 + 3) * 24 + 20, 2);
  EXPECT_EQ(ring, 7);
}

TEST(SimRos, CameraInfoCarriesTheTrueIntrinsics) {
  const RgbdModel cam;
  const sensor_msgs::CameraInfo info =
      toCameraInfo(cam.intrinsics(), "ground/camera_color_optical_frame", ros::Time(1.0));
  EXPECT_EQ(info.width, 640u);
  EXPECT_DOUBLE_EQ(info.K[0], cam.intrinsics().fx);
  EXPECT_DOUBLE_EQ(info.K[2], 319.5);
  EXPECT_DOUBLE_EQ(info.P[5], cam.intrinsics().fy);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int makeBag(const std::string& args) {
  return std::system((std::string(ME_MAKE_BAG) + " " + args + " >/dev/null 2>&1").c_str());
}

TEST(SimRos, SameSeedGivesAByteIdenticalBag) {
  const std::string dir = ::testing::TempDir();
  const std::string a = dir + "/me_sim_a.bag", b = dir + "/me_sim_b.bag", c = dir + "/me_sim_c.bag";
  const std::string common = " --world mixed_terrain --route auto --duration 1.0 ";
  ASSERT_EQ(makeBag(common + "--seed 7 --out " + a), 0);
  ASSERT_EQ(makeBag(common + "--seed 7 --out " + b), 0);
  ASSERT_EQ(makeBag(common + "--seed 8 --out " + c), 0);
  const std::string bytes_a = slurp(a);
  EXPECT_GT(bytes_a.size(), 1000000u);
  EXPECT_TRUE(bytes_a == slurp(b)) << "same seed, different bytes";
  EXPECT_FALSE(bytes_a == slurp(c)) << "another seed, same bytes";
  std::remove(a.c_str());
  std::remove(b.c_str());
  std::remove(c.c_str());
}

TEST(SimRos, MakeBagRejectsBadInput) {
  EXPECT_EQ(makeBag("--help"), 0);
  EXPECT_NE(makeBag("--world no_such_world --out /tmp/x.bag"), 0);
  EXPECT_NE(makeBag("--world stairs_gallery"), 0);  // no --out
  EXPECT_NE(makeBag("--world stairs_gallery --duration -1 --out /tmp/x.bag"), 0);
  EXPECT_NE(makeBag("--world stairs_gallery --route /nonexistent.yaml --out /tmp/x.bag"), 0);
  EXPECT_NE(makeBag("--world stairs_gallery --compression zip --out /tmp/x.bag"), 0);
  EXPECT_NE(makeBag("--bogus-option"), 0);
}

}  // namespace
}  // namespace me
