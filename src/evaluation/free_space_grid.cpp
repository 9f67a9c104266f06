#include "marsupial_explorer/evaluation/free_space_grid.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <set>
#include <utility>

namespace me {
namespace {

/// One free run of a column: floor z0 to ceiling z1.
struct Run {
  float z0 = 0.0f, z1 = 0.0f;
};

constexpr int kDx[4] = {1, -1, 0, 0};
constexpr int kDy[4] = {0, 0, 1, -1};
constexpr int kUnset = std::numeric_limits<int>::max();

}  // namespace

/// The free runs of every column (bottom up), and how they join their four neighbours.
struct FreeSpaceGrid::Runs {
  std::vector<Run> runs;
  std::vector<std::uint32_t> begin;      //!< per column, its first run; one more at the end
  std::vector<std::uint32_t> column_of;  //!< per run, its column
  std::vector<std::uint8_t> seed;        //!< per run: a floor the ground robot reaches
  int dims_x = 0, dims_y = 0;
  double clearance_m = 0.0;

  std::size_t size() const { return runs.size(); }
  bool connected(std::size_t a, std::size_t b) const {
    return std::min(runs[a].z1, runs[b].z1) - std::max(runs[a].z0, runs[b].z0) >= clearance_m;
  }
  /// fn(neighbour run) for every run of the four neighbouring columns that r joins.
  template <typename Fn>
  void forNeighbours(std::size_t r, Fn&& fn) const {
    const std::size_t c = column_of[r];
    const int ix = static_cast<int>(c % dims_x), iy = static_cast<int>(c / dims_x);
    for (int d = 0; d < 4; ++d) {
      const int jx = ix + kDx[d], jy = iy + kDy[d];
      if (jx < 0 || jy < 0 || jx >= dims_x || jy >= dims_y) continue;
      const std::size_t nc = static_cast<std::size_t>(jy) * dims_x + jx;
      for (std::uint32_t nr = begin[nc]; nr < begin[nc + 1]; ++nr) {
        if (connected(r, nr)) fn(nr);
      }
    }
  }
};

void FreeSpaceGrid::Config::validate() const {
  check(voxel_size_m, GT, 0.0, "voxel_size_m");
  check(deployment_depth_m, GT, 0.0, "deployment_depth_m");
  check(aerial_clearance_m, GT, 0.0, "aerial_clearance_m");
  check(min_region_m3, GE, 0.0, "min_region_m3");
}

FreeSpaceGrid::FreeSpaceGrid(const World& world, const ReachabilityMap& reach, const Config& config)
    : config_(config) {
  config_.validate();
  const Aabb& b = world.bounds();
  if (!b.valid()) throw std::invalid_argument("FreeSpaceGrid: the world has no bounds");
  const double s = config_.voxel_size_m;
  origin_ = b.min;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(1, static_cast<int>(std::ceil((b.max[a] - b.min[a]) / s)));
  }
  vol_ = s * s * s;
  const Runs runs = columnRuns(world, reach);
  std::vector<int> steps;
  std::vector<std::uint32_t> root;
  flyerSteps(runs, &steps, &root);
  std::vector<std::uint8_t> beyond(runs.size(), 0);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const bool fits = runs.runs[r].z1 - runs.runs[r].z0 >= config_.aerial_clearance_m;
    beyond[r] = fits && (steps[r] == kUnset || steps[r] * s >= config_.deployment_depth_m - 1e-9);
  }
  const std::vector<std::int32_t> run_region = beyondRegions(runs, beyond);
  classifyVoxels(runs, beyond, run_region);
  const std::vector<std::int32_t> renumber = dropSmallRegions();
  // Where the shortest ways into the kept regions start (a floor run, the region it leads to).
  std::set<std::pair<std::uint32_t, std::int32_t>> ways_in;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (run_region[r] >= 0 && renumber[run_region[r]] >= 0 && steps[r] != kUnset) {
      ways_in.emplace(root[r], renumber[run_region[r]]);
    }
  }
  std::uint32_t last = std::numeric_limits<std::uint32_t>::max();
  for (const auto& [r, region] : ways_in) {
    const std::size_t c = runs.column_of[r];
    const Vec3d p(origin_.x() + (static_cast<double>(c % dims_.x()) + 0.5) * s,
                  origin_.y() + (static_cast<double>(c / dims_.x()) + 0.5) * s, runs.runs[r].z0);
    if (r != last) beyond_roots_W_.push_back(p);
    last = r;
    ways_in_.push_back({p, region});
  }
}

int FreeSpaceGrid::regionEnteredNear(const Vec3d& p_W, double radius_m) const {
  int best = -1;
  double best_d = radius_m;
  for (const WayIn& w : ways_in_) {
    const double d = (w.root_W - p_W).norm();
    if (d <= best_d) {
      best_d = d;
      best = w.region;
    }
  }
  return best;
}

FreeSpaceGrid::Runs FreeSpaceGrid::columnRuns(const World& world,
                                              const ReachabilityMap& reach) const {
  const double s = config_.voxel_size_m;
  const std::size_t columns = static_cast<std::size_t>(dims_.x()) * dims_.y();
  Runs out;
  out.dims_x = dims_.x();
  out.dims_y = dims_.y();
  out.clearance_m = config_.aerial_clearance_m;
  out.begin.assign(columns + 1, 0);
  for (int iy = 0; iy < dims_.y(); ++iy) {
    for (int ix = 0; ix < dims_.x(); ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * dims_.x() + ix;
      out.begin[c] = static_cast<std::uint32_t>(out.runs.size());
      const double x = origin_.x() + (ix + 0.5) * s, y = origin_.y() + (iy + 0.5) * s;
      for (const GroundLevel& g : world.groundLevels(x, y)) {
        out.runs.push_back({static_cast<float>(g.z_m), static_cast<float>(g.z_m + g.clearance_m)});
        out.seed.push_back(reach.stateAt(Vec3d(x, y, g.z_m), 0.15) ==
                           ReachabilityMap::State::kReachable);
        out.column_of.push_back(static_cast<std::uint32_t>(c));
      }
    }
  }
  out.begin[columns] = static_cast<std::uint32_t>(out.runs.size());
  return out;
}

void FreeSpaceGrid::flyerSteps(const Runs& runs, std::vector<int>* steps,
                               std::vector<std::uint32_t>* root) const {
  // Breadth-first distance from the reachable floors through free space a flyer fits; root: the
  // reachable floor the way started from.
  steps->assign(runs.size(), kUnset);
  root->assign(runs.size(), 0);
  std::deque<std::size_t> queue;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (runs.seed[r]) {
      (*steps)[r] = 0;
      (*root)[r] = static_cast<std::uint32_t>(r);
      queue.push_back(r);
    }
  }
  while (!queue.empty()) {
    const std::size_t r = queue.front();
    queue.pop_front();
    runs.forNeighbours(r, [&](std::size_t nr) {
      if ((*steps)[nr] != kUnset) return;
      (*steps)[nr] = (*steps)[r] + 1;
      (*root)[nr] = (*root)[r];
      queue.push_back(nr);
    });
  }
}

std::vector<std::int32_t> FreeSpaceGrid::beyondRegions(const Runs& runs,
                                                       const std::vector<std::uint8_t>& beyond) {
  std::vector<std::int32_t> run_region(runs.size(), -1);
  std::deque<std::size_t> queue;
  for (std::size_t r0 = 0; r0 < runs.size(); ++r0) {
    if (!beyond[r0] || run_region[r0] >= 0) continue;
    const auto id = static_cast<std::int32_t>(region_voxels_.size());
    region_voxels_.push_back(0);
    run_region[r0] = id;
    queue.push_back(r0);
    while (!queue.empty()) {
      const std::size_t r = queue.front();
      queue.pop_front();
      runs.forNeighbours(r, [&](std::size_t nr) {
        if (!beyond[nr] || run_region[nr] >= 0) return;
        run_region[nr] = id;
        queue.push_back(nr);
      });
    }
  }
  return run_region;
}

void FreeSpaceGrid::classifyVoxels(const Runs& runs, const std::vector<std::uint8_t>& beyond,
                                   const std::vector<std::int32_t>& run_region) {
  // A voxel is free when its centre lies in a run, classified by that run.
  const double s = config_.voxel_size_m;
  const std::size_t columns = static_cast<std::size_t>(dims_.x()) * dims_.y();
  flags_.assign(columns * dims_.z(), 0);
  region_.assign(flags_.size(), -1);
  for (std::size_t c = 0; c < columns; ++c) {
    for (std::uint32_t r = runs.begin[c]; r < runs.begin[c + 1]; ++r) {
      const Run& run = runs.runs[r];
      const int iz0 = std::max(0, static_cast<int>(std::ceil((run.z0 - origin_.z()) / s - 0.5)));
      for (int iz = iz0; iz < dims_.z(); ++iz) {
        const double zc = origin_.z() + (iz + 0.5) * s;
        if (zc >= run.z1) break;
        if (zc < run.z0) continue;
        const std::size_t i = static_cast<std::size_t>(iz) * columns + c;
        flags_[i] = kFree | (beyond[r] ? kBeyond : 0);
        ++free_count_;
        if (beyond[r]) {
          ++beyond_count_;
          region_[i] = run_region[r];
          ++region_voxels_[run_region[r]];
        }
      }
    }
  }
}

std::vector<std::int32_t> FreeSpaceGrid::dropSmallRegions() {
  // Regions too small to need a flyer go back to the ground side; the rest are renumbered.
  std::vector<std::int32_t> renumber(region_voxels_.size(), -1);
  std::vector<std::size_t> kept;
  for (std::size_t r = 0; r < region_voxels_.size(); ++r) {
    if (region_voxels_[r] * vol_ >= config_.min_region_m3) {
      renumber[r] = static_cast<std::int32_t>(kept.size());
      kept.push_back(region_voxels_[r]);
    }
  }
  for (std::size_t i = 0; i < flags_.size(); ++i) {
    if (region_[i] < 0) continue;
    region_[i] = renumber[region_[i]];
    if (region_[i] < 0) {
      flags_[i] &= static_cast<std::uint8_t>(~kBeyond);
      --beyond_count_;
    }
  }
  region_voxels_ = std::move(kept);
  return renumber;
}

std::vector<Vec3d> FreeSpaceGrid::barrierPoints(const std::vector<Vec3d>& boundary_W) const {
  const double s = config_.voxel_size_m;
  const double radius = config_.deployment_depth_m + 2.0 * s;
  const int n = static_cast<int>(std::ceil(radius / s));
  std::vector<Vec3d> out;
  for (const Vec3d& b : boundary_W) {
    const Vec3i c = voxelOf(b);
    bool near = false;
    for (int dz = -n; dz <= n && !near; ++dz) {
      for (int dy = -n; dy <= n && !near; ++dy) {
        for (int dx = -n; dx <= n && !near; ++dx) {
          const std::int64_t v = index(c + Vec3i(dx, dy, dz));
          near = isBeyondBarrier(v) && (center(v) - b).norm() <= radius;
        }
      }
    }
    for (std::size_t k = 0; k < beyond_roots_W_.size() && !near; ++k) {
      near = (beyond_roots_W_[k] - b).norm() <= radius;
    }
    if (near) out.push_back(b);
  }
  return out;
}

std::int64_t FreeSpaceGrid::index(const Vec3i& v) const {
  if ((v.array() < 0).any() || (v.array() >= dims_.array()).any()) return -1;
  return (static_cast<std::int64_t>(v.z()) * dims_.y() + v.y()) * dims_.x() + v.x();
}

Vec3i FreeSpaceGrid::voxelOf(const Vec3d& p) const {
  if (!p.allFinite()) return Vec3i::Constant(-1);
  // Clamped to one voxel outside the grid so far points cannot overflow the cast.
  const Vec3d q = ((p - origin_) / config_.voxel_size_m)
                      .cwiseMax(Vec3d::Constant(-1.0))
                      .cwiseMin(dims_.cast<double>());
  return Vec3i(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
               static_cast<int>(std::floor(q.z())));
}

std::int64_t FreeSpaceGrid::indexOf(const Vec3d& p) const {
  if (!p.allFinite()) return -1;
  return index(voxelOf(p));
}

Vec3d FreeSpaceGrid::center(std::int64_t i) const {
  const std::int64_t nx = dims_.x(), ny = dims_.y();
  const std::int64_t ix = i % nx, iy = (i / nx) % ny, iz = i / (nx * ny);
  return origin_ + (Vec3d(ix, iy, iz) + Vec3d::Constant(0.5)) * config_.voxel_size_m;
}

}  // namespace me
