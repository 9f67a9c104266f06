#include "marsupial_explorer/ros/semantic_conversions.h"

#include "marsupial_explorer/ros/cloud_decode.h"

#include <sensor_msgs/image_encodings.h>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <stdexcept>
#include <string>

namespace me {

namespace enc = sensor_msgs::image_encodings;

CameraModel::Config cameraConfigFromMsg(const sensor_msgs::CameraInfo& info) {
  CameraModel::Config c;
  c.width = static_cast<int>(info.width);
  c.height = static_cast<int>(info.height);
  c.fx = info.K[0];
  c.cx = info.K[2];
  c.fy = info.K[4];
  c.cy = info.K[5];
  if (!(c.fx > 0.0) || !(c.fy > 0.0)) {
    throw std::invalid_argument("camera_info has a zero or invalid focal length (K[0] = " +
                                std::to_string(c.fx) + ", K[4] = " + std::to_string(c.fy) + ")");
  }
  if (c.width <= 0 || c.height <= 0) {
    throw std::invalid_argument("camera_info has no image size (width/height 0)");
  }
  bool zero = true;
  for (double d : info.D) zero = zero && d == 0.0;
  if (zero) {
    c.distortion_model = "";  // whatever the name, nothing to undo
  } else {
    c.distortion_model = info.distortion_model;
    c.distortion = info.D;
  }
  try {
    c.validate();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("camera_info: ") + e.what());
  }
  return c;
}

namespace {
cv::Mat wrap(const sensor_msgs::Image& m, int type) {
  const std::size_t elem = CV_ELEM_SIZE(type);
  if (m.step < m.width * elem || m.data.size() < std::size_t(m.step) * m.height) {
    throw std::invalid_argument("image '" + m.encoding + "' has too little data for its size");
  }
  if (m.is_bigendian && elem / CV_MAT_CN(type) > 1) {
    throw std::invalid_argument("big-endian " + m.encoding + " images are not supported");
  }
  return cv::Mat(static_cast<int>(m.height), static_cast<int>(m.width), type,
                 const_cast<std::uint8_t*>(m.data.data()), m.step);
}
}  // namespace

cv::Mat rgbFromMsg(const sensor_msgs::Image& m) {
  cv::Mat out;
  if (m.encoding == enc::RGB8) {
    out = wrap(m, CV_8UC3).clone();
  } else if (m.encoding == enc::BGR8) {
    cv::cvtColor(wrap(m, CV_8UC3), out, cv::COLOR_BGR2RGB);
  } else if (m.encoding == enc::RGBA8) {
    cv::cvtColor(wrap(m, CV_8UC4), out, cv::COLOR_RGBA2RGB);
  } else if (m.encoding == enc::BGRA8) {
    cv::cvtColor(wrap(m, CV_8UC4), out, cv::COLOR_BGRA2RGB);
  } else {
    throw std::invalid_argument("colour image has unknown encoding '" + m.encoding +
                                "' (expected rgb8, bgr8, rgba8 or bgra8)");
  }
  return out;
}

cv::Mat depthFromMsg(const sensor_msgs::Image& m, double scale_m) {
  cv::Mat out;
  if (m.encoding == enc::TYPE_16UC1 || m.encoding == enc::MONO16) {
    wrap(m, CV_16UC1).convertTo(out, CV_32FC1, scale_m);
  } else if (m.encoding == enc::TYPE_32FC1) {
    out = wrap(m, CV_32FC1).clone();
  } else {
    throw std::invalid_argument("depth image has unknown encoding '" + m.encoding +
                                "' (expected 16UC1, mono16 or 32FC1)");
  }
  return out;
}

cv::Mat labelIdsFromMsg(const sensor_msgs::Image& m) {
  if (m.encoding == enc::MONO8 || m.encoding == enc::TYPE_8UC1) return wrap(m, CV_8UC1).clone();
  if (m.encoding == enc::MONO16 || m.encoding == enc::TYPE_16UC1) {
    return wrap(m, CV_16UC1).clone();
  }
  throw std::invalid_argument("label image has unknown encoding '" + m.encoding +
                              "' (expected mono8 or mono16)");
}

std::vector<PointXyzi> lidarPointsFromMsg(const sensor_msgs::PointCloud2& cloud,
                                          std::size_t* nonfinite) {
  const DecodedCloud c = decodeCloud(cloud, {{"intensity", false}});
  if (!c.ok()) throw std::invalid_argument(c.error);
  std::vector<PointXyzi> points(c.points.size());
  const std::vector<float>& intensity = c.extra[0];
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3f& p = c.points[i];
    points[i] = PointXyzi{p.x(), p.y(), p.z(), intensity.empty() ? 0.f : intensity[i]};
  }
  if (nonfinite) *nonfinite = c.nonfinite;
  return points;
}

sensor_msgs::PointCloud2 toMsg(const std::vector<SemanticPoint>& points,
                               const std_msgs::Header& header) {
  sensor_msgs::PointCloud2 m;
  m.header = header;
  m.height = 1;
  m.width = static_cast<std::uint32_t>(points.size());
  const char* names[5] = {"x", "y", "z", "intensity", "traversability"};
  for (int i = 0; i < 5; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  sensor_msgs::PointField label;
  label.name = "label";
  label.offset = 20;
  label.datatype = sensor_msgs::PointField::UINT8;
  label.count = 1;
  m.fields.push_back(label);
  m.point_step = 24;  // 21 bytes of fields, padded for alignment
  m.row_step = m.point_step * m.width;
  m.is_bigendian = false;
  m.is_dense = false;
  m.data.assign(std::size_t(m.row_step), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* p = m.data.data() + i * m.point_step;
    const SemanticPoint& s = points[i];
    const float f[5] = {s.x, s.y, s.z, s.intensity, s.traversability};
    std::memcpy(p, f, sizeof(f));
    p[20] = s.label;
  }
  return m;
}

}  // namespace me
