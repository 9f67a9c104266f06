// WorldGenerator::analyze: a world's barriers and the aerial space beyond them, from Reachability.
//
// The free space beyond the reach is measured on a column grid (volume_cell_m): every free run of a
// column (World::groundLevels) the aerial robot fits in, a breadth-first walk from the reachable
// floors to neighbouring columns whose runs overlap by aerial_clearance_m — Reachability's rule for
// its deployment boundary — and runs deployment_depth_m or more from every reachable floor are
// beyond. Connected regions beyond smaller than min_region_m3 (a boulder's top) do not count. The
// evaluator's FreeSpaceGrid (me_evaluation) does the same on voxels for its coverage figures. A
// cluster of deployment-boundary points leads beyond when a kept region's shortest way starts at
// one of its points (so a shaft's boundary, metres below the loft it leads to, counts).
#include "marsupial_explorer/sim/world_generator.h"

#include "marsupial_explorer/sim/robot_model.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>

namespace me {
namespace {

struct Run {
  double z, top;
  int dist = -1;                        // cells from the nearest reachable floor, -1 = not reached
  int region = -1;                      // region beyond, -1 = none
  int root_column = -1, root_run = -1;  // the reachable floor the shortest way started from
  bool leads_beyond = false;  // (reachable floors) a kept region's shortest way starts here
};

class ColumnGrid {
 public:
  ColumnGrid(const World& world, const ReachabilityMap& reach, const Reachability::Config& rc,
             double cell)
      : cell_(cell), clearance_(rc.aerial_clearance_m) {
    const Aabb& b = world.bounds();
    origin_ = b.min.head<2>();
    nx_ = static_cast<int>(std::ceil((b.max.x() - b.min.x()) / cell));
    ny_ = static_cast<int>(std::ceil((b.max.y() - b.min.y()) / cell));
    runs_.resize(static_cast<std::size_t>(nx_) * ny_);
    std::deque<std::pair<int, int>> queue;  // (column, run)
    for (int iy = 0; iy < ny_; ++iy) {
      for (int ix = 0; ix < nx_; ++ix) {
        const Vec2d p = origin_ + Vec2d((ix + 0.5) * cell, (iy + 0.5) * cell);
        auto& col = runs_[column(ix, iy)];
        for (const GroundLevel& g : world.groundLevels(p.x(), p.y())) {
          if (g.clearance_m < clearance_) continue;
          col.push_back({g.z_m, g.z_m + g.clearance_m});
          if (reach.isReachable(Vec3d(p.x(), p.y(), g.z_m), 0.3)) {
            col.back().dist = 0;
            col.back().root_column = static_cast<int>(column(ix, iy));
            col.back().root_run = static_cast<int>(col.size()) - 1;
            queue.emplace_back(column(ix, iy), static_cast<int>(col.size()) - 1);
          }
        }
      }
    }
    walk(queue, [](Run& from, Run& to) {
      if (to.dist >= 0) return false;
      to.dist = from.dist + 1;
      to.root_column = from.root_column;
      to.root_run = from.root_run;
      return true;
    });
  }

  /// Labels the regions beyond (runs depth_cells or more from the reach); returns their volumes.
  std::vector<double> regions(int depth_cells) {
    std::vector<double> volumes;
    for (std::size_t c = 0; c < runs_.size(); ++c) {
      for (std::size_t r = 0; r < runs_[c].size(); ++r) {
        Run& seed = runs_[c][r];
        if (seed.dist < depth_cells || seed.region >= 0) continue;
        const int id = static_cast<int>(volumes.size());
        volumes.push_back(0.0);
        seed.region = id;
        std::deque<std::pair<int, int>> queue{{static_cast<int>(c), static_cast<int>(r)}};
        walk(
            queue,
            [&](Run& from, Run& to) {
              if (to.region >= 0 || to.dist < depth_cells) return false;
              to.region = from.region;
              return true;
            },
            [&](const Run& run) { volumes[id] += (run.top - run.z) * cell_ * cell_; });
      }
    }
    return volumes;
  }

  /// Marks the reachable floors the shortest ways into the regions in `keep` start from.
  void markRoots(const std::vector<bool>& keep) {
    for (auto& col : runs_) {
      for (const Run& run : col) {
        if (run.region >= 0 && keep[run.region] && run.root_column >= 0) {
          runs_[run.root_column][run.root_run].leads_beyond = true;
        }
      }
    }
  }

  /// Whether a marked reachable floor lies within radius_m of p (horizontally, |dz| <= 0.5 m).
  bool nearRoot(const Vec3d& p, double radius_m) const {
    const int r = static_cast<int>(std::ceil(radius_m / cell_));
    const int cx = static_cast<int>(std::floor((p.x() - origin_.x()) / cell_));
    const int cy = static_cast<int>(std::floor((p.y() - origin_.y()) / cell_));
    for (int iy = std::max(0, cy - r); iy <= std::min(ny_ - 1, cy + r); ++iy) {
      for (int ix = std::max(0, cx - r); ix <= std::min(nx_ - 1, cx + r); ++ix) {
        const Vec2d q = origin_ + Vec2d((ix + 0.5) * cell_, (iy + 0.5) * cell_);
        if ((q - p.head<2>()).norm() > radius_m) continue;
        for (const Run& run : runs_[column(ix, iy)]) {
          if (run.leads_beyond && std::abs(run.z - p.z()) <= 0.5) return true;
        }
      }
    }
    return false;
  }

 private:
  std::size_t column(int ix, int iy) const { return static_cast<std::size_t>(iy) * nx_ + ix; }

  /// Breadth-first over 4-neighbour columns whose runs overlap by the aerial clearance; `step`
  /// decides whether a run is entered, `visit` sees every entered run (and the seeds).
  template <typename Step, typename Visit = void (*)(const Run&)>
  void walk(
      std::deque<std::pair<int, int>>& queue, Step step, Visit visit = [](const Run&) {}) {
    constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
    for (const auto& [c, r] : queue) visit(runs_[c][r]);
    while (!queue.empty()) {
      const auto [c, r] = queue.front();
      queue.pop_front();
      const int ix = c % nx_, iy = c / nx_;
      for (int d = 0; d < 4; ++d) {
        const int jx = ix + kDx[d], jy = iy + kDy[d];
        if (jx < 0 || jy < 0 || jx >= nx_ || jy >= ny_) continue;
        auto& col = runs_[column(jx, jy)];
        for (std::size_t k = 0; k < col.size(); ++k) {
          Run& from = runs_[c][r];
          Run& to = col[k];
          if (std::min(from.top, to.top) - std::max(from.z, to.z) < clearance_) continue;
          if (!step(from, to)) continue;
          visit(to);
          queue.emplace_back(static_cast<int>(column(jx, jy)), static_cast<int>(k));
        }
      }
    }
  }

  double cell_, clearance_;
  Vec2d origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<Run>> runs_;
};

/// Single-linkage clusters of the boundary points (link: horizontal distance, and |dz| <= 0.5 m).
std::vector<std::vector<Vec3d>> clusters(const std::vector<Vec3d>& points, double link_m) {
  std::vector<int> label(points.size(), -1);
  std::vector<std::vector<Vec3d>> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (label[i] >= 0) continue;
    label[i] = static_cast<int>(out.size());
    out.emplace_back();
    std::vector<std::size_t> stack{i};
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      out.back().push_back(points[k]);
      for (std::size_t j = 0; j < points.size(); ++j) {
        if (label[j] >= 0) continue;
        const Vec3d d = points[j] - points[k];
        if (d.head<2>().norm() <= link_m && std::abs(d.z()) <= 0.5) {
          label[j] = label[i];
          stack.push_back(j);
        }
      }
    }
  }
  return out;
}

}  // namespace

GeneratedWorldInfo WorldGenerator::analyze(const World& world) const {
  const Reachability r(RobotModel::husky().reachabilityConfig(config_.reachability_resolution_m));
  return analyze(world, r.compute(world, world.info().start_W));
}

GeneratedWorldInfo WorldGenerator::analyze(const World& world, const ReachabilityMap& reach) const {
  const Reachability::Config rc =
      RobotModel::husky().reachabilityConfig(config_.reachability_resolution_m);
  GeneratedWorldInfo info;
  info.name = world.info().name;
  info.start_valid = reach.start_valid;
  info.boundary_points = reach.deployment_boundary_W.size();
  for (const Checkpoint& c : world.info().checkpoints) {
    ++info.checkpoints;
    info.checkpoints_agreeing += reach.isReachable(c.position_W, 0.3) == c.ground_reachable;
  }
  ColumnGrid grid(world, reach, rc, config_.volume_cell_m);
  const int depth_cells =
      static_cast<int>(std::ceil(rc.deployment_depth_m / config_.volume_cell_m));
  const std::vector<double> volumes = grid.regions(depth_cells);
  std::vector<bool> keep(volumes.size());
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    keep[i] = volumes[i] >= config_.min_region_m3;
    if (keep[i]) info.beyond_volume_m3 += volumes[i];
  }
  grid.markRoots(keep);
  const double near_m = 2.0 * config_.volume_cell_m;  // a boundary cell and a coarse column
  for (const auto& cluster : clusters(reach.deployment_boundary_W, rc.deployment_depth_m)) {
    GeneratedWorldInfo::Barrier b;
    b.points = cluster.size();
    for (const Vec3d& p : cluster) {
      b.centroid_W += p / static_cast<double>(cluster.size());
      b.leads_beyond = b.leads_beyond || grid.nearRoot(p, near_m);
    }
    info.has_barrier = info.has_barrier || b.leads_beyond;
    info.barriers.push_back(b);
  }
  return info;
}

std::string toYaml(const GeneratedWorldInfo& info) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(2);
  os << "name: " << info.name << "\nfamily: " << info.family << "\nseed: " << info.seed
     << "\nattempt: " << info.attempt << "\nstart_valid: " << (info.start_valid ? "true" : "false")
     << "\nhas_barrier: " << (info.has_barrier ? "true" : "false")
     << "\nboundary_points: " << info.boundary_points << "\nbarriers:";
  if (info.barriers.empty()) os << " []";
  os << "\n";
  for (const auto& b : info.barriers) {
    // Rounded to centimetres first, so that a small negative value prints as 0.00, not -0.00.
    const Vec3d c = (b.centroid_W * 100.0).array().round() / 100.0 + 0.0;
    os << "  - {centroid: [" << c.x() << ", " << c.y() << ", " << c.z() << "], points: " << b.points
       << ", leads_beyond: " << (b.leads_beyond ? "true" : "false") << "}\n";
  }
  os << "beyond_volume_m3: " << info.beyond_volume_m3 << "\ncheckpoints: " << info.checkpoints
     << "\ncheckpoints_agreeing: " << info.checkpoints_agreeing << "\n";
  return os.str();
}

}  // namespace me
