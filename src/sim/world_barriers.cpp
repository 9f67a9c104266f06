// WorldLayout's barriers: what the family puts at the end of the approach tunnel, and the
// aerial-only space beyond it. Each barrier names its Site (where the deployment boundary must
// lie), a checkpoint the ground robot reaches just before it and checkpoints beyond it that it
// cannot reach.
#include "marsupial_explorer/sim/world_layout.h"

#include <algorithm>
#include <cmath>

namespace me {
namespace {

constexpr double kDeg = M_PI / 180.0;

Vec2d xy(const Vec3d& p) { return p.head<2>(); }
Vec3d dir(double heading) { return Vec3d(std::cos(heading), std::sin(heading), 0.0); }

/// A chamber as the box from `from` along heading, `length` long, `wide` across, z0 to z1.
WorldSpec::Chamber boxAlong(const std::string& name, const Vec3d& from, double heading,
                            double length, double wide, double z0, double z1) {
  const Vec3d c = from + 0.5 * length * dir(heading);
  const Vec3d half(0.5 * length, 0.5 * wide, 0.0);
  WorldSpec::Chamber ch;
  ch.name = name;
  ch.min = Vec3d(c.x() - half.x(), c.y() - half.y(), z0);
  ch.max = Vec3d(c.x() + half.x(), c.y() + half.y(), z1);
  ch.yaw_deg = heading / kDeg;
  return ch;
}

}  // namespace

bool WorldLayout::addBarrier() {
  switch (family_) {
    case WorldFamily::kDrop:
      return addDrop();
    case WorldFamily::kPit:
      return addPit();
    case WorldFamily::kStairsUp:
      return addStairsUp();
    case WorldFamily::kStairsDown:
      return addStairsDown();
    case WorldFamily::kShaft:
      return addShaft();
    default:
      return false;
  }
}

bool WorldLayout::addGoingOn(const std::string& name, const std::vector<Vec3d>& lead,
                             double heading, const std::vector<Vec2d>& joints) {
  // Beyond the barrier grades may reach 20°: the ground robot never drives there.
  Path path = makePath(lead.back(), heading, 2, 5.0, 8.0, 40.0 * kDeg, 20.0 * kDeg, 0.5 * width_m_);
  path.points.insert(path.points.begin(), lead.begin(), lead.end() - 1);
  const WorldSpec::Tunnel t{name, {}, width_m_, height_m_, roughness_m_, floor_};
  if (!addTunnel(t, path, joints, false)) return false;
  const Vec3d end = path.points.back();
  const Vec3d back = (path.points[path.points.size() - 2] - end).normalized();
  checkpoint(name + "_end", end + 0.5 * back, false);
  return true;
}

bool WorldLayout::addDrop() {
  const Vec3d e = main_.back();
  const Vec3d d = (e - main_[main_.size() - 2]).normalized();
  const double h = std::atan2(d.y(), d.x());
  const double drop = rng_.uniform(1.0, 4.0), len = rng_.uniform(8.0, 12.0);
  const double wide = width_m_ + rng_.uniform(1.5, 4.0);
  const double z0 = e.z() - drop, z1 = e.z() + height_m_ + rng_.uniform(0.3, 1.0);
  const Vec3d exit = e + (len - 1.0) * d - Vec3d(0, 0, drop);
  const Footprint cavern{xy(e), xy(e + len * d), 0.5 * wide, z0, z1, {xy(e), xy(exit)}};
  if (!clear(cavern)) return false;
  reserve(cavern);
  spec_.chambers.push_back(boxAlong("cavern", e, h, len, wide, z0, z1));
  if (!addGoingOn("lower", {exit}, h + rng_.uniform(-40.0, 40.0) * kDeg, {xy(exit)})) {
    return false;
  }
  checkpoint("ledge", e - 1.0 * d, true);
  checkpoint("cavern_floor", e + 0.5 * len * d - Vec3d(0, 0, drop), false);
  sites_.push_back({"ledge", e});
  route_.back() = e - 1.2 * d;
  return true;
}

bool WorldLayout::addPit() {
  const Vec3d e = main_.back();
  const Vec3d d = (e - main_[main_.size() - 2]).normalized();
  const double h = std::atan2(d.y(), d.x()), hw = 0.5 * width_m_;
  const double pit_len = rng_.uniform(1.5, 3.0), depth = rng_.uniform(1.0, 3.0);
  const double straight = pit_len + 2.0 * (hw + 2.0) + rng_.uniform(0.0, 2.0);
  const Vec3d f = e + straight * d;
  const Vec3d c = e + 0.5 * straight * d;
  if (!addGoingOn("beyond_pit", {e, f}, h + rng_.sign() * rng_.uniform(15.0, 45.0) * kDeg,
                  {xy(e)})) {
    return false;
  }
  spec_.pits.push_back({"pit", c, Vec2d(pit_len, width_m_ + 0.3), depth, h / kDeg});
  checkpoint("before_pit", c - (0.5 * pit_len + 1.0) * d, true);
  checkpoint("pit_bottom", c - Vec3d(0, 0, depth), false);
  checkpoint("beyond_pit", c + (0.5 * pit_len + 1.5) * d, false);
  sites_.push_back({"pit", c});
  route_.push_back(c - (0.5 * pit_len + 1.2) * d);
  return true;
}

bool WorldLayout::addStairsUp() {
  const Vec3d e = main_.back();
  const Vec3d d = (e - main_[main_.size() - 2]).normalized();
  const double h = std::atan2(d.y(), d.x());
  WorldSpec::Stairs s;
  s.rise_m = rng_.uniform(0.17, 0.22);
  s.run_m = rng_.uniform(0.25, 0.30);
  s.count = static_cast<int>(std::round(rng_.uniform(2.6, 3.4) / s.rise_m));
  s.width_m = width_m_;
  s.landing_m = 0.5;
  s.start = e + 1.0 * d;
  s.yaw_deg = h / kDeg;
  const double rise = s.count * s.rise_m, flight = s.count * s.run_m + s.landing_m;
  const Vec3d top = s.start + flight * d + Vec3d(0, 0, rise);  // far end of the landing
  const double gallery_len = rng_.uniform(7.0, 11.0), wide = width_m_ + rng_.uniform(1.0, 3.0);
  const double gallery_height = rng_.uniform(2.6, 3.2);
  const Vec3d upper = top + (gallery_len - 1.0) * d;
  const Footprint f{xy(e), xy(top + gallery_len * d), 0.5 * wide,
                    e.z(), top.z() + gallery_height,  {xy(e), xy(upper)}};
  if (!clear(f)) return false;
  reserve(f);
  const double to_top = (top - e).head<2>().norm();
  spec_.chambers.push_back(
      boxAlong("stairwell", e, h, to_top, width_m_, e.z(), top.z() + height_m_));
  spec_.chambers.push_back(boxAlong("gallery", top - 0.5 * d, h, gallery_len + 0.5, wide, top.z(),
                                    top.z() + gallery_height));
  spec_.stairs.push_back(s);
  if (rng_.chance(0.7) &&
      !addGoingOn("upper", {upper}, h + rng_.uniform(-40.0, 40.0) * kDeg, {xy(upper)})) {
    return false;
  }
  if (rng_.chance(0.6)) {
    const double l = 0.5 * width_m_ + 0.3;
    const Vec3d a = e - 2.5 * d, n(-d.y(), d.x(), 0.0);
    spec_.patches.push_back(
        {"stair_foot_gravel",
         Material::kGravel,
         {xy(a - l * n), xy(s.start - l * n), xy(s.start + l * n), xy(a + l * n)},
         e.z() - 0.15,
         e.z() + 0.15});
  }
  const int k = s.count / 2;
  checkpoint("stair_foot", e, true);
  checkpoint("on_stairs", s.start + (k - 0.5) * s.run_m * d + Vec3d(0, 0, k * s.rise_m), false);
  checkpoint("gallery", top + 0.5 * gallery_len * d, false);
  sites_.push_back({"stairs", s.start});
  return true;
}

bool WorldLayout::addStairsDown() {
  const Vec3d e = main_.back();
  const Vec3d d = (e - main_[main_.size() - 2]).normalized();
  const double h = std::atan2(d.y(), d.x());
  WorldSpec::Stairs s;
  s.rise_m = rng_.uniform(0.17, 0.22);
  s.run_m = rng_.uniform(0.25, 0.30);
  s.count = static_cast<int>(std::round(rng_.uniform(2.0, 3.4) / s.rise_m));
  s.width_m = width_m_;
  s.landing_m = 0.4;
  const double fall = s.count * s.rise_m, flight = s.count * s.run_m + s.landing_m;
  s.start = e + flight * d - Vec3d(0, 0, fall);  // the foot; the flight rises back towards e
  s.yaw_deg = h / kDeg + 180.0;
  const Vec3d lower = s.start + 1.5 * d;
  const double len = flight + 2.5;
  const Footprint f{xy(e),        xy(e + len * d),   0.5 * width_m_,
                    e.z() - fall, e.z() + height_m_, {xy(e), xy(lower)}};
  if (!clear(f)) return false;
  reserve(f);
  spec_.chambers.push_back(
      boxAlong("stairwell", e, h, len, width_m_, e.z() - fall, e.z() + height_m_));
  spec_.stairs.push_back(s);
  if (!addGoingOn("lower", {lower}, h + rng_.uniform(-45.0, 45.0) * kDeg, {xy(lower)})) {
    return false;
  }
  const int k = s.count / 2;
  checkpoint("stair_top", e - 1.0 * d, true);
  checkpoint("on_stairs", s.start - (k - 0.5) * s.run_m * d + Vec3d(0, 0, k * s.rise_m), false);
  checkpoint("stair_foot", s.start + 0.8 * d, false);
  sites_.push_back({"stairs", e});
  route_.back() = e - 1.0 * d;
  return true;
}

bool WorldLayout::addShaft() {
  const Vec3d e = main_.back();
  const double hw = 0.5 * width_m_;
  double top = -1e9;
  for (const Footprint& f : footprints_) top = std::max(top, f.z_hi_m);
  WorldSpec::Shaft shaft;
  shaft.center = xy(e);
  shaft.radius_m = std::min(hw - 0.2, rng_.uniform(1.0, 1.5));
  const double loft_z = top + rng_.uniform(2.5, 5.0), loft_height = rng_.uniform(2.5, 3.0);
  shaft.z_min_m = e.z() + height_m_ - 0.3;
  shaft.z_max_m = loft_z + 0.5;
  const double len = rng_.uniform(7.0, 10.0), wide = rng_.uniform(5.5, 8.0);
  const double yaw = rng_.uniform(0.0, M_PI);
  const Vec3d axis = dir(yaw);
  const Vec3d c = e + rng_.sign() * rng_.uniform(0.5, 0.5 * len - shaft.radius_m - 0.5) * axis;
  const Vec3d half(0.5 * len, 0.5 * wide, 0.0);
  spec_.chambers.push_back({"loft", Vec3d(c.x() - half.x(), c.y() - half.y(), loft_z),
                            Vec3d(c.x() + half.x(), c.y() + half.y(), loft_z + loft_height),
                            yaw / kDeg, Material::kGravel});
  reserve({xy(c - half.x() * axis),
           xy(c + half.x() * axis),
           0.5 * wide,
           loft_z,
           loft_z + loft_height,
           {}});
  spec_.shafts.push_back(shaft);
  const Vec3d away = ((c - e).head<2>().norm() > 1e-6 ? (c - e).normalized() : axis);
  checkpoint("under_shaft", e, true);
  checkpoint("loft", Vec3d(c.x(), c.y(), loft_z) + (0.5 * len - 1.0) * away, false);
  checkpoint("loft_side",
             Vec3d(c.x(), c.y(), loft_z) + (0.5 * wide - 1.0) * Vec3d(-axis.y(), axis.x(), 0.0),
             false);
  sites_.push_back({"shaft", e});
  return true;
}

}  // namespace me
