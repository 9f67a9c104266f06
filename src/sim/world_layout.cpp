// WorldLayout: the approach network every generated world shares, and its features.
//
// Tunnels are built so that no joint leaves a step (docs/worlds.md, "Generated worlds"): a tunnel
// bends only at a vertex whose two segments are flat; a grade is a straight stretch joined to
// flat ones at collinear vertices (the world builder lifts a grade's joint discs and closes the
// rock wedge at its crest, docs/worlds.md). Branches and loops leave through a junction wide enough
// that the tunnels' walls meet inside it (no acute rock corner, whose floor would lie farther than
// 1 m from the drivable floor and read as a place to deploy at).
#include "marsupial_explorer/sim/world_layout.h"

#include <algorithm>
#include <cmath>

namespace me {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kRockBetween_m = 1.0;          // rock kept between pieces that do not join
constexpr double kMinSeparation = 65.0 * kDeg;  // between tunnels leaving one junction

Vec2d xy(const Vec3d& p) { return p.head<2>(); }
Vec3d dir(double heading) { return Vec3d(std::cos(heading), std::sin(heading), 0.0); }
double headingOf(const Vec3d& from, const Vec3d& to) {
  return std::atan2(to.y() - from.y(), to.x() - from.x());
}
double angleBetween(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 2.0 * M_PI);
  return d > M_PI ? 2.0 * M_PI - d : d;
}
double pointSegment(const Vec2d& p, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 < 1e-12 ? 0.0 : std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (a + t * ab - p).norm();
}
bool segmentsCross(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  auto cross = [](const Vec2d& u, const Vec2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}
bool bendVertex(const std::vector<Vec3d>& path, std::size_t i) {
  const double z = path[i].z();
  return (i == 0 || std::abs(path[i - 1].z() - z) < 1e-9) &&
         (i + 1 == path.size() || std::abs(path[i + 1].z() - z) < 1e-9);
}

}  // namespace

double segmentDistance2d(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  if (segmentsCross(a, b, c, d)) return 0.0;
  return std::min(
      {pointSegment(a, c, d), pointSegment(b, c, d), pointSegment(c, a, b), pointSegment(d, a, b)});
}

WorldLayout::WorldLayout(WorldFamily family, std::uint32_t stream_seed)
    : family_(family), rng_(stream_seed) {}

bool WorldLayout::clear(const Footprint& f) const {
  for (const Footprint& g : footprints_) {
    if (f.z_lo_m > g.z_hi_m + kRockBetween_m || g.z_lo_m > f.z_hi_m + kRockBetween_m) continue;
    bool joined = false;
    for (const Vec2d& j : f.joints) {
      for (const Vec2d& k : g.joints) joined = joined || (j - k).norm() < 1e-6;
    }
    if (joined) continue;
    if (segmentDistance2d(f.a, f.b, g.a, g.b) < f.radius_m + g.radius_m + kRockBetween_m) {
      return false;
    }
  }
  return true;
}

WorldLayout::Path WorldLayout::makePath(const Vec3d& start, double heading, int segments,
                                        double min_len, double max_len, double max_turn,
                                        double max_grade, double hw) {
  // The grade (if any) on one inner segment: a straight stretch with flat ends hw + 1 m long.
  const int grade_at = (max_grade > 0.0 && segments >= 2 && rng_.chance(0.6))
                           ? rng_.integer(1, std::max(1, segments - 2))
                           : -1;
  Path path{{start}};
  Vec3d p = start;
  for (int s = 0; s < segments; ++s) {
    if (s > 0) heading += rng_.sign() * rng_.uniform(15.0 * kDeg, max_turn);
    const Vec3d d = dir(heading);
    const double flat = hw + 1.0;
    // A graded segment is long enough for its flat ends and at least 3 m of slope.
    const double len = s == grade_at ? rng_.uniform(std::max(min_len, 2.0 * flat + 3.0),
                                                    std::max(max_len, 2.0 * flat + 6.0))
                                     : rng_.uniform(min_len, max_len);
    if (s == grade_at) {
      const double slope_len = len - 2.0 * flat;
      const double grade = rng_.sign() * rng_.uniform(4.0 * kDeg, max_grade);
      const Vec3d foot = p + flat * d;
      const Vec3d top = foot + slope_len * d + Vec3d(0, 0, slope_len * std::tan(grade));
      path.points.push_back(foot);
      path.points.push_back(top);
      p = top + flat * d;
    } else {
      p += len * d;
    }
    path.points.push_back(p);
  }
  return path;
}

bool WorldLayout::addTunnel(WorldSpec::Tunnel t, const Path& path, const std::vector<Vec2d>& joints,
                            bool slots) {
  t.points = path.points;
  std::vector<Footprint> mine;
  const double hw = 0.5 * t.width_m;
  for (std::size_t i = 0; i + 1 < t.points.size(); ++i) {
    const Vec3d &a = t.points[i], &b = t.points[i + 1];
    Footprint f{xy(a), xy(b), hw, std::min(a.z(), b.z()), std::max(a.z(), b.z()) + t.height_m,
                joints};
    f.joints.push_back(xy(a));
    f.joints.push_back(xy(b));
    if (!clear(f)) return false;
    // The tunnel's own earlier segments: one that lies farther along the path than the
    // clearance needs must keep that clearance (the path does not curl back onto itself).
    const double needed = 2.0 * hw + kRockBetween_m;
    double along = 0.0;
    for (std::size_t k = mine.size(); k-- > 0;) {
      if (along >= needed && segmentDistance2d(f.a, f.b, mine[k].a, mine[k].b) < needed) {
        return false;
      }
      along += (mine[k].b - mine[k].a).norm();
    }
    mine.push_back(f);
  }
  footprints_.insert(footprints_.end(), mine.begin(), mine.end());
  if (slots) {
    for (std::size_t i = 0; i + 1 < t.points.size(); ++i) {
      const Vec3d &a = t.points[i], &b = t.points[i + 1];
      const double len = (b - a).norm(), keep = 0.5 * hw + 1.0;
      if (std::abs(a.z() - b.z()) > 1e-9 || len - 2.0 * keep < 2.0) continue;
      const Vec3d d = (b - a) / len;
      slots_.push_back({a + keep * d, b - keep * d, hw, t.height_m});
    }
  }
  spec_.tunnels.push_back(std::move(t));
  return true;
}

void WorldLayout::addJunction(const Vec3d& at, const std::vector<double>& headings) {
  double min_sep = M_PI;
  for (std::size_t i = 0; i < headings.size(); ++i) {
    for (std::size_t j = i + 1; j < headings.size(); ++j) {
      min_sep = std::min(min_sep, angleBetween(headings[i], headings[j]));
    }
  }
  const double hw = 0.5 * width_m_;
  // Two tunnels leaving at min_sep meet wall to wall at hw / sin(min_sep / 2) from the centre.
  const double radius = std::max(hw + 0.8, hw / std::sin(0.5 * min_sep) + 0.3);
  spec_.junctions.push_back({at, radius, height_m_ + 0.3, floor_});
  reserve({xy(at), xy(at), radius, at.z(), at.z() + height_m_, {xy(at)}});
}

bool WorldLayout::buildApproach() {
  width_m_ = rng_.uniform(3.4, 4.6);
  height_m_ = rng_.uniform(2.6, 3.1);
  roughness_m_ = rng_.uniform(0.03, 0.12);
  const double h0 = rng_.uniform(0.0, 2.0 * M_PI);
  const double max_grade = (family_ == WorldFamily::kOpen ? 15.0 : 12.0) * kDeg;
  const Material floors[] = {Material::kDirt, Material::kDirt, Material::kAsphalt,
                             Material::kGravel};
  floor_ = floors[rng_.integer(0, 3)];
  const WorldSpec::Tunnel main{"main", {}, width_m_, height_m_, roughness_m_, floor_};
  const Path path = makePath(Vec3d::Zero(), h0, rng_.integer(3, 4), 6.0, 10.0, 50.0 * kDeg,
                             max_grade, 0.5 * width_m_);
  main_ = path.points;
  if (!addTunnel(main, path, {}, true)) return false;
  spec_.start = main_[0] + 1.5 * dir(h0);
  spec_.start_yaw_deg = h0 / kDeg;
  checkpoint("start_area", main_[0] + 2.5 * dir(h0), true);
  for (std::size_t i = 1; i + 1 < main_.size(); ++i) {
    checkpoint("main_" + std::to_string(i), main_[i], true);
  }
  for (const Vec3d& p : main_) route_.push_back(p);
  route_.front() = spec_.start;
  return true;
}

bool WorldLayout::addBranch(std::size_t i) {
  const Vec3d v = main_[i];
  const double in = headingOf(v, main_[i - 1]), out = headingOf(v, main_[i + 1]);
  for (int attempt = 0; attempt < 10; ++attempt) {
    const double h = rng_.uniform(0.0, 2.0 * M_PI);
    if (angleBetween(h, in) < kMinSeparation || angleBetween(h, out) < kMinSeparation) continue;
    const double width = rng_.uniform(3.0, width_m_);
    const WorldSpec::Tunnel t{
        "branch_" + std::to_string(i), {}, width, height_m_, roughness_m_, floor_};
    const Path path = makePath(v, h, rng_.integer(1, 2), 4.0, 7.0, 35.0 * kDeg, 0.0, 0.5 * width);
    const Vec3d end = path.points.back();
    const Vec3d back = (path.points[path.points.size() - 2] - end).normalized();
    if (!addTunnel(t, path, {xy(v)}, true)) continue;
    addJunction(v, {in, out, h});
    checkpoint("branch_" + std::to_string(i) + "_end", end + 0.5 * back, true);
    return true;
  }
  return false;
}

bool WorldLayout::addLoop() {
  std::vector<std::size_t> bends;
  for (std::size_t i = 1; i < main_.size(); ++i) {
    if (bendVertex(main_, i)) bends.push_back(i);
  }
  for (int attempt = 0; attempt < 10 && bends.size() >= 2; ++attempt) {
    const std::size_t a = bends[rng_.integer(0, static_cast<int>(bends.size()) - 2)];
    const std::size_t b = bends[rng_.integer(0, static_cast<int>(bends.size()) - 1)];
    if (b <= a + 1 || std::abs(main_[a].z() - main_[b].z()) > 1e-9) continue;
    const Vec3d va = main_[a], vb = main_[b];
    if ((vb - va).norm() < 6.0) continue;
    // Out perpendicular to the chord, across, and back: the loop leaves both junctions at a
    // wide angle to the main tunnel.
    const Vec3d chord = (vb - va).normalized();
    const Vec3d offset = rng_.sign() * rng_.uniform(6.0, 10.0) * Vec3d(-chord.y(), chord.x(), 0.0);
    const Vec3d ca = va + offset, cb = vb + offset;
    const double ha = headingOf(va, ca), hb = headingOf(vb, cb);
    auto separated = [&](std::size_t i, double h) {
      if (angleBetween(h, headingOf(main_[i], main_[i - 1])) < kMinSeparation) return false;
      return i + 1 == main_.size() ||
             angleBetween(h, headingOf(main_[i], main_[i + 1])) >= kMinSeparation;
    };
    if (!separated(a, ha) || !separated(b, hb)) continue;
    const double width = rng_.uniform(3.2, width_m_);
    const WorldSpec::Tunnel t{"loop", {}, width, height_m_, roughness_m_, floor_};
    if (!addTunnel(t, {{va, ca, cb, vb}}, {xy(va), xy(vb)}, true)) continue;
    addJunction(va, {headingOf(va, main_[a - 1]), headingOf(va, main_[a + 1]), ha});
    std::vector<double> at_b{headingOf(vb, main_[b - 1]), hb};
    if (b + 1 < main_.size()) at_b.push_back(headingOf(vb, main_[b + 1]));
    addJunction(vb, at_b);
    const Vec3d mid = 0.5 * (ca + cb);
    checkpoint("loop_mid", mid, true);
    // The route goes round the loop: out along the main tunnel, back through the loop.
    route_.resize(b + 1);
    route_.push_back(cb);
    route_.push_back(ca);
    route_.push_back(va);
    return true;
  }
  return false;
}

void WorldLayout::checkpoint(const std::string& name, const Vec3d& p, bool reachable) {
  spec_.checkpoints.push_back({name, p, reachable});
}

std::optional<WorldSpec> WorldLayout::build(double max_extent_m) {
  if (!buildApproach()) {
    why_ = "the main tunnel curls back onto itself";
    return std::nullopt;
  }
  if (family_ == WorldFamily::kOpen && !addLoop()) {
    why_ = "no room for a loop";
    return std::nullopt;
  }
  // One or two dead-end branches (at least one: a layout without room for one is rejected) and
  // perhaps a hall, each at its own bend vertex.
  std::vector<std::size_t> free;
  for (std::size_t i = 1; i + 1 < main_.size(); ++i) {
    bool used = !bendVertex(main_, i);
    for (const auto& j : spec_.junctions)
      used = used || (xy(j.center) - xy(main_[i])).norm() < 1e-6;
    if (!used) free.push_back(i);
  }
  for (std::size_t k = free.size(); k > 1; --k) {
    std::swap(free[k - 1], free[rng_.integer(0, static_cast<int>(k) - 1)]);
  }
  int branches = rng_.integer(1, 2);
  const int wanted = branches;
  std::optional<std::size_t> hall;
  if (rng_.chance(family_ == WorldFamily::kOpen ? 0.7 : 0.5) && free.size() >= 2) {
    hall = free.back();
    free.pop_back();
  }
  for (std::size_t i : free) {
    if (branches > 0 && addBranch(i)) --branches;
  }
  if (hall && branches == wanted && addBranch(*hall)) {  // the hall's vertex as a last resort
    --branches;
    hall.reset();
  }
  if (branches == wanted) {
    why_ = "no room for a side branch";
    return std::nullopt;
  }
  if (hall) addApproachChamber(*hall);
  if (family_ == WorldFamily::kOpen) {
    const Vec3d end = main_.back(), back = (main_[main_.size() - 2] - end).normalized();
    checkpoint("main_end", end + 0.5 * back, true);
  } else if (!addBarrier()) {
    if (why_.empty()) why_ = "no room for the barrier";
    return std::nullopt;
  }
  if (!placeFeatures()) {
    why_ = "too few straight stretches for the features";
    return std::nullopt;
  }
  Vec2d lo = Vec2d::Constant(1e9), hi = Vec2d::Constant(-1e9);
  for (const Footprint& f : footprints_) {
    lo = lo.cwiseMin(f.a.cwiseMin(f.b) - Vec2d::Constant(f.radius_m));
    hi = hi.cwiseMax(f.a.cwiseMax(f.b) + Vec2d::Constant(f.radius_m));
  }
  if ((hi - lo).maxCoeff() > max_extent_m) {
    why_ = "extent " + std::to_string((hi - lo).maxCoeff()) + " m is too large";
    return std::nullopt;
  }
  for (const Vec3d& p : route_) spec_.route.push_back(xy(p));
  return spec_;
}

}  // namespace me
