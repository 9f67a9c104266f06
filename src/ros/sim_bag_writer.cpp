#include "marsupial_explorer/ros/sim_bag_writer.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/ros/sim_conversions.h"
#include "marsupial_explorer/sim/ground_truth.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/rgbd_model.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"

#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace me {
namespace {

enum class Stream : int { kOdom = 0, kLidar = 1, kCamera = 2 };

struct Event {
  std::uint64_t t_ns;
  Stream stream;
  std::uint64_t index;
};

std::vector<Event> schedule(const SimBagConfig& c) {
  std::vector<Event> events;
  const auto add = [&](Stream s, double rate) {
    for (std::uint64_t i = 0;; ++i) {
      const auto t = static_cast<std::uint64_t>(std::llround(1e9 * i / rate));
      if (t >= static_cast<std::uint64_t>(std::llround(c.duration_s * 1e9))) break;
      events.push_back({t, s, i});
    }
  };
  add(Stream::kOdom, c.odom_rate_hz);
  add(Stream::kLidar, c.lidar_rate_hz);
  add(Stream::kCamera, c.camera_rate_hz);
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.stream < b.stream;
  });
  return events;
}

std::uint64_t streamSeed(std::uint64_t seed, Stream s, std::uint64_t i) {
  SplitMix64 g(seed ^ (static_cast<std::uint64_t>(s) << 56) ^ (i * 0x9E3779B97F4A7C15ull));
  return g.next();
}

}  // namespace

void SimBagConfig::validate() const {
  checkNotEmpty(world_file, "world");
  checkNotEmpty(out, "out");
  checkNotEmpty(route, "route");
  check(duration_s, GT, 0.0, "duration");
  check(duration_s, LE, 3600.0, "duration");
  check(speed_mps, GT, 0.0, "speed");
  check(lidar_rate_hz, GT, 0.0, "lidar_rate_hz");
  check(camera_rate_hz, GT, 0.0, "camera_rate_hz");
  check(odom_rate_hz, GT, 0.0, "odom_rate_hz");
  checkOneOf(compression, {"none", "lz4", "bz2"}, "compression");
  check(odom_scale_noise, GE, 0.0, "odom_scale_noise");
  check(odom_yaw_noise_rad_per_m, GE, 0.0, "odom_yaw_noise");
  check(start_time_s, GT, 0.0, "start_time");
}

namespace {

/// The route's way points and speed: the world's own route, or a route file's.
std::vector<Vec2d> routeOf(const World& world, const SimBagConfig& c, double* speed) {
  *speed = c.speed_mps;
  if (c.route != "auto") {
    const RouteFile rf = readRouteFile(c.route);
    if (rf.speed_mps > 0.0) *speed = rf.speed_mps;
    return rf.waypoints;
  }
  if (world.info().route.empty()) {
    throw std::runtime_error("world '" + world.info().name +
                             "' has no route: give --route <file.yaml>");
  }
  return world.info().route;
}

/// The static transforms, latched as a recorder writes them.
void writeStatics(rosbag::Bag* bag, const RobotModel& robot, const ros::Time& t0) {
  tf2_msgs::TFMessage statics;
  statics.transforms = {toTransformStamped(Transform::Identity(), kSimMapFrame, kSimOdomFrame, t0),
                        toTransformStamped(robot.T_B_L(), kSimBaseFrame, kSimLidarFrame, t0),
                        toTransformStamped(robot.T_B_C(), kSimBaseFrame, kSimCameraFrame, t0)};
  auto latched = boost::make_shared<std::map<std::string, std::string>>();
  // A custom connection header replaces rosbag's own, so it carries the type fields too.
  (*latched)["type"] = ros::message_traits::datatype<tf2_msgs::TFMessage>();
  (*latched)["md5sum"] = ros::message_traits::md5sum<tf2_msgs::TFMessage>();
  (*latched)["message_definition"] = ros::message_traits::definition<tf2_msgs::TFMessage>();
  (*latched)["latching"] = "1";
  (*latched)["callerid"] = "/make_bag";
  bag->write("/tf_static", t0, statics, latched);
}

}  // namespace

SimBagStats writeSimBag(const SimBagConfig& c, const SimBagProgress& progress) {
  c.validate();
  const World world = World::fromYamlFile(c.world_file);
  const GroundTruth gt(world);
  const RobotModel robot = RobotModel::husky();
  double speed = 0.0;
  const std::vector<Vec2d> waypoints = routeOf(world, c, &speed);
  GroundTrajectory::Config tc;
  tc.speed_mps = speed;
  const GroundTrajectory traj(gt, robot, waypoints, world.info().start_W.z(), tc);
  const LidarModel lidar;
  const RgbdModel camera;
  OdometryModel::Config oc;
  oc.scale_noise = c.odom_scale_noise;
  oc.yaw_noise_rad_per_m = c.odom_yaw_noise_rad_per_m;
  OdometryModel odom(oc, c.seed);

  rosbag::Bag bag;
  try {
    bag.open(c.out, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot write bag '" + c.out + "': " + e.what());
  }
  bag.setCompression(c.compression == "lz4"   ? rosbag::compression::LZ4
                     : c.compression == "bz2" ? rosbag::compression::BZ2
                                              : rosbag::compression::Uncompressed);
  SimBagStats stats;
  stats.route_length_m = traj.lengthM();
  const auto write = [&](const std::string& topic, const ros::Time& t, const auto& msg) {
    bag.write(topic, t, msg);
    ++stats.messages[topic];
  };
  const auto stampOf = [&](std::uint64_t t_ns) {
    ros::Time t;
    t.fromNSec(static_cast<std::uint64_t>(std::llround(c.start_time_s * 1e9)) + t_ns);
    return t;
  };
  writeStatics(&bag, robot, stampOf(0));
  ++stats.messages["/tf_static"];

  const double dt_odom = 1.0 / c.odom_rate_hz;
  for (const Event& e : schedule(c)) {
    const double t_s = e.t_ns * 1e-9;
    const ros::Time stamp = stampOf(e.t_ns);
    const Transform T_W_B = traj.pose(t_s);
    switch (e.stream) {
      case Stream::kOdom: {
        const Transform T_O_B = odom.update(T_W_B);
        const double yaw_rate = wrapAngle(yawOf(traj.pose(t_s + dt_odom)) - yawOf(T_W_B)) / dt_odom;
        write(kSimOdomTopic, stamp,
              toOdometry(T_O_B, traj.speed(t_s), yaw_rate, kSimOdomFrame, kSimBaseFrame, stamp));
        tf2_msgs::TFMessage tf;
        tf.transforms = {toTransformStamped(T_O_B, kSimOdomFrame, kSimBaseFrame, stamp)};
        write("/tf", stamp, tf);
        write(kSimTruePoseTopic, stamp, toPoseStamped(T_W_B, kSimMapFrame, stamp));
        break;
      }
      case Stream::kLidar: {
        const LidarScan scan =
            lidar.scan(world, T_W_B * robot.T_B_L(), streamSeed(c.seed, e.stream, e.index));
        write(kSimLidarTopic, stamp, toPointCloud2(scan, kSimLidarFrame, stamp));
        if (progress) progress(t_s, stats);
        break;
      }
      case Stream::kCamera: {
        const RgbdFrame f =
            camera.render(world, T_W_B * robot.T_B_C(), streamSeed(c.seed, e.stream, e.index));
        write(kSimColorTopic, stamp, toColorImage(f, kSimCameraFrame, stamp));
        write(kSimColorInfoTopic, stamp, toCameraInfo(f.K, kSimCameraFrame, stamp));
        write(kSimDepthTopic, stamp, toDepthImage(f, kSimCameraFrame, stamp));
        write(kSimDepthInfoTopic, stamp, toCameraInfo(f.K, kSimCameraFrame, stamp));
        write(kSimClassImageTopic, stamp, toLabelImage(f, kSimCameraFrame, stamp));
        break;
      }
    }
  }
  bag.close();
  stats.distance_driven_m = std::min(traj.lengthM(), speed * c.duration_s);
  return stats;
}

}  // namespace me
