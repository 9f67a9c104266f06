#include "marsupial_explorer/semantics/point_cloud_io.h"

#include "marsupial_explorer/common/cloud_file.h"

#include <fstream>
#include <stdexcept>

namespace me {

std::vector<PointXyzi> loadLidarCloud(const std::string& path, std::size_t* dropped) {
  const CloudFile f = loadCloudFile(path);
  std::vector<PointXyzi> points(f.points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3f& p = f.points[i];
    points[i] = PointXyzi{p.x(), p.y(), p.z(), f.intensity.empty() ? 0.f : f.intensity[i]};
  }
  if (dropped) *dropped = f.dropped();
  return points;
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
