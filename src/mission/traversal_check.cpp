#include "marsupial_explorer/mission/traversal_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace me {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buf[192];
  std::snprintf(buf, sizeof(buf), format, a, b, c, d);
  return buf;
}

/// The floor of `levels` nearest z within tolerance, or nullptr.
const GroundLevel* nearest(const std::vector<GroundLevel>& levels, double z, double tolerance) {
  const GroundLevel* best = nullptr;
  double best_d = tolerance;
  for (const GroundLevel& g : levels) {
    const double d = std::abs(g.z_m - z);
    if (d <= best_d) {
      best_d = d;
      best = &g;
    }
  }
  return best;
}

}  // namespace

TraversalCheck::TraversalCheck(const World& world, const RobotModel& robot, const Vec3d& start_W,
                               double resolution_m)
    : world_(&world), gt_(world), robot_(robot), config_(robot.reachabilityConfig(resolution_m)) {
  reach_ = Reachability(config_).compute(world, start_W);
  if (!reach_.start_valid) {
    throw std::invalid_argument("the ground robot cannot stand at its start (" +
                                explain(start_W.x(), start_W.y(), start_W.z()) + ")");
  }
}

bool TraversalCheck::allowed(double x, double y, double z_ref, std::string* why) const {
  const bool ok =
      reach_.stateAt(Vec3d(x, y, z_ref), levelToleranceM()) == ReachabilityMap::State::kReachable;
  if (!ok && why) *why = explain(x, y, z_ref);
  return ok;
}

double TraversalCheck::refusingDrop(double x, double y, double z_ref) const {
  double drop_m = 0.0;
  explain(x, y, z_ref, &drop_m);
  return drop_m;
}

std::string TraversalCheck::explain(double x, double y, double z_ref, double* drop_m) const {
  if (drop_m) *drop_m = 0.0;
  const Reachability::Config& c = config_;
  const GridGeometry& g = reach_.grid;
  const int cx = static_cast<int>(std::floor((x - g.origin_m.x()) / g.resolution_m));
  const int cy = static_cast<int>(std::floor((y - g.origin_m.y()) / g.resolution_m));
  // The cells of the footprint disc, nearest first (the first broken limit is the one hit first).
  const std::vector<FootprintCell> disc = footprintDisc(c.footprint_radius_m, g.resolution_m);
  const double disc_tol = c.max_step_m + c.footprint_radius_m * std::tan(c.max_slope_rad);
  const double cos_max_slope = std::cos(c.max_slope_rad);
  for (const FootprintCell& cell : disc) {
    const Vec2d p = g.cellCenter(cx + cell.offset.x(), cy + cell.offset.y());
    const std::vector<GroundLevel> levels = world_->groundLevels(p.x(), p.y());
    const GroundLevel* f = nearest(levels, z_ref, disc_tol);
    if (!f) {
      if (levels.empty())
        return fmt("wall or rock under the footprint at (%.2f, %.2f)", p.x(), p.y());
      const GroundLevel* other = nearest(levels, z_ref, 1e9);
      if (drop_m) *drop_m = std::max(0.0, z_ref - other->z_m);
      return fmt("drop of %.2f m under the footprint at (%.2f, %.2f) (floor at z = %.2f)",
                 z_ref - other->z_m, p.x(), p.y(), other->z_m);
    }
    if (f->clearance_m < c.robot_height_m) {
      return fmt("clearance %.2f m < %.2f m at (%.2f, %.2f)", f->clearance_m, c.robot_height_m,
                 p.x(), p.y());
    }
    if (f->normal_W.z() < cos_max_slope) {
      return fmt("slope %.1f deg > %.1f deg at (%.2f, %.2f)",
                 std::acos(std::clamp(f->normal_W.z(), -1.0, 1.0)) * kRadToDeg,
                 c.max_slope_rad * kRadToDeg, p.x(), p.y());
    }
    if (c.avoid_untraversable_class && f->terrain_class == TerrainClass::kUntraversable) {
      return std::string("untraversable terrain (") + materialName(f->material) + ")" +
             fmt(" at (%.2f, %.2f)", p.x(), p.y());
    }
    // Steps between cells under the footprint (Reachability's rule; one outside does not count).
    for (int d = 0; d < 8; ++d) {
      if (!(cell.inner_directions & (1u << d))) continue;
      const double nx = p.x() + kNeighbourDx[d] * g.resolution_m;
      const double ny = p.y() + kNeighbourDy[d] * g.resolution_m;
      const std::vector<GroundLevel> nl = world_->groundLevels(nx, ny);
      std::vector<GroundLevel> usable;
      for (const GroundLevel& l : nl) {
        if (l.clearance_m >= std::min(c.robot_height_m, c.aerial_clearance_m)) usable.push_back(l);
      }
      if (nearest(usable, f->z_m, c.max_step_m)) continue;
      if (usable.empty()) return fmt("wall at (%.2f, %.2f)", nx, ny);
      const GroundLevel* o = nearest(usable, f->z_m, 1e9);
      const double step = o->z_m - f->z_m;
      if (drop_m && step < 0.0) *drop_m = -step;
      return fmt(step > 0 ? "step up of %.2f m > %.2f m at (%.2f, %.2f)"
                          : "step down of %.2f m > %.2f m at (%.2f, %.2f)",
                 std::abs(step), c.max_step_m, nx, ny);
    }
  }
  switch (reach_.stateAt(Vec3d(x, y, z_ref), levelToleranceM())) {
    case ReachabilityMap::State::kNone:
      return fmt("no floor within %.2f m of z = %.2f at (%.2f, %.2f)", levelToleranceM(), z_ref, x,
                 y);
    case ReachabilityMap::State::kUnreached:
      return fmt("cut off from the start by a step over %.2f m near (%.2f, %.2f)", c.max_step_m, x,
                 y);
    case ReachabilityMap::State::kBlocked:
      return fmt("footprint not drivable at (%.2f, %.2f)", x, y);
    case ReachabilityMap::State::kReachable:
      break;
  }
  return "drivable";
}

}  // namespace me
