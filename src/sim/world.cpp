#include "marsupial_explorer/sim/world.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace me {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kJoinEps = 1e-7;  // carved volumes closer than this along a ray are joined

// Per-thread ray state: a mailbox stamp per primitive so each is intersected once per ray.
struct RayScratch {
  std::vector<std::uint32_t> stamp;
  std::uint32_t ray_id = 0;
  struct Interval {
    double t0, t1;
    int prim;
  };
  std::vector<Interval> carves;

  void begin(std::size_t n) {
    if (stamp.size() < n) stamp.resize(n, 0);
    if (++ray_id == 0) {  // wrapped: forget every stamp
      std::fill(stamp.begin(), stamp.end(), 0);
      ray_id = 1;
    }
    carves.clear();
  }
};
// initial-exec: no __tls_get_addr call per ray from inside the shared library.
thread_local RayScratch tl_scratch __attribute__((tls_model("initial-exec")));

// Extends the free run that starts at t = 0 through the union of carved intervals.
// Returns false when no carved interval contains t = 0 (the origin is in rock).
bool coverFromOrigin(const std::vector<RayScratch::Interval>& ivs, double* cover, int* prim) {
  double end = -kInf;
  int who = -1;
  for (const auto& iv : ivs) {
    if (iv.t0 <= kJoinEps && iv.t1 >= 0.0 && iv.t1 > end) {
      end = iv.t1;
      who = iv.prim;
    }
  }
  if (who < 0) return false;
  for (bool grown = true; grown;) {
    grown = false;
    for (const auto& iv : ivs) {
      if (iv.t0 <= end + kJoinEps && iv.t1 > end) {
        end = iv.t1;
        who = iv.prim;
        grown = true;
      }
    }
  }
  *cover = end;
  *prim = who;
  return true;
}

}  // namespace

void WorldConfig::validate() const {
  check(grid_cell_m, GT, 0.0, "grid_cell_m");
  check(margin_m, GE, 0.0, "margin_m");
}

World::World(const Config& config) : config_(config) { config_.validate(); }

bool MaterialPatch::contains(const Vec3d& p) const {
  if (p.z() < z_min_m || p.z() > z_max_m) return false;
  bool inside = false;  // even-odd rule
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2d& a = polygon[i];
    const Vec2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

void World::addCarve(Primitive p, Material floor, Material walls) {
  if (finalized_) throw std::logic_error("World::addCarve after finalize()");
  p.role = Primitive::Role::kCarve;
  p.material = floor;
  p.wall_material = walls;
  p.finalize();
  carves_.push_back(static_cast<int>(prims_.size()));
  prims_.push_back(p);
}

void World::addSolid(Primitive p, Material material) {
  if (finalized_) throw std::logic_error("World::addSolid after finalize()");
  p.role = Primitive::Role::kSolid;
  p.material = material;
  p.wall_material = material;
  p.finalize();
  solids_.push_back(static_cast<int>(prims_.size()));
  prims_.push_back(p);
}

void World::addPatch(MaterialPatch patch) {
  if (finalized_) throw std::logic_error("World::addPatch after finalize()");
  if (patch.polygon.size() < 3) {
    throw std::invalid_argument("material patch '" + patch.name + "' needs >= 3 vertices");
  }
  PatchBox b{kInf, -kInf, kInf, -kInf};
  for (const Vec2d& v : patch.polygon) {
    b.min_x = std::min(b.min_x, v.x());
    b.max_x = std::max(b.max_x, v.x());
    b.min_y = std::min(b.min_y, v.y());
    b.max_y = std::max(b.max_y, v.y());
  }
  patch_boxes_.push_back(b);
  patches_.push_back(std::move(patch));
}

void World::finalize() {
  if (carves_.empty()) throw std::invalid_argument("world '" + info_.name + "' carves nothing");
  bounds_ = Aabb();
  for (int c : carves_) bounds_.extend(prims_[c].aabb);
  bounds_.min -= Vec3d::Constant(config_.margin_m);
  bounds_.max += Vec3d::Constant(config_.margin_m);
  const Vec3d extent = bounds_.max - bounds_.min;
  const Vec3d cells = (extent / config_.grid_cell_m).array().ceil().max(1.0);
  if (!(cells.prod() <= kMaxGridCells)) {  // also catches infinite extents
    throw std::invalid_argument(
        "world '" + info_.name + "': its carved volume spans " + std::to_string(extent.x()) +
        " x " + std::to_string(extent.y()) + " x " + std::to_string(extent.z()) +
        " m, more than the " + std::to_string(static_cast<long>(kMaxGridCells)) + " cells of " +
        std::to_string(config_.grid_cell_m) + " m its acceleration grid may have");
  }
  for (int i = 0; i < 3; ++i) dims_[i] = static_cast<int>(cells[i]);
  const std::size_t n_cells = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  std::vector<std::vector<std::uint32_t>> lists(n_cells);
  const double pad = 1e-6;
  for (std::size_t k = 0; k < prims_.size(); ++k) {
    const Aabb& b = prims_[k].aabb;
    Vec3i lo, hi;
    // Clamped before the cast: a solid may reach far outside the grid (NaN: the first cell).
    const auto cell = [&](double v, int i) {
      const double f = std::floor((v - bounds_.min[i]) / config_.grid_cell_m);
      return f >= dims_[i] - 1 ? dims_[i] - 1 : f >= 0.0 ? static_cast<int>(f) : 0;
    };
    for (int i = 0; i < 3; ++i) {
      lo[i] = cell(b.min[i] - pad, i);
      hi[i] = cell(b.max[i] + pad, i);
    }
    if (b.max.x() < bounds_.min.x() || b.min.x() > bounds_.max.x() || b.max.y() < bounds_.min.y() ||
        b.min.y() > bounds_.max.y() || b.max.z() < bounds_.min.z() || b.min.z() > bounds_.max.z()) {
      continue;  // entirely inside the surrounding rock
    }
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          lists[(static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x() + x].push_back(
              static_cast<std::uint32_t>(k));
        }
      }
    }
  }
  cell_begin_.assign(n_cells + 1, 0);
  cell_index_.clear();
  for (std::size_t c = 0; c < n_cells; ++c) {
    cell_begin_[c] = static_cast<std::uint32_t>(cell_index_.size());
    cell_index_.insert(cell_index_.end(), lists[c].begin(), lists[c].end());
  }
  cell_begin_[n_cells] = static_cast<std::uint32_t>(cell_index_.size());
  finalized_ = true;
}

bool World::cellOf(const Vec3d& p, Vec3i* cell) const {
  for (int i = 0; i < 3; ++i) {
    const double f = (p[i] - bounds_.min[i]) / config_.grid_cell_m;
    if (!(f >= 0.0) || f >= dims_[i]) return false;
    (*cell)[i] = static_cast<int>(f);
  }
  return true;
}

std::size_t World::cellKey(const Vec3i& c) const {
  return (static_cast<std::size_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
}

std::vector<int> World::cellPrimitives(const Vec3i& c) const {
  const std::size_t k = cellKey(c);
  return std::vector<int>(cell_index_.begin() + cell_begin_[k],
                          cell_index_.begin() + cell_begin_[k + 1]);
}

Material World::surfaceMaterial(int prim, const Vec3d& p, const Vec3d& n) const {
  Material m = Material::kRock;
  if (prim >= 0) {
    const Primitive& q = prims_[prim];
    if (q.role == Primitive::Role::kCarve) {
      m = n.z() >= 0.7 ? q.material : q.wall_material;
    } else {
      m = q.material;
    }
  }
  if (n.z() >= 0.5) {
    for (std::size_t i = patches_.size(); i-- > 0;) {
      // Outside the polygon's bounds contains() is false: no edge spans p.y, or p lies left of
      // every edge an even number of them span (tol covers the rounding of the crossing x).
      const PatchBox& b = patch_boxes_[i];
      const double tol = 1e-9 * (1.0 + std::abs(b.min_x) + std::abs(b.max_x));
      if (p.y() < b.min_y || p.y() >= b.max_y || p.x() < b.min_x - tol || p.x() > b.max_x + tol) {
        continue;
      }
      if (patches_[i].contains(p)) return patches_[i].material;
    }
  }
  return m;
}

Hit World::makeHit(int prim, bool carve_exit, double t, const Ray& ray) const {
  Hit h;
  h.distance_m = std::max(t, 0.0);
  h.point_W = ray.origin + h.distance_m * ray.dir;
  h.primitive = prim;
  if (prim < 0 || h.distance_m == 0.0) {
    h.normal_W = -ray.dir;
  } else {
    const Vec3d n = prims_[prim].outwardNormal(h.point_W);
    h.normal_W = carve_exit ? Vec3d(-n) : n;
  }
  h.material = surfaceMaterial(prim, h.point_W, h.normal_W);
  h.terrain_class = terrainClassOf(h.material);
  return h;
}

std::optional<Hit> World::raycast(const Vec3d& origin, const Vec3d& direction,
                                  double max_range_m) const {
  if (!finalized_) throw std::logic_error("World::raycast before finalize()");
  if (config_.naive_raycast) return raycastNaive(origin, direction, max_range_m);
  const double len = direction.norm();
  if (!(len > 0.0) || !origin.allFinite()) return std::nullopt;
  const Ray ray(origin, direction / len);
  Vec3i cell;
  if (!cellOf(origin, &cell)) return makeHit(-1, false, 0.0, ray);

  // Amanatides-Woo traversal of the grid.
  Vec3i step;
  Vec3d t_next, t_delta;
  for (int i = 0; i < 3; ++i) {
    const double d = ray.dir[i];
    const double cell_lo = bounds_.min[i] + cell[i] * config_.grid_cell_m;
    if (d > 0.0) {
      step[i] = 1;
      t_next[i] = (cell_lo + config_.grid_cell_m - origin[i]) / d;
      t_delta[i] = config_.grid_cell_m / d;
    } else if (d < 0.0) {
      step[i] = -1;
      t_next[i] = (cell_lo - origin[i]) / d;
      t_delta[i] = -config_.grid_cell_m / d;
    } else {
      step[i] = 0;
      t_next[i] = kInf;
      t_delta[i] = kInf;
    }
  }
  RayScratch& s = tl_scratch;
  s.begin(prims_.size());
  double best_solid = kInf;
  int solid_prim = -1;
  double t_cell_enter = 0.0;
  bool first_cell = true;
  double cover = 0.0;
  int cover_prim = -1;
  while (true) {
    if (t_cell_enter > max_range_m) return std::nullopt;
    const std::size_t k = cellKey(cell);
    bool new_carve = false;
    for (std::uint32_t j = cell_begin_[k]; j < cell_begin_[k + 1]; ++j) {
      const std::uint32_t p = cell_index_[j];
      if (s.stamp[p] == s.ray_id) continue;
      s.stamp[p] = s.ray_id;
      double t0, t1;
      if (!prims_[p].intersect(ray, &t0, &t1) || t1 < 0.0) continue;
      if (prims_[p].role == Primitive::Role::kCarve) {
        s.carves.push_back({t0, t1, static_cast<int>(p)});
        new_carve = true;
      } else if (std::max(t0, 0.0) < best_solid) {
        best_solid = std::max(t0, 0.0);
        solid_prim = static_cast<int>(p);
      }
    }
    if (new_carve || first_cell) {
      if (!coverFromOrigin(s.carves, &cover, &cover_prim)) {
        return makeHit(-1, false, 0.0, ray);  // the origin is in rock
      }
    }
    first_cell = false;
    const double t_cell_exit = std::min({t_next.x(), t_next.y(), t_next.z()});
    const double t_hit = std::min(cover, best_solid);
    if (t_hit <= t_cell_exit) {
      if (t_hit > max_range_m) return std::nullopt;
      return best_solid <= cover ? makeHit(solid_prim, false, best_solid, ray)
                                 : makeHit(cover_prim, true, cover, ray);
    }
    // Next cell.
    int axis = 0;
    if (t_next.y() < t_next[axis]) axis = 1;
    if (t_next.z() < t_next[axis]) axis = 2;
    cell[axis] += step[axis];
    if (cell[axis] < 0 || cell[axis] >= dims_[axis]) {  // left the modelled volume: rock
      if (t_hit > max_range_m) return std::nullopt;
      return best_solid <= cover ? makeHit(solid_prim, false, best_solid, ray)
                                 : makeHit(cover_prim, true, cover, ray);
    }
    t_cell_enter = t_next[axis];
    t_next[axis] += t_delta[axis];
  }
}

std::optional<Hit> World::raycastNaive(const Vec3d& origin, const Vec3d& direction,
                                       double max_range_m) const {
  if (!finalized_) throw std::logic_error("World::raycastNaive before finalize()");
  const double len = direction.norm();
  if (!(len > 0.0) || !origin.allFinite()) return std::nullopt;
  const Ray ray(origin, direction / len);
  std::vector<RayScratch::Interval> carves;
  double best_solid = kInf;
  int solid_prim = -1;
  for (std::size_t p = 0; p < prims_.size(); ++p) {
    double t0, t1;
    if (!prims_[p].intersect(ray, &t0, &t1) || t1 < 0.0) continue;
    if (prims_[p].role == Primitive::Role::kCarve) {
      carves.push_back({t0, t1, static_cast<int>(p)});
    } else if (std::max(t0, 0.0) < best_solid) {
      best_solid = std::max(t0, 0.0);
      solid_prim = static_cast<int>(p);
    }
  }
  double cover = 0.0;
  int cover_prim = -1;
  if (!coverFromOrigin(carves, &cover, &cover_prim)) return makeHit(-1, false, 0.0, ray);
  const double t_hit = std::min(cover, best_solid);
  if (t_hit > max_range_m) return std::nullopt;
  return best_solid <= cover ? makeHit(solid_prim, false, best_solid, ray)
                             : makeHit(cover_prim, true, cover, ray);
}

bool World::isOccupied(const Vec3d& p) const {
  Vec3i cell;
  if (!finalized_ || !cellOf(p, &cell)) return true;
  bool carved = false;
  for (int k : cellPrimitives(cell)) {
    const Primitive& q = prims_[k];
    if (!q.contains(p)) continue;
    if (q.role == Primitive::Role::kSolid) return true;
    carved = true;
  }
  return !carved;
}

double World::signedDistance(const Vec3d& p) const {
  double d_carve = kInf;  // min over carved volumes: negative inside the carved union
  for (int c : carves_) d_carve = std::min(d_carve, prims_[c].signedDistance(p));
  double phi = -d_carve;
  for (int s : solids_) {
    const Primitive& q = prims_[s];
    if (q.aabb.distance(p) >= phi) continue;  // cannot be nearer than the current bound
    phi = std::min(phi, q.signedDistance(p));
  }
  return phi;
}

bool World::ballFree(const Vec3d& c, double r) const {
  if (!c.allFinite() || !(r >= 0.0)) return false;
  if (signedDistance(c) >= r) return true;
  for (int s : solids_) {
    const Primitive& q = prims_[s];
    if (q.aabb.distance(c) < r && q.signedDistance(c) < r) return false;
  }
  // Inside a carved volume: only the primitives of p's grid cell can contain it (outside the
  // grid, which holds every carved volume and a margin, is rock).
  const auto carved = [&](const Vec3d& p) {
    Vec3i cell;
    if (!cellOf(p, &cell)) return false;
    const std::size_t k = cellKey(cell);
    for (std::uint32_t j = cell_begin_[k]; j < cell_begin_[k + 1]; ++j) {
      const Primitive& q = prims_[cell_index_[j]];
      if (q.role == Primitive::Role::kCarve && q.contains(p)) return true;
    }
    return false;
  };
  if (!carved(c)) return false;
  // A Fibonacci lattice on a sphere 3 % larger: its points lie within about 0.13 rad of any
  // direction, and a 3 % larger ball reaches 0.24 rad round the point where a surface touches
  // the true one, so a ball that touches rock is always refused (a few mm conservative).
  constexpr int kPoints = 256;
  const double R = 1.03 * r;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < kPoints; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / kPoints;
    const double rho = std::sqrt(1.0 - z * z), a = golden * i;
    if (!carved(c + R * Vec3d(rho * std::cos(a), rho * std::sin(a), z))) return false;
  }
  return true;
}

double World::clearance(const Vec3d& p, double up_to) const {
  const double d = signedDistance(p);
  if (!(d < up_to) || !ballFree(p, 0.0)) return d;
  double lo = std::max(d, 0.0), hi = up_to;
  if (ballFree(p, hi)) return hi;
  while (hi - lo > 2e-3) {
    const double mid = 0.5 * (lo + hi);
    (ballFree(p, mid) ? lo : hi) = mid;
  }
  return lo;
}

struct World::Event {
  double t;
  int prim;
  bool carve;
  bool start;
};

std::vector<GroundLevel> World::groundLevels(double x, double y) const {
  std::vector<GroundLevel> levels;
  Vec3i cell;
  const Vec3d bottom(x, y, bounds_.min.z());
  if (!finalized_ || !cellOf(bottom + Vec3d(0, 0, 1e-9), &cell)) return levels;
  const Ray ray(bottom, Vec3d::UnitZ());
  std::vector<Event> events;
  std::vector<int> seen;
  for (cell.z() = 0; cell.z() < dims_.z(); ++cell.z()) {
    for (int k : cellPrimitives(cell)) {
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) continue;
      seen.push_back(k);
      double t0, t1;
      if (!prims_[k].intersect(ray, &t0, &t1) || t1 - t0 < 1e-9) continue;
      const bool carve = prims_[k].role == Primitive::Role::kCarve;
      events.push_back({t0, k, carve, true});
      events.push_back({t1, k, carve, false});
    }
  }
  // At equal heights: carved volumes open first and close last, solids open before they close,
  // so abutting volumes stay joined.
  auto priority = [](const Event& e) { return e.carve ? (e.start ? 0 : 3) : (e.start ? 1 : 2); };
  std::sort(events.begin(), events.end(), [&](const Event& a, const Event& b) {
    if (a.t != b.t) return a.t < b.t;
    if (priority(a) != priority(b)) return priority(a) < priority(b);
    return a.prim < b.prim;
  });
  int carve_depth = 0, solid_depth = 0;
  bool free = false;
  for (const Event& e : events) {
    int& depth = e.carve ? carve_depth : solid_depth;
    depth += e.start ? 1 : -1;
    const bool now_free = carve_depth > 0 && solid_depth == 0;
    const double z = bottom.z() + e.t;
    if (now_free && !free) {
      if (!levels.empty() && z - (levels.back().z_m + levels.back().clearance_m) < 1e-6) {
        free = true;  // a sliver of matter between two volumes: one level
        continue;
      }
      GroundLevel g;
      g.z_m = z;
      const Vec3d p(x, y, g.z_m);
      Vec3d n = prims_[e.prim].outwardNormal(p);
      if (std::abs(n.z()) < 1e-9) {
        // The ray runs in a side face's plane (a cell centre on a seam), which ties with the face
        // it crossed: ask again a hair inside the primitive horizontally.
        Vec2d in = prims_[e.prim].center.head<2>() - p.head<2>();
        if (in.norm() > 1e-12) in.normalize();
        n = prims_[e.prim].outwardNormal(p + Vec3d(1e-7 * in.x(), 1e-7 * in.y(), 0.0));
      }
      g.normal_W = e.carve ? Vec3d(-n) : n;
      g.material = surfaceMaterial(e.prim, p, g.normal_W);
      g.terrain_class = terrainClassOf(g.material);
      levels.push_back(g);
    } else if (!now_free && free) {
      levels.back().clearance_m = z - levels.back().z_m;
    }
    free = now_free;
  }
  levels.erase(std::remove_if(levels.begin(), levels.end(),
                              [](const GroundLevel& g) { return g.clearance_m < 1e-6; }),
               levels.end());
  return levels;
}

}  // namespace me
