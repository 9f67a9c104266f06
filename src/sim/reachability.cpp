#include "marsupial_explorer/sim/reachability.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace me {
namespace {

constexpr int kL = ReachabilityMap::kMaxLevels;

}  // namespace

struct Reachability::Floors {
  std::vector<float> z, top;
  std::vector<std::uint8_t> local_ok;  // the robot may touch this floor
  std::vector<std::uint8_t> hazard;    // bit d: neighbour d (kNeighbourDx/Dy) is a step or a wall
};

void Reachability::Config::validate() const {
  check(resolution_m, GT, 0.0, "resolution_m");
  check(footprint_radius_m, GE, 0.0, "footprint_radius_m");
  check(robot_height_m, GT, 0.0, "robot_height_m");
  checkInRange(max_slope_rad, 0.0, M_PI_2, "max_slope_rad");
  check(max_step_m, GE, 0.0, "max_step_m");
  check(deployment_depth_m, GT, 0.0, "deployment_depth_m");
  check(aerial_clearance_m, GT, 0.0, "aerial_clearance_m");
}

Reachability::Reachability(const Config& config) : config_(config) { config_.validate(); }

int ReachabilityMap::nearestLevel(int ix, int iy, double z, double tolerance) const {
  if (!grid.contains(ix, iy)) return -1;
  int best = -1;
  double best_d = tolerance;
  for (int l = 0; l < kMaxLevels; ++l) {
    const float lz = level_z[index(ix, iy, l)];
    if (std::isnan(lz)) break;
    const double d = std::abs(lz - z);
    if (d <= best_d) {
      best_d = d;
      best = l;
    }
  }
  return best;
}

std::vector<FootprintCell> footprintDisc(double radius_m, double resolution_m) {
  std::vector<FootprintCell> disc;
  const auto inside = [&](int i, int j) { return std::hypot(i, j) * resolution_m <= radius_m; };
  const int rc = static_cast<int>(std::ceil(radius_m / resolution_m));
  for (int j = -rc; j <= rc; ++j) {
    for (int i = -rc; i <= rc; ++i) {
      if (!inside(i, j)) continue;
      FootprintCell cell;
      cell.offset = Vec2i(i, j);
      cell.distance_m = std::hypot(i, j) * resolution_m;
      for (int d = 0; d < 8; ++d) {
        if (inside(i + kNeighbourDx[d], j + kNeighbourDy[d])) {
          cell.inner_directions |= static_cast<std::uint8_t>(1u << d);
        }
      }
      disc.push_back(cell);
    }
  }
  std::stable_sort(disc.begin(), disc.end(), [](const FootprintCell& a, const FootprintCell& b) {
    return a.distance_m < b.distance_m;
  });
  return disc;
}

ReachabilityMap::State ReachabilityMap::stateAt(const Vec3d& p, double tolerance) const {
  const int ix = static_cast<int>(std::floor((p.x() - grid.origin_m.x()) / grid.resolution_m));
  const int iy = static_cast<int>(std::floor((p.y() - grid.origin_m.y()) / grid.resolution_m));
  const int l = nearestLevel(ix, iy, p.z(), tolerance);
  return l < 0 ? State::kNone : state[index(ix, iy, l)];
}

std::size_t ReachabilityMap::count(State s) const {
  return static_cast<std::size_t>(std::count(state.begin(), state.end(), s));
}

namespace {

/// The cell (ix, iy) of a flat index k = cell · kL + level.
void cellOf(const ReachabilityMap& m, std::size_t k, int* ix, int* iy) {
  const std::size_t cell = k / kL;
  *ix = static_cast<int>(cell % m.grid.size_x);
  *iy = static_cast<int>(cell / m.grid.size_x);
}

}  // namespace

void Reachability::floors(const World& world, ReachabilityMap* mp, Floors* fp) const {
  const Config& c = config_;
  ReachabilityMap& m = *mp;
  Floors& f = *fp;
  const double cos_max_slope = std::cos(c.max_slope_rad);
  // 1. Floors of every column, and whether the robot may stand on each.
  for (int iy = 0; iy < m.grid.size_y; ++iy) {
    for (int ix = 0; ix < m.grid.size_x; ++ix) {
      const Vec2d p = m.grid.cellCenter(ix, iy);
      int l = 0;
      for (const GroundLevel& g : world.groundLevels(p.x(), p.y())) {
        if (g.clearance_m < std::min(c.robot_height_m, c.aerial_clearance_m) || l == kL) continue;
        const std::size_t k = m.index(ix, iy, l++);
        m.level_z[k] = static_cast<float>(g.z_m);
        f.top[k] = static_cast<float>(g.z_m + g.clearance_m);
        f.local_ok[k] =
            g.clearance_m >= c.robot_height_m && g.normal_W.z() >= cos_max_slope &&
            !(c.avoid_untraversable_class && g.terrain_class == TerrainClass::kUntraversable);
        m.state[k] = ReachabilityMap::State::kBlocked;
      }
    }
  }
}

void Reachability::hazards(const ReachabilityMap& m, Floors* fp) const {
  const Config& c = config_;
  Floors& f = *fp;
  // 2. Hazards: the directions in which the neighbour has no floor within max_step (a wall, a
  // step, a drop).
  for (int iy = 0; iy < m.grid.size_y; ++iy) {
    for (int ix = 0; ix < m.grid.size_x; ++ix) {
      for (int l = 0; l < kL; ++l) {
        const std::size_t k = m.index(ix, iy, l);
        if (std::isnan(m.level_z[k])) break;
        for (int d = 0; d < 8; ++d) {
          if (m.nearestLevel(ix + kNeighbourDx[d], iy + kNeighbourDy[d], m.level_z[k],
                             c.max_step_m) < 0) {
            f.hazard[k] |= static_cast<std::uint8_t>(1u << d);
          }
        }
      }
    }
  }
}

void Reachability::standable(ReachabilityMap* mp, const Floors& f) const {
  const Config& c = config_;
  ReachabilityMap& m = *mp;
  // 3. Standable: every cell under the footprint disc is a safe floor, and no step or wall lies
  // between two cells under it (a step or a wall just outside the footprint does not touch it).
  const std::vector<FootprintCell> disc = footprintDisc(c.footprint_radius_m, c.resolution_m);
  const double disc_tol = c.max_step_m + c.footprint_radius_m * std::tan(c.max_slope_rad);
  for (int iy = 0; iy < m.grid.size_y; ++iy) {
    for (int ix = 0; ix < m.grid.size_x; ++ix) {
      for (int l = 0; l < kL; ++l) {
        const std::size_t k = m.index(ix, iy, l);
        if (std::isnan(m.level_z[k])) break;
        bool ok = true;
        for (const FootprintCell& o : disc) {
          const int jx = ix + o.offset.x(), jy = iy + o.offset.y();
          const int nl = m.nearestLevel(jx, jy, m.level_z[k], disc_tol);
          const std::size_t nk = nl < 0 ? 0 : m.index(jx, jy, nl);
          if (nl < 0 || !f.local_ok[nk] || (f.hazard[nk] & o.inner_directions)) {
            ok = false;
            break;
          }
        }
        if (ok) m.state[k] = ReachabilityMap::State::kUnreached;
      }
    }
  }
}

void Reachability::floodFill(ReachabilityMap* mp, const Vec3d& start_W) const {
  const Config& c = config_;
  ReachabilityMap& m = *mp;
  // 4. Flood fill from the start over standable floors, steps <= max_step.
  const int sx = static_cast<int>(std::floor((start_W.x() - m.grid.origin_m.x()) / c.resolution_m));
  const int sy = static_cast<int>(std::floor((start_W.y() - m.grid.origin_m.y()) / c.resolution_m));
  const int sl = m.nearestLevel(sx, sy, start_W.z(), 0.5);
  std::deque<std::size_t> queue;
  if (sl >= 0 && m.state[m.index(sx, sy, sl)] == ReachabilityMap::State::kUnreached) {
    m.start_valid = true;
    m.state[m.index(sx, sy, sl)] = ReachabilityMap::State::kReachable;
    queue.push_back(m.index(sx, sy, sl));
  }
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    int ix, iy;
    cellOf(m, k, &ix, &iy);
    for (int d = 0; d < 8; ++d) {
      const int nl =
          m.nearestLevel(ix + kNeighbourDx[d], iy + kNeighbourDy[d], m.level_z[k], c.max_step_m);
      if (nl < 0) continue;
      const std::size_t nk = m.index(ix + kNeighbourDx[d], iy + kNeighbourDy[d], nl);
      if (m.state[nk] != ReachabilityMap::State::kUnreached) continue;
      m.state[nk] = ReachabilityMap::State::kReachable;
      queue.push_back(nk);
    }
  }
}

void Reachability::deploymentBoundary(ReachabilityMap* mp, const Floors& f) const {
  const Config& c = config_;
  ReachabilityMap& m = *mp;
  const std::size_t n = m.state.size();
  std::deque<std::size_t> queue;
  // 5. Deployment boundary: breadth-first from the reachable floors through free space the aerial
  // robot fits (vertically overlapping free intervals); every floor deeper than
  // deployment_depth_m names the reachable floor its shortest way started from.
  std::vector<std::int64_t> root(n, -1);
  std::vector<float> dist(n, -1.0f);
  for (std::size_t k = 0; k < n; ++k) {
    if (m.state[k] == ReachabilityMap::State::kReachable) {
      root[k] = static_cast<std::int64_t>(k);
      dist[k] = 0.0f;
      queue.push_back(k);
    }
  }
  std::vector<std::uint8_t> is_boundary(n, 0);
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    int ix, iy;
    cellOf(m, k, &ix, &iy);
    for (int d = 0; d < 4; ++d) {
      const int jx = ix + kNeighbourDx[d], jy = iy + kNeighbourDy[d];
      if (!m.grid.contains(jx, jy)) continue;
      for (int l = 0; l < kL; ++l) {
        const std::size_t nk = m.index(jx, jy, l);
        if (std::isnan(m.level_z[nk])) break;
        if (root[nk] >= 0) continue;
        const double overlap =
            std::min(f.top[k], f.top[nk]) - std::max(m.level_z[k], m.level_z[nk]);
        if (overlap < c.aerial_clearance_m) continue;
        root[nk] = root[k];
        dist[nk] = dist[k] + static_cast<float>(c.resolution_m);
        if (dist[nk] >= c.deployment_depth_m) is_boundary[static_cast<std::size_t>(root[nk])] = 1;
        queue.push_back(nk);
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!is_boundary[k]) continue;
    int ix, iy;
    cellOf(m, k, &ix, &iy);
    const Vec2d p = m.grid.cellCenter(ix, iy);
    m.deployment_boundary_W.emplace_back(p.x(), p.y(), m.level_z[k]);
  }
}

ReachabilityMap Reachability::compute(const World& world, const Vec3d& start_W) const {
  const Config& c = config_;
  ReachabilityMap m;
  const Aabb& b = world.bounds();
  m.grid.origin_m = b.min.head<2>();
  m.grid.resolution_m = c.resolution_m;
  m.grid.size_x = static_cast<int>(std::ceil((b.max.x() - b.min.x()) / c.resolution_m));
  m.grid.size_y = static_cast<int>(std::ceil((b.max.y() - b.min.y()) / c.resolution_m));
  const std::size_t n = static_cast<std::size_t>(m.grid.size_x) * m.grid.size_y * kL;
  m.level_z.assign(n, kUnknownF);
  m.state.assign(n, ReachabilityMap::State::kNone);
  Floors f;
  f.top.assign(n, kUnknownF);
  f.local_ok.assign(n, 0);
  f.hazard.assign(n, 0);
  floors(world, &m, &f);
  hazards(m, &f);
  standable(&m, f);
  floodFill(&m, start_W);
  deploymentBoundary(&m, f);
  return m;
}

}  // namespace me
