// Analytic solids the synthetic worlds are built from (oriented boxes, wedges, spheres, vertical
// cylinders): ray intervals, signed distance and surface normals in closed form. Pure, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/sim/material.h"

namespace me {

/// A ray o + t·d with unit d and the reciprocal direction precomputed for slab tests.
struct Ray {
  Vec3d origin;
  Vec3d dir;      //!< unit length
  Vec3d inv_dir;  //!< 1 / dir per component (±inf for a zero component)
  Ray(const Vec3d& o, const Vec3d& d) : origin(o), dir(d), inv_dir(d.cwiseInverse()) {}
};

/// An axis-aligned bounding box.
struct Aabb {
  Vec3d min = Vec3d::Constant(std::numeric_limits<double>::infinity());
  Vec3d max = Vec3d::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Aabb& o) {
    min = min.cwiseMin(o.min);
    max = max.cwiseMax(o.max);
  }
  bool valid() const { return (min.array() <= max.array()).all(); }
  /// Distance from p to the box (0 inside).
  double distance(const Vec3d& p) const { return (min - p).cwiseMax(p - max).cwiseMax(0.0).norm(); }
  /// The parameter interval [t0, t1] in which the ray is inside; false if it misses.
  bool intersect(const Ray& r, double* t0, double* t1) const;
};

/// One convex solid. In a world a primitive either *carves* free space out of the rock (tunnels,
/// chambers, pits, shafts) or *adds* solid matter into free space (stairs, ramps, rubble).
struct Primitive {
  enum class Kind : std::uint8_t {
    kBox,       //!< oriented box: centre, rotation, half extents
    kWedge,     //!< oriented box cut by the local half-space n·p <= offset (a ramp)
    kSphere,    //!< centre, radius
    kCylinder,  //!< vertical (world z) cylinder: centre, radius, half height half_m.z()
  };
  enum class Role : std::uint8_t { kCarve, kSolid };

  Kind kind = Kind::kBox;
  Role role = Role::kSolid;
  Vec3d center = Vec3d::Zero();
  Mat3d R_W_P = Mat3d::Identity();  //!< box/wedge orientation (columns: local axes in world)
  Vec3d half_m = Vec3d::Constant(0.5);
  double radius_m = 0.5;
  Vec3d plane_normal_P = Vec3d::UnitZ();  //!< wedge cut plane, unit, local frame
  double plane_offset_m = 0.0;
  bool axis_aligned = true;  //!< R_W_P is the identity (fast path)
  //! R_W_P is exactly the identity: rotating by it changes no value (outwardNormal fast path).
  bool exact_identity = true;
  //! Material of a solid, or of a carved volume's floor (surfaces facing up into it).
  Material material = Material::kRock;
  Material wall_material = Material::kRock;  //!< carved volume: walls and ceiling
  Aabb aabb;                                 //!< world bounds, set by finalize()

  static Primitive box(const Vec3d& center, const Vec3d& half_m, double yaw_rad = 0.0,
                       double pitch_rad = 0.0);
  static Primitive sphere(const Vec3d& center, double radius_m);
  static Primitive cylinder(const Vec3d& center, double radius_m, double half_height_m);
  /// A ramp: footprint starting at `foot` (floor level, centre of the low edge) running
  /// `length_m` horizontally along yaw, rising at slope_rad, `width_m` wide, `base_m` below foot.
  static Primitive ramp(const Vec3d& foot, double yaw_rad, double slope_rad, double length_m,
                        double width_m, double base_m);

  /// Computes the bounding box and the fast-path flag. Call after changing the geometry.
  void finalize();
  /// The interval [t0, t1] (t0 <= t1) in which the ray is inside; false if it misses.
  bool intersect(const Ray& r, double* t0, double* t1) const;
  /// Signed distance [m]: negative inside. Exact for boxes, spheres and cylinders; for wedges
  /// exact on the surface and inside, a lower bound of the distance outside.
  double signedDistance(const Vec3d& p_W) const;
  bool contains(const Vec3d& p_W) const { return signedDistance(p_W) < 0.0; }
  /// Outward unit normal at (or near) a surface point.
  Vec3d outwardNormal(const Vec3d& p_W) const;
};

}  // namespace me
