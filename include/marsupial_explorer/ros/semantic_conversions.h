// Conversions of semantic_fusion_node between ROS messages and the semantics core: CameraInfo →
// CameraModel::Config, images → cv::Mat by encoding, PointCloud2 ↔ LiDAR / semantic points.
// Each throws std::invalid_argument naming the cause (zero focal length, unknown encoding,
// missing field, ...). Pure functions, thread-safe.
#pragma once

#include "marsupial_explorer/semantics/camera_model.h"
#include "marsupial_explorer/semantics/semantic_projector.h"

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <opencv2/core.hpp>

#include <vector>

namespace me {

/// K, size and D of a CameraInfo; an empty D or all-zero D means no distortion.
CameraModel::Config cameraConfigFromMsg(const sensor_msgs::CameraInfo& info);

/// rgb8 / bgr8 / rgba8 / bgra8 → CV_8UC3 in R G B order.
cv::Mat rgbFromMsg(const sensor_msgs::Image& image);
/// 16UC1 / mono16 (× scale_m) or 32FC1 [m] → CV_32FC1 metres, 0 = no return.
cv::Mat depthFromMsg(const sensor_msgs::Image& image, double scale_m);
/// mono8 / 8UC1 / mono16 / 16UC1 ids → CV_8UC1 or CV_16UC1 (a view of the message data copied).
cv::Mat labelIdsFromMsg(const sensor_msgs::Image& image);

/// x, y, z and intensity (optional, else 0) of every point with a finite x, y, z, through
/// decodeCloud() (ros/cloud_decode.h); the others are counted in `nonfinite`. Throws
/// std::invalid_argument with the decoder's reason on a malformed cloud.
std::vector<PointXyzi> lidarPointsFromMsg(const sensor_msgs::PointCloud2& cloud,
                                          std::size_t* nonfinite = nullptr);
/// Unorganised cloud with fields x y z intensity traversability (float32) label (uint8).
sensor_msgs::PointCloud2 toMsg(const std::vector<SemanticPoint>& points,
                               const std_msgs::Header& header);

}  // namespace me
