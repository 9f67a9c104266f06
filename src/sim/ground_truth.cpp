#include "marsupial_explorer/sim/ground_truth.h"

#include "marsupial_explorer/common/config_check.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace me {

void GroundTruth::Config::validate() const {
  check(min_clearance_m, GT, 0.0, "min_clearance_m");
  check(window_radius_m, GT, 0.0, "window_radius_m");
  check(sample_spacing_m, GT, 0.0, "sample_spacing_m");
  check(level_search_m, GT, 0.0, "level_search_m");
}

GroundTruth::GroundTruth(const World& world, const Config& config)
    : world_(&world), config_(config) {
  config_.validate();
}

std::vector<GroundLevel> GroundTruth::levels(double x, double y) const {
  std::vector<GroundLevel> out = world_->groundLevels(x, y);
  out.erase(
      std::remove_if(out.begin(), out.end(),
                     [&](const GroundLevel& g) { return g.clearance_m < config_.min_clearance_m; }),
      out.end());
  return out;
}

std::optional<GroundLevel> GroundTruth::level(double x, double y, double z_ref) const {
  std::optional<GroundLevel> best;
  for (const GroundLevel& g : levels(x, y)) {
    if (!best || std::abs(g.z_m - z_ref) < std::abs(best->z_m - z_ref)) best = g;
  }
  return best;
}

std::optional<double> GroundTruth::groundHeight(double x, double y, double z_ref) const {
  const auto g = level(x, y, z_ref);
  if (!g) return std::nullopt;
  return g->z_m;
}

std::optional<TerrainClass> GroundTruth::terrainClass(double x, double y, double z_ref) const {
  const auto g = level(x, y, z_ref);
  if (!g) return std::nullopt;
  return g->terrain_class;
}

std::optional<double> GroundTruth::slopeRad(double x, double y, double z_ref) const {
  const auto g = level(x, y, z_ref);
  if (!g) return std::nullopt;
  return std::acos(std::clamp(g->normal_W.z(), -1.0, 1.0));
}

std::vector<Vec3d> GroundTruth::windowSamples(double x, double y, double z_ref) const {
  std::vector<Vec3d> pts;
  const auto centre = level(x, y, z_ref);
  if (!centre) return pts;
  const double r = config_.window_radius_m, s = config_.sample_spacing_m;
  const int n = static_cast<int>(std::floor(r / s));
  for (int j = -n; j <= n; ++j) {
    for (int i = -n; i <= n; ++i) {
      const double dx = i * s, dy = j * s;
      if (dx * dx + dy * dy > r * r + 1e-12) continue;
      const auto g = level(x + dx, y + dy, centre->z_m);
      if (g) pts.emplace_back(x + dx, y + dy, g->z_m);
    }
  }
  return pts;
}

std::optional<double> GroundTruth::stepHeightM(double x, double y, double z_ref) const {
  const std::vector<Vec3d> pts = windowSamples(x, y, z_ref);
  if (pts.empty()) return std::nullopt;
  double lo = pts[0].z(), hi = pts[0].z();
  for (const Vec3d& p : pts) {
    lo = std::min(lo, p.z());
    hi = std::max(hi, p.z());
  }
  return hi - lo;
}

std::optional<double> GroundTruth::roughnessM(double x, double y, double z_ref) const {
  const std::vector<Vec3d> pts = windowSamples(x, y, z_ref);
  if (pts.size() < 3) return std::nullopt;
  // z = a·(x - x0) + b·(y - y0) + c, least squares.
  Eigen::MatrixXd A(pts.size(), 3);
  Eigen::VectorXd z(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    A.row(i) << pts[i].x() - x, pts[i].y() - y, 1.0;
    z[i] = pts[i].z();
  }
  const Eigen::Vector3d coef = A.colPivHouseholderQr().solve(z);
  const Eigen::VectorXd res = z - A * coef;
  return std::sqrt(res.squaredNorm() / static_cast<double>(pts.size()));
}

}  // namespace me
