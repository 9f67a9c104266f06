// The five scans of the real Luminar recording (../shared/data/real/luminar_highway_lidar.bag,
// topic /luminar_pointcloud, sensor frame), for the co-localization test and benchmark.
#pragma once

#include "marsupial_explorer/common/transform.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <random>
#include <string>
#include <vector>

namespace me {
namespace test {

inline std::vector<std::vector<Vec3f>> luminarScans(const std::string& bag_path) {
  rosbag::Bag bag(bag_path);
  rosbag::View view(bag, rosbag::TopicQuery("/luminar_pointcloud"));
  std::vector<std::vector<Vec3f>> scans;
  for (const auto& m : view) {
    const auto cloud = m.instantiate<sensor_msgs::PointCloud2>();
    if (!cloud) continue;
    std::vector<Vec3f> pts;
    sensor_msgs::PointCloud2ConstIterator<float> x(*cloud, "x"), y(*cloud, "y"), z(*cloud, "z");
    for (; x != x.end(); ++x, ++y, ++z) pts.emplace_back(*x, *y, *z);
    scans.push_back(std::move(pts));
  }
  return scans;
}

/// The same scene seen from another pose: p_target = T_target_source · p_source + N(0, sigma²)
/// per axis; non-finite points are left out.
inline std::vector<Vec3f> movedCopy(const std::vector<Vec3f>& source,
                                    const Transform& T_target_source, float sigma_m,
                                    std::mt19937* rng) {
  std::normal_distribution<float> noise(0.0f, sigma_m);
  std::vector<Vec3f> target;
  target.reserve(source.size());
  for (const auto& p : source) {
    if (!p.allFinite()) continue;
    const Vec3f q = (T_target_source * p.cast<double>()).cast<float>();
    target.push_back(q + Vec3f(noise(*rng), noise(*rng), noise(*rng)));
  }
  return target;
}

}  // namespace test
}  // namespace me
