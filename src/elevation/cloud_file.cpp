#include "marsupial_explorer/elevation/cloud_file.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <fstream>
#include <stdexcept>

namespace me {

std::vector<Vec3f> loadCloudXyz(const std::string& path) {
  if (!std::ifstream(path).good()) throw std::runtime_error("cannot open cloud '" + path + "'");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const auto ends = [&](const std::string& ext) {
    return path.size() >= ext.size() &&
           path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  };
  int rc = -1;
  if (ends(".pcd")) {
    rc = pcl::io::loadPCDFile(path, cloud);
  } else if (ends(".ply")) {
    rc = pcl::io::loadPLYFile(path, cloud);
  } else {
    throw std::runtime_error("cloud '" + path + "' must end in .pcd or .ply");
  }
  if (rc < 0) throw std::runtime_error("cannot read cloud '" + path + "'");
  std::vector<Vec3f> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud.points) points.emplace_back(p.x, p.y, p.z);
  return points;
}

}  // namespace me
