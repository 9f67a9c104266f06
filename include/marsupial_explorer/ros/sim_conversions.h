// toMsg conversions of the simulator's sensor data (LiDAR scans, RGB-D frames, poses) into the
// standard ROS messages make_bag writes, and the PointCloud2 layout for the shared field parser.
// Pure functions; thread-safe. Padding bytes are zero, so equal inputs give equal bytes.
#pragma once

#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/point_cloud_fields.h"
#include "marsupial_explorer/sim/rgbd_model.h"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>

namespace me {

/// Ouster-like organised cloud: x, y, z, intensity float32 (0, 4, 8, 12), t uint32 (16),
/// ring uint16 (20), point_step 24; height = rings, width = columns; is_dense = false.
sensor_msgs::PointCloud2 toPointCloud2(const LidarScan& scan, const std::string& frame_id,
                                       const ros::Time& stamp);
/// The field descriptors of a PointCloud2, for readXyzi().
PointCloudLayout layoutOf(const sensor_msgs::PointCloud2& msg);

sensor_msgs::Image toColorImage(const RgbdFrame& f, const std::string& frame_id,
                                const ros::Time& stamp);  //!< rgb8
sensor_msgs::Image toDepthImage(const RgbdFrame& f, const std::string& frame_id,
                                const ros::Time& stamp);  //!< 16UC1 [mm]
sensor_msgs::Image toLabelImage(const RgbdFrame& f, const std::string& frame_id,
                                const ros::Time& stamp);  //!< mono8 TerrainClass, 255 = none
/// plumb_bob with zero distortion, K / P from the intrinsics, R = I.
sensor_msgs::CameraInfo toCameraInfo(const CameraIntrinsics& K, const std::string& frame_id,
                                     const ros::Time& stamp);

geometry_msgs::TransformStamped toTransformStamped(const Transform& T_parent_child,
                                                   const std::string& parent,
                                                   const std::string& child,
                                                   const ros::Time& stamp);
geometry_msgs::PoseStamped toPoseStamped(const Transform& T, const std::string& frame_id,
                                         const ros::Time& stamp);
/// Pose T_odom_base with the body-frame twist (linear x, angular z) given.
nav_msgs::Odometry toOdometry(const Transform& T_O_B, double v_x_mps, double w_z_radps,
                              const std::string& odom_frame, const std::string& base_frame,
                              const ros::Time& stamp);

}  // namespace me
