#include "marsupial_explorer/sim/primitive.h"

#include <algorithm>
#include <cmath>

namespace me {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab test of a ray (in the box frame) against [-h, h]; narrows [t0, t1].
inline bool slab(const Vec3d& o, const Vec3d& inv_d, const Vec3d& h, double* t0, double* t1) {
  for (int i = 0; i < 3; ++i) {
    double a = (-h[i] - o[i]) * inv_d[i];
    double b = (h[i] - o[i]) * inv_d[i];
    if (std::isnan(a) || std::isnan(b)) {  // zero direction component and o on a slab plane
      if (std::abs(o[i]) > h[i]) return false;
      continue;
    }
    if (a > b) std::swap(a, b);
    *t0 = std::max(*t0, a);
    *t1 = std::min(*t1, b);
  }
  return *t0 <= *t1;
}

// Per-face signed distances of a box-frame point: the largest is the active face.
inline int activeAxis(const Vec3d& p, const Vec3d& h, double* value) {
  const Vec3d q = p.cwiseAbs() - h;
  int axis = 0;
  if (q.y() > q[axis]) axis = 1;
  if (q.z() > q[axis]) axis = 2;
  *value = q[axis];
  return axis;
}

double boxSdf(const Vec3d& p, const Vec3d& h) {
  const Vec3d q = p.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace

bool Aabb::intersect(const Ray& r, double* t0, double* t1) const {
  double a = -kInf, b = kInf;
  for (int i = 0; i < 3; ++i) {
    double lo = (min[i] - r.origin[i]) * r.inv_dir[i];
    double hi = (max[i] - r.origin[i]) * r.inv_dir[i];
    if (std::isnan(lo) || std::isnan(hi)) {
      if (r.origin[i] < min[i] || r.origin[i] > max[i]) return false;
      continue;
    }
    if (lo > hi) std::swap(lo, hi);
    a = std::max(a, lo);
    b = std::min(b, hi);
  }
  *t0 = a;
  *t1 = b;
  return a <= b;
}

Primitive Primitive::box(const Vec3d& center, const Vec3d& half_m, double yaw_rad,
                         double pitch_rad) {
  Primitive p;
  p.kind = Kind::kBox;
  p.center = center;
  p.half_m = half_m;
  p.R_W_P =
      (Eigen::AngleAxisd(yaw_rad, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3d::UnitY()))
          .toRotationMatrix();
  p.finalize();
  return p;
}

Primitive Primitive::sphere(const Vec3d& center, double radius_m) {
  Primitive p;
  p.kind = Kind::kSphere;
  p.center = center;
  p.radius_m = radius_m;
  p.finalize();
  return p;
}

Primitive Primitive::cylinder(const Vec3d& center, double radius_m, double half_height_m) {
  Primitive p;
  p.kind = Kind::kCylinder;
  p.center = center;
  p.radius_m = radius_m;
  p.half_m = Vec3d(radius_m, radius_m, half_height_m);
  p.finalize();
  return p;
}

Primitive Primitive::ramp(const Vec3d& foot, double yaw_rad, double slope_rad, double length_m,
                          double width_m, double base_m) {
  const double rise = length_m * std::tan(slope_rad);
  Primitive p;
  p.kind = Kind::kWedge;
  p.R_W_P = Eigen::AngleAxisd(yaw_rad, Vec3d::UnitZ()).toRotationMatrix();
  p.half_m = Vec3d(0.5 * length_m, 0.5 * width_m, 0.5 * (rise + base_m));
  // Local origin at the box centre; the foot edge is at x = -hx, z = -hz + base.
  p.center = foot + p.R_W_P * Vec3d(0.5 * length_m, 0.0, 0.5 * (rise - base_m));
  // Solid below the plane through (-hx, ·, -hz + base) with slope rise / length.
  const Vec3d n(-std::sin(slope_rad), 0.0, std::cos(slope_rad));
  const Vec3d on_plane(-p.half_m.x(), 0.0, -p.half_m.z() + base_m);
  p.plane_normal_P = n;
  p.plane_offset_m = n.dot(on_plane);
  p.finalize();
  return p;
}

void Primitive::finalize() {
  axis_aligned = R_W_P.isIdentity(1e-12);
  exact_identity = R_W_P == Mat3d::Identity();
  if (kind == Kind::kSphere) {
    aabb.min = center - Vec3d::Constant(radius_m);
    aabb.max = center + Vec3d::Constant(radius_m);
    return;
  }
  if (kind == Kind::kCylinder) {
    const Vec3d e(radius_m, radius_m, half_m.z());
    aabb.min = center - e;
    aabb.max = center + e;
    return;
  }
  const Vec3d e = R_W_P.cwiseAbs() * half_m;
  aabb.min = center - e;
  aabb.max = center + e;
}

bool Primitive::intersect(const Ray& r, double* t0, double* t1) const {
  *t0 = -kInf;
  *t1 = kInf;
  switch (kind) {
    case Kind::kBox:
    case Kind::kWedge: {
      Vec3d o, d, inv_d;
      if (axis_aligned) {
        o = r.origin - center;
        d = r.dir;
        inv_d = r.inv_dir;
      } else {
        o = R_W_P.transpose() * (r.origin - center);
        d = R_W_P.transpose() * r.dir;
        inv_d = d.cwiseInverse();
      }
      if (!slab(o, inv_d, half_m, t0, t1)) return false;
      if (kind == Kind::kBox) return true;
      const double denom = plane_normal_P.dot(d);
      const double num = plane_offset_m - plane_normal_P.dot(o);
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
      const Vec3d oc = r.origin - center;
      const double b = oc.dot(r.dir);
      const double c = oc.squaredNorm() - radius_m * radius_m;
      const double disc = b * b - c;
      if (disc < 0.0) return false;
      const double s = std::sqrt(disc);
      *t0 = -b - s;
      *t1 = -b + s;
      return true;
    }
    case Kind::kCylinder: {
      const double ox = r.origin.x() - center.x(), oy = r.origin.y() - center.y();
      const double dx = r.dir.x(), dy = r.dir.y();
      const double a = dx * dx + dy * dy;
      const double c = ox * ox + oy * oy - radius_m * radius_m;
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
      const double oz = r.origin.z() - center.z();
      const double hz = half_m.z();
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

double Primitive::signedDistance(const Vec3d& p_W) const {
  switch (kind) {
    case Kind::kBox:
      return boxSdf(R_W_P.transpose() * (p_W - center), half_m);
    case Kind::kWedge: {
      const Vec3d p = R_W_P.transpose() * (p_W - center);
      return std::max(boxSdf(p, half_m), plane_normal_P.dot(p) - plane_offset_m);
    }
    case Kind::kSphere:
      return (p_W - center).norm() - radius_m;
    case Kind::kCylinder: {
      const Vec3d q = p_W - center;
      const double dr = std::hypot(q.x(), q.y()) - radius_m;
      const double dz = std::abs(q.z()) - half_m.z();
      return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
    }
  }
  return kInf;
}

Vec3d Primitive::outwardNormal(const Vec3d& p_W) const {
  switch (kind) {
    case Kind::kBox:
    case Kind::kWedge: {
      if (kind == Kind::kBox && exact_identity) {
        // The same normal as below: multiplying by an exact identity changes at most the sign
        // of a zero coordinate, which neither |p| nor p >= 0 sees, and R·n's zeros come out +0.
        // activeAxis() spelled out on scalars (no indexed stores on this hot path).
        const double px = p_W.x() - center.x(), py = p_W.y() - center.y(),
                     pz = p_W.z() - center.z();
        const double qx = std::abs(px) - half_m.x(), qy = std::abs(py) - half_m.y(),
                     qz = std::abs(pz) - half_m.z();
        int axis = 0;
        double q_axis = qx, p_axis = px;
        if (qy > q_axis) {
          axis = 1;
          q_axis = qy;
          p_axis = py;
        }
        if (qz > q_axis) {
          axis = 2;
          p_axis = pz;
        }
        const double sign = p_axis >= 0.0 ? 1.0 : -1.0;
        return Vec3d(axis == 0 ? sign : 0.0, axis == 1 ? sign : 0.0, axis == 2 ? sign : 0.0);
      }
      const Vec3d p = R_W_P.transpose() * (p_W - center);
      double face_value = 0.0;
      const int axis = activeAxis(p, half_m, &face_value);
      if (kind == Kind::kWedge && plane_normal_P.dot(p) - plane_offset_m >= face_value) {
        return R_W_P * plane_normal_P;
      }
      Vec3d n = Vec3d::Zero();
      n[axis] = p[axis] >= 0.0 ? 1.0 : -1.0;
      return R_W_P * n;
    }
    case Kind::kSphere: {
      const Vec3d q = p_W - center;
      const double n = q.norm();
      return n > 0.0 ? Vec3d(q / n) : Vec3d(Vec3d::UnitZ());
    }
    case Kind::kCylinder: {
      const Vec3d q = p_W - center;
      const double rho = std::hypot(q.x(), q.y());
      const double dr = rho - radius_m;
      const double dz = std::abs(q.z()) - half_m.z();
      if (dz >= dr || rho < 1e-12) return Vec3d(0.0, 0.0, q.z() >= 0.0 ? 1.0 : -1.0);
      return Vec3d(q.x() / rho, q.y() / rho, 0.0);
    }
  }
  return Vec3d::UnitZ();
}

}  // namespace me
