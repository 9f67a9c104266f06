// Ray casting for many rays that share one origin (a camera's pixels): the per-primitive work that
// depends only on the origin is done once, and groups of neighbouring rays test only the
// primitives that meet their pyramid. Gives exactly World::raycast()'s answer (same floating-point
// operations; a ray whose hit two primitives reach at the same distance is handed to
// World::raycast() so that the grid's choice of primitive is kept). Immutable after construction;
// const methods are thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/sim/world.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace me {

class RayFan {
 public:
  /// Prepares casts from origin_W up to max_range_m. Primitives farther than the range are
  /// dropped here already.
  RayFan(const World& world, const Vec3d& origin_W, double max_range_m);

  /// A plane through the origin; the rays of interest lie on the side n·(x - origin) >= 0.
  struct Plane {
    Vec3d n_W;
  };
  /// The primitives (indices into this fan) that may meet a ray inside all `planes` within the
  /// range, taken from `from` (nullptr: all of the fan's primitives). Conservative: a primitive
  /// is dropped only when it lies strictly outside one plane.
  void cull(const Plane* planes, int num_planes, const std::vector<std::uint32_t>* from,
            std::vector<std::uint32_t>* out) const;
  /// All of the fan's primitives (the culling root).
  std::vector<std::uint32_t> all() const;

  /// World::raycast(origin, direction_W, max_range) for a ray whose every relevant primitive is
  /// in `candidates` (as returned by cull() for planes that contain the ray). `deferred` (may be
  /// null) tells whether the ray went to World::raycast() because of a tie.
  std::optional<Hit> cast(const Vec3d& direction_W, const std::vector<std::uint32_t>& candidates,
                          bool* deferred = nullptr) const;

  /// False when the origin is outside the world's modelled volume or the world asks for the naive
  /// ray caster (cast() then defers every ray to World::raycast()).
  bool usable() const { return usable_; }
  std::size_t size() const { return prims_.size(); }

 private:
  enum class Kind : std::uint8_t { kBoxAligned, kBox, kWedgeAligned, kWedge, kSphere, kCylinder };
  // One primitive with everything that depends only on the origin precomputed.
  struct Prepared {
    Kind kind;
    bool carve;
    int index;  // into World::primitives()
    const Primitive* prim;
    Vec3d o;                 // box / wedge: origin in the box frame; sphere: origin - centre;
                             // cylinder: origin - centre
    Vec3d slab_lo, slab_hi;  // box / wedge: -h - o, h - o
    double num = 0.0;        // wedge: plane offset - n·o
    double c = 0.0;          // sphere / cylinder: the quadratic's constant term
    Vec3d center_rel;        // centre - origin (culling)
  };
  bool intersect(const Prepared& q, const Ray& ray, double* t0, double* t1) const;
  double support(const Prepared& q, const Vec3d& n) const;

  const World* world_;
  Vec3d origin_;
  double max_range_;
  bool usable_ = false;
  std::vector<Prepared> prims_;
};

}  // namespace me
