#include "marsupial_explorer/sim/ray_fan.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace me {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// World::raycast joins carved volumes closer than this along a ray (same constant).
constexpr double kJoinEps = 1e-7;
// Primitives up to this far beyond the range are kept (a carve starting within kJoinEps after
// the range still decides whether the free run ends inside it).
constexpr double kRangePad = 1e-3;
// A primitive is culled only when it lies this far outside a plane [m].
constexpr double kCullTolerance = 1e-6;
// Rays meeting more carved volumes than this go to World::raycast().
constexpr int kMaxCarves = 64;

struct Interval {
  double t0, t1;
  int prim;
};

// World's coverFromOrigin() on an array: the end of the free run from t = 0 through the union
// of the carved intervals (order-independent: the least fixed point) and the primitive that
// ends it. False when no interval contains t = 0.
bool coverFromOrigin(const Interval* ivs, int n, double* cover, int* prim) {
  double end = -kInf;
  int who = -1;
  for (int i = 0; i < n; ++i) {
    const Interval& iv = ivs[i];
    if (iv.t0 <= kJoinEps && iv.t1 >= 0.0 && iv.t1 > end) {
      end = iv.t1;
      who = iv.prim;
    }
  }
  if (who < 0) return false;
  for (bool grown = true; grown;) {
    grown = false;
    for (int i = 0; i < n; ++i) {
      const Interval& iv = ivs[i];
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

// Primitive.cpp's slab test with -h - o and h - o precomputed (the same products).
inline bool slab(const Vec3d& o, const Vec3d& lo, const Vec3d& hi, const Vec3d& inv_d,
                 const Vec3d& h, double* t0, double* t1) {
  for (int i = 0; i < 3; ++i) {
    double a = lo[i] * inv_d[i];
    double b = hi[i] * inv_d[i];
    if (std::isnan(a) || std::isnan(b)) {
      if (std::abs(o[i]) > h[i]) return false;
      continue;
    }
    if (a > b) std::swap(a, b);
    *t0 = std::max(*t0, a);
    *t1 = std::min(*t1, b);
  }
  return *t0 <= *t1;
}

}  // namespace

RayFan::RayFan(const World& world, const Vec3d& origin_W, double max_range_m)
    : world_(&world), origin_(origin_W), max_range_(max_range_m) {
  Vec3i cell;
  // The naive baseline stays naive: every ray then goes to World::raycast().
  usable_ = world.finalized_ && !world.config().naive_raycast && origin_W.allFinite() &&
            world.cellOf(origin_W, &cell);
  if (!usable_) return;
  const Aabb& bounds = world.bounds();
  const auto& prims = world.primitives();
  prims_.reserve(prims.size());
  for (std::size_t k = 0; k < prims.size(); ++k) {
    const Primitive& p = prims[k];
    const Aabb& b = p.aabb;
    // The grid leaves out primitives entirely in the surrounding rock; so does the fan.
    if (b.max.x() < bounds.min.x() || b.min.x() > bounds.max.x() || b.max.y() < bounds.min.y() ||
        b.min.y() > bounds.max.y() || b.max.z() < bounds.min.z() || b.min.z() > bounds.max.z()) {
      continue;
    }
    if (b.distance(origin_W) > max_range_m + kRangePad) continue;
    Prepared q;
    q.carve = p.role == Primitive::Role::kCarve;
    q.index = static_cast<int>(k);
    q.prim = &p;
    q.center_rel = p.center - origin_W;
    switch (p.kind) {
      case Primitive::Kind::kBox:
      case Primitive::Kind::kWedge: {
        const bool wedge = p.kind == Primitive::Kind::kWedge;
        if (p.axis_aligned) {
          q.kind = wedge ? Kind::kWedgeAligned : Kind::kBoxAligned;
          q.o = origin_W - p.center;
        } else {
          q.kind = wedge ? Kind::kWedge : Kind::kBox;
          q.o = p.R_W_P.transpose() * (origin_W - p.center);
        }
        for (int i = 0; i < 3; ++i) {
          q.slab_lo[i] = -p.half_m[i] - q.o[i];
          q.slab_hi[i] = p.half_m[i] - q.o[i];
        }
        if (wedge) q.num = p.plane_offset_m - p.plane_normal_P.dot(q.o);
        break;
      }
      case Primitive::Kind::kSphere: {
        q.kind = Kind::kSphere;
        q.o = origin_W - p.center;
        q.c = q.o.squaredNorm() - p.radius_m * p.radius_m;
        break;
      }
      case Primitive::Kind::kCylinder: {
        q.kind = Kind::kCylinder;
        q.o = Vec3d(origin_W.x() - p.center.x(), origin_W.y() - p.center.y(),
                    origin_W.z() - p.center.z());
        q.c = q.o.x() * q.o.x() + q.o.y() * q.o.y() - p.radius_m * p.radius_m;
        break;
      }
    }
    prims_.push_back(q);
  }
}

std::vector<std::uint32_t> RayFan::all() const {
  std::vector<std::uint32_t> v(prims_.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint32_t>(i);
  return v;
}

double RayFan::support(const Prepared& q, const Vec3d& n) const {
  const Primitive& p = *q.prim;
  double extent = 0.0;
  switch (q.kind) {
    case Kind::kBoxAligned:
    case Kind::kWedgeAligned:
    case Kind::kBox:
    case Kind::kWedge:  // the wedge lies inside its box
      extent = std::abs(n.dot(p.R_W_P.col(0))) * p.half_m.x() +
               std::abs(n.dot(p.R_W_P.col(1))) * p.half_m.y() +
               std::abs(n.dot(p.R_W_P.col(2))) * p.half_m.z();
      break;
    case Kind::kSphere:
      extent = p.radius_m * n.norm();
      break;
    case Kind::kCylinder:
      extent = p.radius_m * std::hypot(n.x(), n.y()) + p.half_m.z() * std::abs(n.z());
      break;
  }
  return n.dot(q.center_rel) + extent;
}

void RayFan::cull(const Plane* planes, int num_planes, const std::vector<std::uint32_t>* from,
                  std::vector<std::uint32_t>* out) const {
  out->clear();
  const std::size_t n = from ? from->size() : prims_.size();
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t i = from ? (*from)[j] : static_cast<std::uint32_t>(j);
    bool keep = true;
    for (int k = 0; k < num_planes && keep; ++k) {
      keep = support(prims_[i], planes[k].n_W) >= -kCullTolerance * planes[k].n_W.norm();
    }
    if (keep) out->push_back(i);
  }
}

// The same operations as Primitive::intersect() with the origin-only terms precomputed.
__attribute__((always_inline)) inline bool RayFan::intersect(const Prepared& q, const Ray& r,
                                                             double* t0, double* t1) const {
  *t0 = -kInf;
  *t1 = kInf;
  const Primitive& p = *q.prim;
  switch (q.kind) {
    case Kind::kBoxAligned:
      return slab(q.o, q.slab_lo, q.slab_hi, r.inv_dir, p.half_m, t0, t1);
    case Kind::kBox: {
      const Vec3d d = p.R_W_P.transpose() * r.dir;
      const Vec3d inv_d = d.cwiseInverse();
      return slab(q.o, q.slab_lo, q.slab_hi, inv_d, p.half_m, t0, t1);
    }
    case Kind::kWedgeAligned:
    case Kind::kWedge: {
      Vec3d d, inv_d;
      if (q.kind == Kind::kWedgeAligned) {
        d = r.dir;
        inv_d = r.inv_dir;
      } else {
        d = p.R_W_P.transpose() * r.dir;
        inv_d = d.cwiseInverse();
      }
      if (!slab(q.o, q.slab_lo, q.slab_hi, inv_d, p.half_m, t0, t1)) return false;
      const double denom = p.plane_normal_P.dot(d);
      const double num = q.num;
      if (std::abs(denom) < 1e-15) return num >= 0.0;
      const double t = num / denom;
      if (denom > 0.0) {
        *t1 = std::min(*t1, t);
      } else {
        *t0 = std::max(*t0, t);
      }
      return *t0 <= *t1;
    }
    case Kind::kSphere: {
      const double b = q.o.dot(r.dir);
      const double disc = b * b - q.c;
      if (disc < 0.0) return false;
      const double s = std::sqrt(disc);
      *t0 = -b - s;
      *t1 = -b + s;
      return true;
    }
    case Kind::kCylinder: {
      const double ox = q.o.x(), oy = q.o.y();
      const double dx = r.dir.x(), dy = r.dir.y();
      const double a = dx * dx + dy * dy;
      const double c = q.c;
      if (a < 1e-18) {
        if (c > 0.0) return false;
      } else {
        const double b = ox * dx + oy * dy;
        const double disc = b * b - a * c;
        if (disc < 0.0) return false;
        const double s = std::sqrt(disc);
        *t0 = (-b - s) / a;
        *t1 = (-b + s) / a;
      }
      const double oz = q.o.z();
      const double hz = p.half_m.z();
      if (std::abs(r.dir.z()) < 1e-15) {
        return std::abs(oz) <= hz && *t0 <= *t1;
      }
      double za = (-hz - oz) * r.inv_dir.z(), zb = (hz - oz) * r.inv_dir.z();
      if (za > zb) std::swap(za, zb);
      *t0 = std::max(*t0, za);
      *t1 = std::min(*t1, zb);
      return *t0 <= *t1;
    }
  }
  return false;
}

std::optional<Hit> RayFan::cast(const Vec3d& direction,
                                const std::vector<std::uint32_t>& candidates,
                                bool* deferred) const {
  if (deferred) *deferred = false;
  auto defer = [&]() {
    if (deferred) *deferred = true;
    return world_->raycast(origin_, direction, max_range_);
  };
  if (!usable_) return defer();
  const double len = direction.norm();
  if (!(len > 0.0)) return std::nullopt;
  const Ray ray(origin_, direction / len);
  std::array<Interval, kMaxCarves> carves;
  int n_carves = 0;
  double best_solid = kInf;
  int solid_prim = -1;
  bool solid_tie = false;
  for (const std::uint32_t i : candidates) {
    const Prepared& q = prims_[i];
    double t0, t1;
    if (!intersect(q, ray, &t0, &t1) || t1 < 0.0) continue;
    if (q.carve) {
      if (n_carves == kMaxCarves) return defer();
      carves[n_carves++] = {t0, t1, q.index};
    } else {
      const double t = std::max(t0, 0.0);
      if (t < best_solid) {
        best_solid = t;
        solid_prim = q.index;
        solid_tie = false;
      } else if (t == best_solid) {
        solid_tie = true;
      }
    }
  }
  double cover = 0.0;
  int cover_prim = -1;
  if (!coverFromOrigin(carves.data(), n_carves, &cover, &cover_prim)) {
    return world_->makeHit(-1, false, 0.0, ray);  // the origin is in rock
  }
  const double t_hit = std::min(cover, best_solid);
  if (t_hit > max_range_) return std::nullopt;
  if (best_solid <= cover) {
    // Two solids entered at the same distance: the grid keeps the one it meets first.
    if (solid_tie) return defer();
    return world_->makeHit(solid_prim, false, best_solid, ray);
  }
  // Two carved volumes ending the free run at the same distance: likewise.
  int ending = 0;
  for (int i = 0; i < n_carves; ++i) ending += carves[i].t1 == cover ? 1 : 0;
  if (ending > 1) return defer();
  return world_->makeHit(cover_prim, true, cover, ray);
}

}  // namespace me
