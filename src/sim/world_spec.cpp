// toYaml(WorldSpec): the world file text in the shipped worlds' style (block lists of flow maps).
#include "marsupial_explorer/sim/world_spec.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace me {
namespace {

/// A number with at most `decimals` decimals, no trailing zeros, never "-0".
std::string num(double v, int decimals = 3) {
  const double scale = std::pow(10.0, decimals);
  double r = std::round(v * scale) / scale;
  if (r == 0.0) r = 0.0;  // -0 → 0
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, r);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s += '0';
  }
  return s;
}
std::string deg(double v) { return num(v, 2); }

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string vec(const Vec3d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}
std::string vec(const Vec2d& v) { return "[" + num(v.x()) + ", " + num(v.y()) + "]"; }
template <typename V>
std::string list(const std::vector<V>& points) {
  std::string s = "[";
  for (std::size_t i = 0; i < points.size(); ++i) s += (i ? ", " : "") + vec(points[i]);
  return s + "]";
}
std::string mat(Material m) { return materialName(m); }

void writeVolumes(const WorldSpec& w, std::ostream& os) {
  if (!w.tunnels.empty()) os << "tunnels:\n";
  for (const auto& t : w.tunnels) {
    os << "  - name: " << t.name << "\n    points: " << list(t.points)
       << "\n    width_m: " << num(t.width_m) << "\n    height_m: " << num(t.height_m)
       << "\n    wall_roughness_m: " << num(t.wall_roughness_m)
       << "\n    floor_material: " << mat(t.floor) << "\n";
  }
  if (!w.junctions.empty()) os << "junctions:\n";
  for (const auto& j : w.junctions) {
    os << "  - {center: " << vec(j.center) << ", radius_m: " << num(j.radius_m)
       << ", height_m: " << num(j.height_m) << ", floor_material: " << mat(j.floor) << "}\n";
  }
  if (!w.chambers.empty()) os << "chambers:\n";
  for (const auto& c : w.chambers) {
    os << "  - {name: " << c.name << ", min: " << vec(c.min) << ", max: " << vec(c.max)
       << ", yaw_deg: " << deg(c.yaw_deg) << ", floor_material: " << mat(c.floor) << "}\n";
  }
  if (!w.shafts.empty()) os << "shafts:\n";
  for (const auto& s : w.shafts) {
    os << "  - {center: " << vec(s.center) << ", z_min: " << num(s.z_min_m)
       << ", z_max: " << num(s.z_max_m) << ", radius_m: " << num(s.radius_m) << "}\n";
  }
  if (!w.pits.empty()) os << "pits:\n";
  for (const auto& p : w.pits) {
    os << "  - {name: " << p.name << ", center: " << vec(p.center) << ", size: " << vec(p.size_m)
       << ", depth_m: " << num(p.depth_m) << ", yaw_deg: " << deg(p.yaw_deg) << "}\n";
  }
}

void writeSolids(const WorldSpec& w, std::ostream& os) {
  if (!w.stairs.empty()) os << "stairs:\n";
  for (const auto& s : w.stairs) {
    os << "  - {start: " << vec(s.start) << ", yaw_deg: " << deg(s.yaw_deg)
       << ", rise_m: " << num(s.rise_m) << ", run_m: " << num(s.run_m) << ", count: " << s.count
       << ", width_m: " << num(s.width_m) << ", landing_m: " << num(s.landing_m)
       << ", material: " << mat(s.material) << "}\n";
  }
  if (!w.rubble.empty()) os << "rubble:\n";
  for (const auto& r : w.rubble) {
    if (r.shape == WorldSpec::Rubble::Shape::kBox) {
      os << "  - {shape: box, center: " << vec(r.center) << ", size: " << vec(r.size_m)
         << ", yaw_deg: " << deg(r.yaw_deg) << ", material: " << mat(r.material) << "}\n";
    } else {
      os << "  - {shape: boulder, center: " << vec(r.center) << ", radius_m: " << num(r.radius_m)
         << ", material: " << mat(r.material) << "}\n";
    }
  }
  if (!w.patches.empty()) os << "patches:\n";
  for (const auto& p : w.patches) {
    os << "  - {name: " << p.name << ", material: " << mat(p.material)
       << ", polygon: " << list(p.polygon) << ", z_range: [" << num(p.z_min_m) << ", "
       << num(p.z_max_m) << "]}\n";
  }
}

}  // namespace

std::string toYaml(const WorldSpec& w) {
  std::ostringstream os;
  for (const std::string& c : w.comments) os << "#" << (c.empty() ? "" : " ") << c << "\n";
  os << "name: " << quoted(w.name) << "\ndescription: " << quoted(w.description)
     << "\nseed: " << w.seed << "\nstart: {position: " << vec(w.start)
     << ", yaw_deg: " << deg(w.start_yaw_deg) << "}\n";
  writeVolumes(w, os);
  writeSolids(w, os);
  if (!w.route.empty()) os << "route: " << list(w.route) << "\n";
  if (!w.checkpoints.empty()) os << "checkpoints:\n";
  for (const auto& c : w.checkpoints) {
    os << "  - {name: " << c.name << ", position: " << vec(c.position)
       << ", ground_reachable: " << (c.ground_reachable ? "true" : "false") << "}\n";
  }
  return os.str();
}

}  // namespace me
