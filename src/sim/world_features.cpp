// WorldLayout's features on the approach: floor patches (water, ice, gravel, sand; partial and
// full width), narrows (down to 1.6 m), boulders and rubble, and a chamber at a bend.
//
// Solids keep every floor within 1 m of the drivable floor (Reachability's deployment depth), so
// none reads as a place to deploy at: boulders and rubble against a wall protrude at most 0.45 m,
// free-standing boulders (in halls) have a radius of at most 0.45 m and a drivable gap to every
// wall, and the narrows' blocks reach into the ceiling (no floor on top). The route (tunnel
// centrelines) passes every feature.
#include "marsupial_explorer/sim/world_layout.h"

#include <algorithm>
#include <cmath>

namespace me {
namespace {

constexpr double kDeg = M_PI / 180.0;
//! Between a free-standing boulder and a wall: wide enough for the Husky's footprint (0.77 m)
//! and the cells next to both walls, so the floor there is drivable [m].
constexpr double kBoulderGap_m = 1.4;

enum Feature { kWaterPartial, kWaterFull, kIce, kNarrows, kBoulders, kRubble, kGravel, kCount };

Vec2d xy(const Vec3d& p) { return p.head<2>(); }

/// A slot's frame: along d, across n (to the left), floor height z.
struct Frame {
  Vec3d a, d, n;
  double length, hw, height;
  Vec3d at(double s, double lateral, double dz = 0.0) const {
    return a + s * d + lateral * n + Vec3d(0.0, 0.0, dz);
  }
  double headingDeg() const { return std::atan2(d.y(), d.x()) / kDeg; }
};

std::vector<Vec2d> rect(const Frame& f, double s0, double s1, double l0, double l1) {
  return {xy(f.at(s0, l0)), xy(f.at(s1, l0)), xy(f.at(s1, l1)), xy(f.at(s0, l1))};
}

/// A floor patch (kWaterPartial, kWaterFull, kIce, kGravel) 1.5-3.5 m long in the slot; a partial
/// one covers one side from about the centreline, a full one reaches under both walls.
void addPatch(GenRandom& rng, const Frame& f, int kind, double side, const std::string& id,
              WorldSpec* spec) {
  const double wall = f.hw + 0.3;
  std::string name = "puddle";
  Material m = Material::kWater;
  double l0 = -wall, l1 = wall;  // full width
  auto partial = [&] {           // from about the centreline to one wall
    l0 = side * rng.uniform(-0.3, 0.3);
    l1 = side * wall;
  };
  if (kind == kWaterPartial) {
    partial();
  } else if (kind == kWaterFull) {
    name = "water";
  } else if (kind == kIce) {
    name = "ice";
    m = Material::kIce;
    if (!rng.chance(0.5)) partial();
  } else {
    name = "gravel";
    m = rng.chance(0.5) ? Material::kGravel : Material::kSand;
  }
  const double len = std::min(f.length, rng.uniform(1.5, 3.5));
  const double s0 = rng.uniform(0.0, f.length - len);
  const double z = f.a.z();
  spec->patches.push_back({name + "_" + id, m, rect(f, s0, s0 + len, l0, l1), z - 0.15, z + 0.15});
}

/// Two rock blocks from the walls leaving a 1.6-2.4 m gap, reaching into floor and ceiling; a
/// checkpoint in the gap.
void addNarrows(GenRandom& rng, const Frame& f, const std::string& id, WorldSpec* spec) {
  const double gap = rng.uniform(1.6, std::min(2.4, 2.0 * f.hw - 0.8));
  const double offset = rng.uniform(-1.0, 1.0) * std::min(0.3, f.hw - 0.5 * gap - 0.3);
  const double len = std::min(f.length, rng.uniform(1.2, 2.5));
  const double s = rng.uniform(0.5 * len, f.length - 0.5 * len);
  const double outer = f.hw + 0.6, size_z = f.height + 1.2;
  for (double sgn : {-1.0, 1.0}) {
    const double inner = offset + sgn * 0.5 * gap;
    WorldSpec::Rubble r;
    r.shape = WorldSpec::Rubble::Shape::kBox;
    r.center = f.at(s, 0.5 * (inner + sgn * outer), 0.5 * size_z - 0.2);
    r.size_m = Vec3d(len, std::abs(sgn * outer - inner), size_z);
    r.yaw_deg = f.headingDeg();
    r.material = Material::kRock;
    spec->rubble.push_back(r);
  }
  spec->checkpoints.push_back({"narrows_" + id, f.at(s, offset), true});
}

/// One or two boulders against the walls, protruding 0.3-0.45 m (free-standing ones stand in
/// halls, where they leave a drivable gap to every wall and stay off the route).
void addWallBoulders(GenRandom& rng, const Frame& f, double side, WorldSpec* spec) {
  const int n = rng.integer(1, 2);
  for (int i = 0; i < n; ++i) {
    WorldSpec::Rubble r;
    r.radius_m = rng.uniform(0.35, 0.6);
    const double protrusion = rng.uniform(0.3, 0.45), wall_side = i == 0 ? side : -side;
    r.center = f.at(rng.uniform(0.0, f.length), wall_side * (f.hw + r.radius_m - protrusion),
                    0.3 * r.radius_m);
    r.material = rng.chance(0.5) ? Material::kRubble : Material::kRock;
    spec->rubble.push_back(r);
  }
}

/// Two to four small boxes along one wall, protruding 0.15-0.3 m (plus their yaw).
void addRubble(GenRandom& rng, const Frame& f, double side, WorldSpec* spec) {
  const int n = rng.integer(2, 4);
  double s = rng.uniform(0.0, std::max(0.0, f.length - 0.8 * n));
  for (int i = 0; i < n && s < f.length; ++i, s += rng.uniform(0.6, 1.0)) {
    WorldSpec::Rubble r;
    r.shape = WorldSpec::Rubble::Shape::kBox;
    r.size_m = Vec3d(rng.uniform(0.25, 0.5), rng.uniform(0.25, 0.5), rng.uniform(0.15, 0.4));
    const double protrusion = rng.uniform(0.15, 0.3);
    r.center = f.at(s, side * (f.hw - protrusion + 0.5 * r.size_m.y()), 0.5 * r.size_m.z() - 0.05);
    r.yaw_deg = f.headingDeg() + rng.uniform(-25.0, 25.0);
    spec->rubble.push_back(r);
  }
}

}  // namespace

void WorldLayout::trimSlots() {
  // A junction is wider than its tunnels: a feature inside it would stand free in the junction.
  std::vector<Slot> kept;
  for (Slot s : slots_) {
    bool keep = true;
    for (const WorldSpec::Junction& j : spec_.junctions) {
      const double r = j.radius_m + 0.3, len = (s.b - s.a).norm();
      const Vec3d d = (s.b - s.a) / len, ac = s.a - j.center;
      // |a + t d - c| < r for t in (t0, t1)
      const double b = ac.head<2>().dot(d.head<2>()), q = ac.head<2>().squaredNorm() - r * r;
      const double disc = b * b - q;
      if (disc <= 0.0) continue;
      const double t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
      if (t1 <= 0.0 || t0 >= len) continue;
      // Keep the longer part outside (t0, t1).
      if (t0 > len - t1) {
        s.b = s.a + std::max(0.0, t0) * d;
      } else {
        s.a = s.a + std::min(len, t1) * d;
      }
      keep = (s.b - s.a).norm() >= 2.0;
      if (!keep) break;
    }
    if (keep) kept.push_back(s);
  }
  slots_ = kept;
}

bool WorldLayout::placeFeatures() {
  trimSlots();
  // Split long slots so a stretch can hold two features.
  std::vector<Slot> slots;
  for (const Slot& s : slots_) {
    const double len = (s.b - s.a).norm();
    if (len < 6.0) {
      slots.push_back(s);
      continue;
    }
    const Vec3d mid = 0.5 * (s.a + s.b), d = (s.b - s.a) / len;
    slots.push_back({s.a, mid - 0.5 * d, s.half_width_m, s.height_m});
    slots.push_back({mid + 0.5 * d, s.b, s.half_width_m, s.height_m});
  }
  if (slots.size() < 2) return false;
  auto shuffle = [&](auto& v) {
    for (std::size_t i = v.size(); i > 1; --i) {
      std::swap(v[i - 1], v[rng_.integer(0, static_cast<int>(i) - 1)]);
    }
  };
  // Solids and floor patches go to the slots independently (a puddle may lie in a narrows); the
  // first of each list is what every world has.
  std::vector<int> solids{kNarrows, kBoulders, kRubble, kBoulders, kRubble};
  std::vector<int> patches{kIce, kGravel, kWaterPartial};
  shuffle(patches);
  patches.insert(patches.begin(), rng_.chance(0.5) ? kWaterFull : kWaterPartial);
  shuffle(slots);
  for (std::size_t i = 0; i < slots.size() && i < solids.size(); ++i)
    addFeature(solids[i], slots[i]);
  shuffle(slots);
  for (std::size_t i = 0; i < slots.size() && i < patches.size(); ++i) {
    addFeature(patches[i], slots[i]);
  }
  return true;
}

void WorldLayout::addFeature(int kind, const Slot& slot) {
  Frame f;
  f.a = slot.a;
  f.length = (slot.b - slot.a).norm();
  f.d = (slot.b - slot.a) / f.length;
  f.n = Vec3d(-f.d.y(), f.d.x(), 0.0);
  f.hw = slot.half_width_m;
  f.height = slot.height_m;
  const double side = rng_.sign();
  const std::string id = std::to_string(spec_.patches.size() + spec_.rubble.size());
  switch (kind) {
    case kNarrows:
      addNarrows(rng_, f, id, &spec_);
      break;
    case kBoulders:
      addWallBoulders(rng_, f, side, &spec_);
      break;
    case kRubble:
      addRubble(rng_, f, side, &spec_);
      break;
    default:
      addPatch(rng_, f, kind, side, id, &spec_);
      break;
  }
}

void WorldLayout::addApproachChamber(std::size_t i) {
  const Vec3d v = main_[i];
  const Vec3d d = (v - main_[i - 1]).normalized(), n(-d.y(), d.x(), 0.0);
  const double len = rng_.uniform(7.0, 10.0), wide = width_m_ + rng_.uniform(2.0, 5.0);
  const double height = height_m_ + rng_.uniform(0.3, 1.0);
  const Footprint f{xy(v - 0.5 * len * d),
                    xy(v + 0.5 * len * d),
                    0.5 * wide,
                    v.z(),
                    v.z() + height,
                    {xy(v), xy(main_[i - 1]), xy(main_[i + 1])}};
  if (!clear(f)) return;
  reserve(f);
  // Features belong in tunnels: a narrows' blocks inside the hall would stand free in it.
  slots_.erase(std::remove_if(slots_.begin(), slots_.end(),
                              [&](const Slot& s) {
                                return segmentDistance2d(xy(s.a), xy(s.b), f.a, f.b) <
                                       f.radius_m + 0.5;
                              }),
               slots_.end());
  const Material floors[] = {Material::kDirt, Material::kGravel, Material::kAsphalt};
  const Vec3d half(0.5 * len, 0.5 * wide, 0.0);
  spec_.chambers.push_back({"hall_" + std::to_string(i), v - half, v + half + Vec3d(0, 0, height),
                            std::atan2(d.y(), d.x()) / kDeg, floors[rng_.integer(0, 2)]});
  // Free-standing boulders off the route (the tunnel in and the tunnel out).
  const Vec2d in = xy(main_[i - 1]), out = xy(main_[i + 1]);
  const double side = rng_.sign();
  const Vec3d corner = v + side * (0.5 * wide - 1.0) * n;
  for (int k = 0, placed = 0; k < 8 && placed < 2; ++k) {
    WorldSpec::Rubble r;
    r.radius_m = rng_.uniform(0.3, 0.45);
    const double keep = kBoulderGap_m + r.radius_m;  // from the hall's walls
    const Vec3d c = v + rng_.uniform(-0.5 * len + keep, 0.5 * len - keep) * d +
                    rng_.uniform(-0.5 * wide + keep, 0.5 * wide - keep) * n;
    auto far = [&](const Vec2d& a, const Vec2d& b) {
      const Vec2d ab = b - a;
      const double t = std::clamp((xy(c) - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      return (a + t * ab - xy(c)).norm() > r.radius_m + 1.2;
    };
    if (!far(in, xy(v)) || !far(xy(v), out) || (c - corner).norm() < r.radius_m + 1.2) continue;
    r.center = c + Vec3d(0.0, 0.0, 0.3 * r.radius_m);
    spec_.rubble.push_back(r);
    ++placed;
  }
  checkpoint("hall_" + std::to_string(i), corner, true);
}

}  // namespace me
