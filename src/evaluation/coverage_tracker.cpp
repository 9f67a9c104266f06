#include "marsupial_explorer/evaluation/coverage_tracker.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace me {
namespace {

constexpr double kDeg = M_PI / 180.0;

double frac(double x) { return x - std::floor(x); }

/// Voxels the segment origin + t·dir, t in [0, t_max), passes through (Amanatides–Woo).
template <typename Fn>
void walkVoxels(const FreeSpaceGrid& g, const Vec3d& o, const Vec3d& dir, double t_max, Fn&& fn) {
  const double s = g.config().voxel_size_m;
  Vec3i v = g.voxelOf(o);
  if (g.index(v) < 0) return;
  Vec3i step;
  Vec3d t_next, t_delta;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0) {
      step[a] = 1;
      t_next[a] = (g.origin()[a] + (v[a] + 1) * s - o[a]) / dir[a];
      t_delta[a] = s / dir[a];
    } else if (dir[a] < 0) {
      step[a] = -1;
      t_next[a] = (g.origin()[a] + v[a] * s - o[a]) / dir[a];
      t_delta[a] = -s / dir[a];
    } else {
      step[a] = 0;
      t_next[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    }
  }
  double t = 0.0;
  while (t < t_max) {
    const std::int64_t i = g.index(v);
    if (i < 0) return;
    fn(i);
    int a = 0;
    if (t_next[1] < t_next[a]) a = 1;
    if (t_next[2] < t_next[a]) a = 2;
    t = t_next[a];
    t_next[a] += t_delta[a];
    v[a] += step[a];
  }
}

}  // namespace

const char* evalRobotName(EvalRobot r) { return r == EvalRobot::kGround ? "ground" : "aerial"; }

void CoverageSensor::validate(const std::string& p) const {
  check(offset_B_m.norm(), LT, 1e3, p + "offset_B_m");
  check(max_range_m, GT, 0.0, p + "max_range_m");
  checkInRange(vertical_fov_deg, 1e-6, 180.0, p + "vertical_fov_deg");
  checkInRange(vertical_center_deg, -90.0, 90.0, p + "vertical_center_deg");
  checkInRange(horizontal_fov_deg, 1e-6, 360.0, p + "horizontal_fov_deg");
  check(rays_vertical, GE, 1, p + "rays_vertical");
  check(rays_horizontal, GE, 1, p + "rays_horizontal");
}

CoverageTracker::Config::Config() {
  sensor[1].offset_B_m = Vec3d(0.0, 0.0, 0.10);  // RobotModel::aerial(): LiDAR 0.1 m above
  // The drone's near-spherical fan (config/mission/mission_sim.yaml aerial/lidar), with the
  // ground fan's ray density per degree.
  sensor[1].vertical_fov_deg = 170.0;
  sensor[1].rays_vertical = 60;
}

void CoverageTracker::Config::validate() const {
  sensor[0].validate("ground/");
  sensor[1].validate("aerial/");
  check(min_update_period_s, GE, 0.0, "min_update_period_s");
  check(trajectory_spacing_m, GE, 0.0, "trajectory_spacing_m");
}

CoverageTracker::CoverageTracker(const World& world, const FreeSpaceGrid& grid,
                                 const Config& config)
    : world_(&world), grid_(&grid), config_(config) {
  config_.validate();
  seen_.assign(grid.size(), 0);
  last_t_.fill(-std::numeric_limits<double>::infinity());
  for (auto& rc : region_count_) rc.assign(grid.regionCount(), 0);
}

Transform CoverageTracker::sensorPose(EvalRobot r, const Transform& T_W_B) const {
  Transform T_B_S = Transform::Identity();
  T_B_S.translation() = config_.sensor[static_cast<int>(r)].offset_B_m;
  return T_W_B * T_B_S;
}

std::vector<std::int64_t> CoverageTracker::visibleVoxels(EvalRobot r, const Transform& T_W_B,
                                                         std::uint64_t k) const {
  const CoverageSensor& c = config_.sensor[static_cast<int>(r)];
  const Transform T_W_S = sensorPose(r, T_W_B);
  const Vec3d o = T_W_S.translation();
  // A rotating sub-ray offset (R2 low-discrepancy sequence): successive views fill the gaps
  // between the rays of the sub-sampled fan.
  const double ju = frac(0.5 + k * 0.7548776662466927), jv = frac(0.5 + k * 0.5698402909980532);
  const double el0 = (c.vertical_center_deg - 0.5 * c.vertical_fov_deg) * kDeg;
  const double del = c.vertical_fov_deg * kDeg / c.rays_vertical;
  const double az0 = -0.5 * c.horizontal_fov_deg * kDeg;
  const double daz = c.horizontal_fov_deg * kDeg / c.rays_horizontal;
  std::vector<std::int64_t> out;
  for (int i = 0; i < c.rays_vertical; ++i) {
    const double el = el0 + (i + jv) * del;
    for (int j = 0; j < c.rays_horizontal; ++j) {
      const double az = az0 + (j + ju) * daz;
      const Vec3d d_S(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Vec3d d_W = T_W_S.linear() * d_S;
      const auto hit = world_->raycast(o, d_W, c.max_range_m);
      const double t_max = hit ? hit->distance_m : c.max_range_m;
      walkVoxels(*grid_, o, d_W, t_max, [&](std::int64_t v) {
        if (grid_->isFree(v)) out.push_back(v);
      });
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::int64_t> CoverageTracker::visibleVoxelsBruteForce(EvalRobot r,
                                                                   const Transform& T_W_B) const {
  const CoverageSensor& c = config_.sensor[static_cast<int>(r)];
  const Transform T_W_S = sensorPose(r, T_W_B);
  const Transform T_S_W = T_W_S.inverse();
  const Vec3d o = T_W_S.translation();
  const double el_lo = (c.vertical_center_deg - 0.5 * c.vertical_fov_deg) * kDeg;
  const double el_hi = (c.vertical_center_deg + 0.5 * c.vertical_fov_deg) * kDeg;
  const double half_az = 0.5 * c.horizontal_fov_deg * kDeg;
  const double s = grid_->config().voxel_size_m;
  const Vec3i lo = grid_->voxelOf(o - Vec3d::Constant(c.max_range_m)).cwiseMax(Vec3i::Zero());
  const Vec3i hi =
      grid_->voxelOf(o + Vec3d::Constant(c.max_range_m)).cwiseMin(grid_->dims() - Vec3i::Ones());
  std::vector<std::int64_t> out;
  for (int iz = lo.z(); iz <= hi.z(); ++iz) {
    for (int iy = lo.y(); iy <= hi.y(); ++iy) {
      for (int ix = lo.x(); ix <= hi.x(); ++ix) {
        const std::int64_t v = grid_->index(Vec3i(ix, iy, iz));
        if (!grid_->isFree(v)) continue;
        const Vec3d p = grid_->center(v);
        const Vec3d d_W = p - o;
        const double range = d_W.norm();
        if (range > c.max_range_m) continue;
        if (range < 1e-9) {
          out.push_back(v);
          continue;
        }
        const Vec3d d_S = T_S_W.linear() * d_W;
        const double el = std::atan2(d_S.z(), std::hypot(d_S.x(), d_S.y()));
        const double az = std::atan2(d_S.y(), d_S.x());
        if (el < el_lo || el > el_hi || std::abs(az) > half_az) continue;
        const auto hit = world_->raycast(o, d_W / range, range);
        if (hit && hit->distance_m < range - 1e-3 * s) continue;
        out.push_back(v);
      }
    }
  }
  return out;
}

std::size_t CoverageTracker::update(EvalRobot r, double t_s, const Transform& T_W_B) {
  const int ri = static_cast<int>(r);
  if (!std::isfinite(t_s) || !T_W_B.matrix().allFinite() || t_s < last_t_[ri]) {
    ++skipped_;
    return 0;
  }
  if (t_s - last_t_[ri] < config_.min_update_period_s) return 0;
  last_t_[ri] = t_s;
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << ri);
  std::size_t added = 0;
  for (std::int64_t v : visibleVoxels(r, T_W_B, updates_[ri])) {
    std::uint8_t& s = seen_[v];
    if (s & bit) continue;
    const bool was_seen = s != 0;
    s |= bit;
    ++added;
    ++count_[ri];
    const bool beyond = grid_->isBeyondBarrier(v);
    if (beyond) {
      ++beyond_[ri];
      ++region_count_[ri][grid_->region(v)];
    }
    if (!was_seen) {
      ++combined_;
      if (beyond) ++beyond_combined_;
    }
  }
  ++updates_[ri];
  auto& traj = trajectory_[ri];
  const Vec3d p = T_W_B.translation();
  if (traj.empty() || (traj.back() - p).norm() >= config_.trajectory_spacing_m) traj.push_back(p);
  CoverageSample sample;
  sample.t_s = t_s;
  sample.ground_m3 = exploredM3(EvalRobot::kGround);
  sample.aerial_m3 = exploredM3(EvalRobot::kAerial);
  sample.combined_m3 = combinedM3();
  sample.beyond_aerial_m3 = beyondExploredM3(EvalRobot::kAerial);
  sample.beyond_combined_m3 = beyondCombinedM3();
  if (!samples_.empty() && samples_.back().t_s == t_s) {
    samples_.back() = sample;
  } else {
    samples_.push_back(sample);
  }
  return added;
}

std::size_t CoverageTracker::regionExplored(EvalRobot r, int region) const {
  const auto& rc = region_count_[static_cast<int>(r)];
  return region >= 0 && static_cast<std::size_t>(region) < rc.size() ? rc[region] : 0;
}

bool CoverageTracker::explored(EvalRobot r, std::int64_t voxel) const {
  return voxel >= 0 && static_cast<std::size_t>(voxel) < seen_.size() &&
         (seen_[voxel] & (1u << static_cast<int>(r)));
}

}  // namespace me
