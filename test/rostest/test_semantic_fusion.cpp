// Drives a running semantic_fusion_node with the RealSense recording: the bag's colour image, its
// depth image aligned here to the colour camera (bag CameraInfos + depth-to-colour extrinsic), the
// bag's colour CameraInfo, and a synthetic 64x1024 LiDAR scan whose points inside the camera's
// view lie on the recorded surfaces. Checks: no error in the diagnostics, only points inside the
// camera's field of view get semantics, and their fraction matches the FOV overlap. Then bad
// input (zero focal length, size mismatch, unknown encoding) is refused and counted.
#include "marsupial_explorer/ros/conversions.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <string>

namespace {

const std::string kBag = std::string(ME_SHARED_DATA_DIR) + "/realsense_depth_color.bag";
const char* kCameraFrame = "ground/camera_color_optical_frame";
const char* kLidarFrame = "ground/lidar";

struct Recording {
  sensor_msgs::Image color, depth;
  sensor_msgs::CameraInfo color_info, depth_info;
  geometry_msgs::Transform color_extrinsic;  // colour stream pose in the depth (reference) frame
};

Recording readBag() {
  Recording r;
  rosbag::Bag bag(kBag, rosbag::bagmode::Read);
  bool depth_seen = false;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    const std::string& t = m.getTopic();
    if (t == "/device_0/sensor_1/Color_0/image/data")
      r.color = *m.instantiate<sensor_msgs::Image>();
    if (t == "/device_0/sensor_0/Depth_0/image/data" && !depth_seen) {
      r.depth = *m.instantiate<sensor_msgs::Image>();
      depth_seen = true;
    }
    if (t == "/device_0/sensor_1/Color_0/info/camera_info")
      r.color_info = *m.instantiate<sensor_msgs::CameraInfo>();
    if (t == "/device_0/sensor_0/Depth_0/info/camera_info")
      r.depth_info = *m.instantiate<sensor_msgs::CameraInfo>();
    if (t == "/device_0/sensor_1/Color_0/tf/0")
      r.color_extrinsic = *m.instantiate<geometry_msgs::Transform>();
  }
  return r;
}

/// Depth registered into the colour camera (16UC1 mm), each depth pixel splatted on 2x2 pixels.
sensor_msgs::Image alignDepth(const Recording& r) {
  const auto& kd = r.depth_info.K;
  const auto& kc = r.color_info.K;
  const auto& q = r.color_extrinsic.rotation;
  const auto& t = r.color_extrinsic.translation;
  Eigen::Isometry3d T_D_C = Eigen::Isometry3d::Identity();
  T_D_C.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  T_D_C.translation() = Eigen::Vector3d(t.x, t.y, t.z);
  const Eigen::Isometry3d T_C_D = T_D_C.inverse();
  const int W = r.color_info.width, H = r.color_info.height;
  std::vector<std::uint16_t> out(W * H, 0);
  const auto* in = reinterpret_cast<const std::uint16_t*>(r.depth.data.data());
  for (int v = 0; v < int(r.depth.height); ++v) {
    for (int u = 0; u < int(r.depth.width); ++u) {
      const std::uint16_t d = in[v * r.depth.step / 2 + u];
      if (d == 0) continue;
      const double z = d * 0.001;
      const Eigen::Vector3d p_C =
          T_C_D * Eigen::Vector3d((u - kd[2]) / kd[0] * z, (v - kd[5]) / kd[4] * z, z);
      const double uc = kc[0] * p_C.x() / p_C.z() + kc[2], vc = kc[4] * p_C.y() / p_C.z() + kc[5];
      const auto mm = static_cast<std::uint16_t>(std::lround(p_C.z() * 1000.0));
      for (int dv = 0; dv < 2; ++dv) {
        for (int du = 0; du < 2; ++du) {
          const int x = int(std::floor(uc)) + du, y = int(std::floor(vc)) + dv;
          if (x < 0 || y < 0 || x >= W || y >= H) continue;
          std::uint16_t& o = out[y * W + x];
          if (o == 0 || mm < o) o = mm;
        }
      }
    }
  }
  sensor_msgs::Image img;
  img.width = W;
  img.height = H;
  img.encoding = "16UC1";
  img.step = W * 2;
  img.data.resize(out.size() * 2);
  std::memcpy(img.data.data(), out.data(), img.data.size());
  return img;
}

struct Scan {
  sensor_msgs::PointCloud2 cloud;
  std::vector<bool> in_fov;  // per point: its direction is inside the colour image
  std::size_t in_fov_count = 0;
};

/// 64 rings (−22.5°..+22.5°) x 1024 azimuths in the LiDAR frame (x forward, z up), at the colour
/// camera's origin. Inside the view the range follows the aligned depth; elsewhere 6 m.
Scan makeScan(const sensor_msgs::CameraInfo& info, const sensor_msgs::Image& depth) {
  Scan s;
  const int rings = 64, cols = 1024;
  s.cloud.height = rings;
  s.cloud.width = cols;
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (int i = 0; i < 4; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    s.cloud.fields.push_back(f);
  }
  s.cloud.point_step = 16;
  s.cloud.row_step = 16 * cols;
  s.cloud.data.resize(s.cloud.row_step * rings);
  const auto* d = reinterpret_cast<const std::uint16_t*>(depth.data.data());
  const auto& K = info.K;
  for (int r = 0; r < rings; ++r) {
    const double el = (-22.5 + 45.0 * r / (rings - 1)) * M_PI / 180.0;
    for (int c = 0; c < cols; ++c) {
      const double az = (c - cols / 2) * 2.0 * M_PI / cols;
      Eigen::Vector3d dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double range = 6.0;
      bool in = false;
      if (dir.x() > 1e-6) {  // optical frame: (−y, −z, x)
        const double u = K[0] * (-dir.y() / dir.x()) + K[2], v = K[4] * (-dir.z() / dir.x()) + K[5];
        in = u > -0.5 && v > -0.5 && u < info.width - 0.5 && v < info.height - 0.5;
        if (in) {
          const std::uint16_t mm = d[std::lround(v) * info.width + std::lround(u)];
          range = mm ? mm * 0.001 / dir.x() : 2.0;  // on the recorded surface
        }
      }
      s.in_fov.push_back(in);
      s.in_fov_count += in;
      const float p[4] = {float(dir.x() * range), float(dir.y() * range), float(dir.z() * range),
                          float(r)};
      std::memcpy(s.cloud.data.data() + (r * cols + c) * 16, p, 16);
    }
  }
  return s;
}

geometry_msgs::TransformStamped staticTf(const std::string& parent, const std::string& child,
                                         const Eigen::Isometry3d& T) {
  geometry_msgs::TransformStamped m;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.header.stamp = ros::Time::now();
  m.transform = me::toMsg(T);
  return m;
}

class SemanticFusionRos : public ::testing::Test {
 protected:
  void SetUp() override {
    rec_ = readBag();
    ASSERT_EQ(rec_.color.encoding, "rgb8");
    ASSERT_EQ(rec_.depth.encoding, "mono16");
    ASSERT_GT(rec_.color_info.K[0], 600.0);
    aligned_ = alignDepth(rec_);
    color_pub_ = nh_.advertise<sensor_msgs::Image>("color/image_raw", 2);
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("depth/image_raw", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("color/camera_info", 2);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("lidar/points", 2);
    out_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>(
        "points_traversability", 2,
        [this](const sensor_msgs::PointCloud2::ConstPtr& m) { out_ = m; });
    diag_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 10, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status)
            if (s.name.find("semantic fusion") != std::string::npos) {
              diag_.clear();
              for (const auto& kv : s.values) diag_[kv.key] = kv.value;
            }
        });
    // map → base_link (a pose away from the origin); LiDAR and camera share an origin on the mast.
    Eigen::Isometry3d T_M_B = Eigen::Isometry3d::Identity();
    T_M_B.translation() << 3.0, -1.0, 0.0;
    T_M_B.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d T_B_L = Eigen::Isometry3d::Identity();
    T_B_L.translation() << 0.2, 0.0, 0.6;
    Eigen::Isometry3d T_L_C = Eigen::Isometry3d::Identity();  // optical: z fwd, x right, y down
    T_L_C.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_M_L_ = T_M_B * T_B_L;
    tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{
        staticTf("map", "ground/base_link", T_M_B),
        staticTf("ground/base_link", kLidarFrame, T_B_L),
        staticTf(kLidarFrame, kCameraFrame, T_L_C)});
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    while (ros::ok() && ros::WallTime::now() < deadline &&
           (color_pub_.getNumSubscribers() == 0 || depth_pub_.getNumSubscribers() == 0 ||
            info_pub_.getNumSubscribers() == 0 || cloud_pub_.getNumSubscribers() == 0)) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(cloud_pub_.getNumSubscribers(), 0u) << "semantic_fusion_node did not subscribe";
  }

  void publishImages(const sensor_msgs::Image& color, const sensor_msgs::Image& depth,
                     const sensor_msgs::CameraInfo& info, const ros::Time& stamp) {
    sensor_msgs::Image c = color, d = depth;
    sensor_msgs::CameraInfo i = info;
    c.header.stamp = d.header.stamp = i.header.stamp = stamp;
    c.header.frame_id = d.header.frame_id = i.header.frame_id = kCameraFrame;
    color_pub_.publish(c);
    depth_pub_.publish(d);
    info_pub_.publish(i);
    spinFor(5);
  }

  void spinFor(int ticks) {
    for (int k = 0; k < ticks; ++k) {
      ros::WallDuration(0.02).sleep();
      ros::spinOnce();
    }
  }

  /// Publishes image sets and a cloud 50 ms later until `done` or the deadline.
  void publishUntil(const sensor_msgs::Image& color, const sensor_msgs::Image& depth,
                    const sensor_msgs::CameraInfo& info, const sensor_msgs::PointCloud2& cloud,
                    const std::function<bool()>& done, double timeout_s,
                    const std::string& cloud_frame = kLidarFrame) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && !done() && ros::WallTime::now() < deadline) {
      const ros::Time stamp = ros::Time::now();
      publishImages(color, depth, info, stamp);
      sensor_msgs::PointCloud2 p = cloud;
      p.header.stamp = stamp + ros::Duration(0.05);
      p.header.frame_id = cloud_frame;
      cloud_pub_.publish(p);
      spinFor(10);
    }
  }

  std::size_t dropped(const std::string& key) {
    const auto it = diag_.find(key);
    return it == diag_.end() ? 0 : std::stoul(it->second);
  }

  ros::NodeHandle nh_;
  Recording rec_;
  sensor_msgs::Image aligned_;
  ros::Publisher color_pub_, depth_pub_, info_pub_, cloud_pub_;
  ros::Subscriber out_sub_, diag_sub_;
  tf2_ros::StaticTransformBroadcaster tf_;
  Eigen::Isometry3d T_M_L_;
  sensor_msgs::PointCloud2::ConstPtr out_;
  std::map<std::string, std::string> diag_;
};

TEST_F(SemanticFusionRos, RealRecordingLabelsExactlyThePointsInView) {
  const Scan scan = makeScan(rec_.color_info, aligned_);
  const double overlap = double(scan.in_fov_count) / scan.in_fov.size();
  ASSERT_GT(overlap, 0.05);
  publishUntil(
      rec_.color, aligned_, rec_.color_info, scan.cloud, [&] { return bool(out_); }, 30.0);
  ASSERT_TRUE(out_) << "no points_traversability";
  ASSERT_EQ(out_->width * out_->height, scan.in_fov.size());
  EXPECT_EQ(out_->header.frame_id, "map");
  ASSERT_EQ(out_->fields.size(), 6u);
  const char* names[6] = {"x", "y", "z", "intensity", "traversability", "label"};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out_->fields[i].name, names[i]);
  EXPECT_EQ(out_->fields[5].datatype, sensor_msgs::PointField::UINT8);
  std::size_t labelled = 0, outside_labelled = 0, per_class[4] = {0, 0, 0, 0};
  double max_pos_err = 0.0;
  for (std::size_t i = 0; i < scan.in_fov.size(); ++i) {
    const std::uint8_t* p = out_->data.data() + i * out_->point_step;
    float f[5];
    std::memcpy(f, p, sizeof(f));
    const std::uint8_t label = p[out_->fields[5].offset];
    float in[3];
    std::memcpy(in, scan.cloud.data.data() + i * 16, 12);
    const Eigen::Vector3d p_M = T_M_L_ * Eigen::Vector3d(in[0], in[1], in[2]);
    max_pos_err = std::max(max_pos_err, (p_M - Eigen::Vector3d(f[0], f[1], f[2])).norm());
    if (label == 255) {
      EXPECT_TRUE(std::isnan(f[4])) << i;
      continue;
    }
    ASSERT_LT(label, 4) << i;
    ++per_class[label];
    EXPECT_GE(f[4], 0.f);
    EXPECT_LE(f[4], 1.f);
    ++labelled;
    if (!scan.in_fov[i]) ++outside_labelled;
  }
  EXPECT_LT(max_pos_err, 1e-3) << "output is not the input in the map frame";
  EXPECT_EQ(outside_labelled, 0u) << "points outside the camera's view got semantics";
  const double fraction = double(labelled) / scan.in_fov.size();
  EXPECT_GT(fraction, 0.9 * overlap) << "overlap " << overlap;
  EXPECT_LE(fraction, overlap);
  std::printf("[ INFO     ] FOV overlap %.4f, labelled fraction %.4f, classes %zu %zu %zu %zu\n",
              overlap, fraction, per_class[0], per_class[1], per_class[2], per_class[3]);
  // Diagnostics of a clean run: nothing dropped, the same fraction.
  diag_.clear();
  publishUntil(
      rec_.color, aligned_, rec_.color_info, scan.cloud, [&] { return !diag_.empty(); }, 10.0);
  ASSERT_FALSE(diag_.empty()) << "no diagnostics";
  EXPECT_EQ(dropped("dropped"), 0u);
  EXPECT_NEAR(std::stod(diag_["fraction with semantics"]), fraction, 0.01);
}

TEST_F(SemanticFusionRos, BadInputIsRefusedAndCounted) {
  const Scan scan = makeScan(rec_.color_info, aligned_);
  sensor_msgs::CameraInfo zero = rec_.color_info;
  zero.K[0] = 0.0;
  publishUntil(
      rec_.color, aligned_, zero, scan.cloud,
      [&] { return dropped("dropped: bad image set") >= 1; }, 15.0);
  EXPECT_GE(dropped("dropped: bad image set"), 1u) << "zero focal length accepted";
  const std::size_t before = dropped("dropped: bad image set");
  sensor_msgs::Image small = aligned_;
  small.width = 320;
  small.step = 640;
  publishUntil(
      rec_.color, small, rec_.color_info, scan.cloud,
      [&] { return dropped("dropped: bad image set") > before; }, 15.0);
  EXPECT_GT(dropped("dropped: bad image set"), before) << "size mismatch accepted";
  const std::size_t before2 = dropped("dropped: bad image set");
  sensor_msgs::Image yuv = rec_.color;
  yuv.encoding = "yuv422";
  publishUntil(
      yuv, aligned_, rec_.color_info, scan.cloud,
      [&] { return dropped("dropped: bad image set") > before2; }, 15.0);
  EXPECT_GT(dropped("dropped: bad image set"), before2) << "unknown encoding accepted";
  // A cloud in a frame TF does not know: refused, counted as missing TF.
  publishUntil(
      rec_.color, aligned_, rec_.color_info, scan.cloud,
      [&] { return dropped("dropped: missing TF") >= 1; }, 15.0, "ground/unknown_lidar");
  EXPECT_GE(dropped("dropped: missing TF"), 1u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_semantic_fusion");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
