// Helpers for rigid transforms named T_A_B (p_A = T_A_B * p_B). Pure functions, thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

namespace me {

/// T from a translation and a (not necessarily normalised) quaternion; throws on a zero quaternion.
Transform makeTransform(const Vec3d& translation, const Quatd& rotation);

/// T for a planar pose: position (x, y, z) and heading yaw [rad] about +z.
Transform makeTransformXyzYaw(double x, double y, double z, double yaw);

/// Heading [rad] in (-pi, pi] of the x axis of T's rotation, projected onto the xy plane.
double yawOf(const Transform& T);

/// Wraps an angle [rad] into (-pi, pi].
double wrapAngle(double angle_rad);

/// True when translation and rotation are finite and the rotation is orthonormal (det +1).
bool isValidTransform(const Transform& T, double tolerance = 1e-6);

/// Interpolates between two transforms: linear in translation, slerp in rotation; t in [0, 1].
Transform interpolate(const Transform& T_a, const Transform& T_b, double t);

/// Rotation angle [rad] of T_a^-1 * T_b, for comparing poses.
double rotationDistance(const Transform& T_a, const Transform& T_b);

}  // namespace me
