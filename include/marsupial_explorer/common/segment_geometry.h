// The projection of a point onto a line segment, for any fixed-size Eigen vector (2D or 3D).
// Thread-safe (pure functions).
#pragma once

#include <algorithm>

namespace me {

/// The parameter t in [0, 1] of the point a + t·(b − a) nearest to q (0 for a degenerate segment).
template <typename Point>
double segmentParameter(const Point& q, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double len2 = ab.squaredNorm();
  return len2 > 0 ? std::clamp(static_cast<double>((q - a).dot(ab)) / len2, 0.0, 1.0) : 0.0;
}

/// The point of segment a-b nearest to q.
template <typename Point>
Point closestOnSegment(const Point& q, const Point& a, const Point& b) {
  return Point(a + segmentParameter(q, a, b) * (b - a));
}

}  // namespace me
