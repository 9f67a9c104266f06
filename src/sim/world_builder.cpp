#include "marsupial_explorer/sim/world_builder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace me {

double SplitMix64::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

namespace {

// Orientation of a tunnel segment: x along the segment (pitched), y horizontal, z "up".
Mat3d segmentRotation(const Vec3d& a, const Vec3d& b, double* length) {
  const Vec3d d = b - a;
  const double horizontal = std::hypot(d.x(), d.y());
  *length = d.norm();
  const double yaw = std::atan2(d.y(), d.x());
  const double pitch = -std::atan2(d.z(), horizontal);  // +y rotation tips x downwards
  return (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()))
      .toRotationMatrix();
}

}  // namespace

namespace {
/// The steepest grade (rise over run) of the segments of `tunnels` with an end at `v`.
double steepestGradeAt(const std::vector<TunnelSpec>& tunnels, const Vec3d& v) {
  constexpr double kSamePoint = 1e-3;  // [m]
  double max_grade = 0.0;
  for (const TunnelSpec& t : tunnels) {
    for (std::size_t i = 0; i + 1 < t.points.size(); ++i) {
      const Vec3d& a = t.points[i];
      const Vec3d& b = t.points[i + 1];
      if ((a - v).norm() > kSamePoint && (b - v).norm() > kSamePoint) continue;
      const Vec3d d = b - a;
      const double horizontal = std::hypot(d.x(), d.y());
      if (horizontal > 1e-9) max_grade = std::max(max_grade, std::abs(d.z()) / horizontal);
    }
  }
  return max_grade;
}
}  // namespace

void WorldBuilder::addTunnels(const std::vector<TunnelSpec>& tunnels) {
  for (const TunnelSpec& t : tunnels) {
    const double hw = 0.5 * t.width_m, hh = 0.5 * t.height_m;
    // At a crest (the pitch decreases: the top of a rise, the start of a descent) the two boxes'
    // end faces, square to their own grades, open a wedge of rock between them that stands on
    // the floor up to a joint disc lifted above it (a low roof, then a step onto its top). Both
    // boxes reach past the vertex by the wedge's width at the ceiling, over the other's floor.
    const auto pitchOf = [&](std::size_t i) {
      const Vec3d d = t.points[i + 1] - t.points[i];
      return std::atan2(d.z(), std::hypot(d.x(), d.y()));
    };
    const auto crestReach = [&](std::size_t vertex) {
      if (vertex == 0 || vertex + 1 >= t.points.size()) return 0.0;
      const double turn = pitchOf(vertex - 1) - pitchOf(vertex);
      return turn > 1e-6 ? t.height_m * std::tan(std::min(turn, 1.2)) + 0.05 : 0.0;
    };
    for (std::size_t i = 0; i + 1 < t.points.size(); ++i) {
      const Vec3d& a = t.points[i];
      const Vec3d& b = t.points[i + 1];
      double length = 0.0;
      const Mat3d R = segmentRotation(a, b, &length);
      if (length < 1e-6) continue;
      const double back = crestReach(i), ahead = crestReach(i + 1);
      Primitive p;
      p.kind = Primitive::Kind::kBox;
      p.R_W_P = R;
      p.half_m = Vec3d(0.5 * (length + back + ahead), hw, hh);
      p.center = 0.5 * (a + b) + R * Vec3d(0.5 * (ahead - back), 0.0, hh);
      world_->addCarve(p, t.floor, t.walls);
      if (t.wall_roughness_m > 0.0) addWallBlocks(t, a, b);
    }
    // Joint cylinders: at a change of pitch, a flat disc at the vertex height would sink below
    // the rising floor and leave a step, so the disc is lifted to the highest floor of any
    // segment at the vertex (of this tunnel or another one that meets it there).
    for (const Vec3d& v : t.points) {
      const double lift = hw * steepestGradeAt(tunnels, v);
      world_->addCarve(Primitive::cylinder(v + Vec3d(0.0, 0.0, lift + hh), hw, hh), t.floor,
                       t.walls);
    }
  }
}

void WorldBuilder::addWallBlocks(const TunnelSpec& t, const Vec3d& a, const Vec3d& b) {
  double length = 0.0;
  const Mat3d R = segmentRotation(a, b, &length);
  const double hw = 0.5 * t.width_m;
  const double keep_clear = hw + 0.5;  // no blocks in the mouths of joints and junctions
  for (int side = -1; side <= 1; side += 2) {
    double s = keep_clear + rng_.uniform(0.0, 0.5);
    while (true) {
      const double block_len = rng_.uniform(0.3, 1.0);
      if (s + block_len > length - keep_clear) break;
      const double depth = rng_.uniform(0.3, 1.0) * t.wall_roughness_m;
      const double z0 = rng_.uniform(0.0, 0.5) * t.height_m;
      const double z1 = std::min(t.height_m, z0 + rng_.uniform(0.3, 1.0) * t.height_m);
      const double thickness = depth + 0.3;  // reaches into the rock behind the wall
      Primitive p;
      p.kind = Primitive::Kind::kBox;
      p.R_W_P = R;
      p.half_m = Vec3d(0.5 * block_len, 0.5 * thickness, 0.5 * (z1 - z0));
      const double y = side * (hw - depth + 0.5 * thickness);
      p.center = a + R * Vec3d(s + 0.5 * block_len, y, 0.5 * (z0 + z1));
      const Vec3d behind = a + R * Vec3d(s + 0.5 * block_len, side * (hw + 0.1), 0.5 * (z0 + z1));
      if (wall_blocks_.size() >= kMaxWallBlocks) {
        throw std::invalid_argument("tunnel '" + t.name + "': its rough walls need more than " +
                                    std::to_string(kMaxWallBlocks) + " blocks (a segment of " +
                                    std::to_string(length) + " m)");
      }
      wall_blocks_.push_back({p, t.walls, behind});
      s += block_len + rng_.uniform(0.1, 0.8);
    }
  }
}

std::size_t WorldBuilder::finishWallBlocks() {
  std::size_t left_out = 0;
  for (const WallBlock& b : wall_blocks_) {
    bool open_behind = false;
    for (const Primitive& p : world_->primitives()) {
      if (p.role == Primitive::Role::kCarve && p.contains(b.behind_W)) {
        open_behind = true;
        break;
      }
    }
    if (open_behind) {
      ++left_out;
    } else {
      world_->addSolid(b.box, b.material);
    }
  }
  wall_blocks_.clear();
  return left_out;
}

void WorldBuilder::addStairs(const StairsSpec& s) {
  const Mat3d R = Eigen::AngleAxisd(s.yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
  const double total = s.count * s.run_m + s.landing_m;
  const double below = 0.2;  // steps reach into the floor so no gap opens under them
  for (int i = 1; i <= s.count; ++i) {
    const double x0 = (i - 1) * s.run_m;
    const double top = i * s.rise_m;
    Primitive p;
    p.kind = Primitive::Kind::kBox;
    p.R_W_P = R;
    p.half_m = Vec3d(0.5 * (total - x0), 0.5 * s.width_m, 0.5 * (top + below));
    p.center = s.start + R * Vec3d(0.5 * (x0 + total), 0.0, 0.5 * (top - below));
    world_->addSolid(p, s.material);
  }
}

}  // namespace me
