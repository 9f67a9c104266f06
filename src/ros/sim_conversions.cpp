#include "marsupial_explorer/ros/sim_conversions.h"

#include "marsupial_explorer/ros/conversions.h"

#include <sensor_msgs/image_encodings.h>

#include <cstring>

namespace me {
namespace {

sensor_msgs::PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

template <typename T>
void put(std::uint8_t* dst, T v) {
  std::memcpy(dst, &v, sizeof(T));
}

sensor_msgs::Image image(const RgbdFrame& f, const std::string& frame_id, const ros::Time& stamp,
                         const std::string& encoding, std::uint32_t bytes_per_pixel,
                         const void* data) {
  sensor_msgs::Image m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.height = static_cast<std::uint32_t>(f.K.height);
  m.width = static_cast<std::uint32_t>(f.K.width);
  m.encoding = encoding;
  m.is_bigendian = 0;
  m.step = m.width * bytes_per_pixel;
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  std::memcpy(m.data.data(), data, m.data.size());
  return m;
}

}  // namespace

sensor_msgs::PointCloud2 toPointCloud2(const LidarScan& scan, const std::string& frame_id,
                                       const ros::Time& stamp) {
  using sensor_msgs::PointField;
  sensor_msgs::PointCloud2 m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.height = static_cast<std::uint32_t>(scan.height);
  m.width = static_cast<std::uint32_t>(scan.width);
  m.fields = {field("x", 0, PointField::FLOAT32), field("y", 4, PointField::FLOAT32),
              field("z", 8, PointField::FLOAT32), field("intensity", 12, PointField::FLOAT32),
              field("t", 16, PointField::UINT32), field("ring", 20, PointField::UINT16)};
  m.is_bigendian = false;
  m.point_step = 24;
  m.row_step = m.point_step * m.width;
  m.is_dense = false;
  m.data.assign(static_cast<std::size_t>(m.row_step) * m.height, 0);
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    std::uint8_t* d = m.data.data() + i * m.point_step;
    put(d + 0, p.x);
    put(d + 4, p.y);
    put(d + 8, p.z);
    put(d + 12, p.intensity);
    put(d + 16, p.t_ns);
    put(d + 20, p.ring);
  }
  return m;
}

PointCloudLayout layoutOf(const sensor_msgs::PointCloud2& msg) {
  PointCloudLayout l;
  l.width = msg.width;
  l.height = msg.height;
  l.point_step = msg.point_step;
  l.row_step = msg.row_step;
  l.is_bigendian = msg.is_bigendian;
  for (const auto& f : msg.fields) l.fields.push_back({f.name, f.offset, f.datatype, f.count});
  return l;
}

sensor_msgs::Image toColorImage(const RgbdFrame& f, const std::string& frame_id,
                                const ros::Time& stamp) {
  return image(f, frame_id, stamp, sensor_msgs::image_encodings::RGB8, 3, f.rgb.data());
}

sensor_msgs::Image toDepthImage(const RgbdFrame& f, const std::string& frame_id,
                                const ros::Time& stamp) {
  return image(f, frame_id, stamp, sensor_msgs::image_encodings::TYPE_16UC1, 2, f.depth_mm.data());
}

sensor_msgs::Image toLabelImage(const RgbdFrame& f, const std::string& frame_id,
                                const ros::Time& stamp) {
  return image(f, frame_id, stamp, sensor_msgs::image_encodings::MONO8, 1, f.labels.data());
}

sensor_msgs::CameraInfo toCameraInfo(const CameraIntrinsics& K, const std::string& frame_id,
                                     const ros::Time& stamp) {
  sensor_msgs::CameraInfo m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.width = static_cast<std::uint32_t>(K.width);
  m.height = static_cast<std::uint32_t>(K.height);
  m.distortion_model = "plumb_bob";
  m.D = {0.0, 0.0, 0.0, 0.0, 0.0};
  m.K = {K.fx, 0.0, K.cx, 0.0, K.fy, K.cy, 0.0, 0.0, 1.0};
  m.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  m.P = {K.fx, 0.0, K.cx, 0.0, 0.0, K.fy, K.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return m;
}

geometry_msgs::TransformStamped toTransformStamped(const Transform& T, const std::string& parent,
                                                   const std::string& child,
                                                   const ros::Time& stamp) {
  geometry_msgs::TransformStamped m;
  m.header.frame_id = parent;
  m.header.stamp = stamp;
  m.child_frame_id = child;
  m.transform = toMsg(T);
  return m;
}

geometry_msgs::PoseStamped toPoseStamped(const Transform& T, const std::string& frame_id,
                                         const ros::Time& stamp) {
  geometry_msgs::PoseStamped m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  const Quatd q(T.linear());
  m.pose.position.x = T.translation().x();
  m.pose.position.y = T.translation().y();
  m.pose.position.z = T.translation().z();
  m.pose.orientation.x = q.x();
  m.pose.orientation.y = q.y();
  m.pose.orientation.z = q.z();
  m.pose.orientation.w = q.w();
  return m;
}

nav_msgs::Odometry toOdometry(const Transform& T_O_B, double v_x, double w_z,
                              const std::string& odom_frame, const std::string& base_frame,
                              const ros::Time& stamp) {
  nav_msgs::Odometry m;
  m.header.frame_id = odom_frame;
  m.header.stamp = stamp;
  m.child_frame_id = base_frame;
  m.pose.pose = toPoseStamped(T_O_B, odom_frame, stamp).pose;
  m.twist.twist.linear.x = v_x;
  m.twist.twist.angular.z = w_z;
  for (int i = 0; i < 6; ++i) {
    m.pose.covariance[i * 7] = i < 3 ? 1e-4 : 1e-5;
    m.twist.covariance[i * 7] = i < 3 ? 1e-4 : 1e-5;
  }
  return m;
}

}  // namespace me
