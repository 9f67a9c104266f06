#include "marsupial_explorer/semantics/point_cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace me {

std::vector<PointXyzi> loadKittiBin(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error("cloud '" + path + "': cannot open");
  const std::streamsize bytes = in.tellg();
  if (bytes % 16 != 0) {
    throw std::runtime_error("cloud '" + path + "': " + std::to_string(bytes) +
                             " bytes is not a multiple of 16 (KITTI float32 x, y, z, intensity)");
  }
  std::vector<PointXyzi> points(static_cast<std::size_t>(bytes / 16));
  in.seekg(0);
  static_assert(sizeof(PointXyzi) == 16, "PointXyzi must be 4 packed floats");
  in.read(reinterpret_cast<char*>(points.data()), bytes);
  if (!in) throw std::runtime_error("cloud '" + path + "': read failed");
  return points;
}

std::vector<PointXyzi> loadPcd(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  if (pcl::io::loadPCDFile(path, blob) < 0) {
    throw std::runtime_error("cloud '" + path + "': not a readable PCD file");
  }
  bool has_xyz = false, has_intensity = false;
  for (const auto& f : blob.fields) {
    has_xyz |= f.name == "z";
    has_intensity |= f.name == "intensity";
  }
  if (!has_xyz) throw std::runtime_error("cloud '" + path + "': no x, y, z fields");
  std::vector<PointXyzi> points;
  if (has_intensity) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    for (const auto& p : cloud) {
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
        points.push_back({p.x, p.y, p.z, p.intensity});
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    for (const auto& p : cloud) {
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
        points.push_back({p.x, p.y, p.z, 0.f});
    }
  }
  return points;
}

std::vector<PointXyzi> loadCloud(const std::string& path) {
  auto endsWith = [&](const char* ext) {
    const std::string e(ext);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (endsWith(".bin")) return loadKittiBin(path);
  if (endsWith(".pcd")) return loadPcd(path);
  throw std::runtime_error("cloud '" + path + "': unknown extension (expected .pcd or .bin)");
}

void saveSemanticPcd(const std::string& path, const std::vector<SemanticPoint>& points) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("output '" + path + "': cannot create");
  out << "# .PCD v0.7 - marsupial_explorer semantic_project\n"
      << "VERSION 0.7\nFIELDS x y z intensity traversability label\n"
      << "SIZE 4 4 4 4 4 1\nTYPE F F F F F U\nCOUNT 1 1 1 1 1 1\n"
      << "WIDTH " << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
      << "POINTS " << points.size() << "\nDATA binary\n";
  for (const auto& p : points) {
    const float f[5] = {p.x, p.y, p.z, p.intensity, p.traversability};
    out.write(reinterpret_cast<const char*>(f), sizeof(f));
    out.write(reinterpret_cast<const char*>(&p.label), 1);
  }
  if (!out) throw std::runtime_error("output '" + path + "': write failed");
}

}  // namespace me
