// Progress along a polyline and the pure-pursuit carrot on it, in 2D (the Husky) or 3D (the
// drone): the simulated robots of the closed-loop mission follow their planner's whole path, so a
// bend is flown or driven as planned instead of cut towards a way point further along.
#pragma once

#include "marsupial_explorer/common/segment_geometry.h"

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace me {

template <int Dim>
class PathTracker {
 public:
  using Point = Eigen::Matrix<double, Dim, 1>;

  void setPath(std::vector<Point> path) {
    path_ = std::move(path);
    segment_ = 0;
  }
  void clear() { setPath({}); }
  bool empty() const { return path_.empty(); }
  const std::vector<Point>& path() const { return path_; }
  std::size_t segment() const { return segment_; }
  bool onLastSegment() const { return segment_ + 1 >= path_.size(); }

  /// Skips the segments whose end is behind `at` (projection past the end) or within
  /// `lookahead` of it.
  void advance(const Point& at, double lookahead) {
    while (segment_ + 1 < path_.size()) {
      const Point a = path_[segment_], b = path_[segment_ + 1];
      const Point ab = b - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? (at - a).dot(ab) / len2 : 1.0;
      if (t >= 1.0 || (b - at).norm() < lookahead) {
        ++segment_;
      } else {
        break;
      }
    }
  }

  /// The carrot: `lookahead` along the path ahead of `at`'s projection on the current segment
  /// (the path's end when that is nearer). Requires a non-empty path.
  Point carrot(const Point& at, double lookahead) const {
    if (path_.size() == 1 || segment_ + 1 >= path_.size()) return path_.back();
    double remaining = lookahead;
    std::size_t k = segment_;
    Point p = closestOnSegment(at, path_[segment_], path_[segment_ + 1]);
    while (k + 1 < path_.size()) {
      const Point next = path_[k + 1];
      const double d = (next - p).norm();
      if (d >= remaining) return p + (remaining / d) * (next - p);
      remaining -= d;
      p = next;
      ++k;
    }
    return path_.back();
  }

  /// The carrot at most `lookahead` along the path, but no further than keeps the path from
  /// `at`'s projection to the carrot (its vertices and the projection itself) within
  /// `max_deviation` of the straight line from `at` to the carrot: a bend is driven as planned,
  /// not cut, and a robot off the path steers back to it. Never nearer than `min_lookahead`
  /// (bisection, 1 % of `lookahead`); *used (if given) is the carrot's distance along the path
  /// that was kept. Requires a non-empty path.
  Point carrotWithin(const Point& at, double lookahead, double min_lookahead, double max_deviation,
                     double* used = nullptr) const {
    double lo = lookahead;
    if (deviation(at, lookahead) > max_deviation) {
      lo = std::min(min_lookahead, lookahead);
      double hi = lookahead;
      while (hi - lo > 0.01 * lookahead) {
        const double mid = 0.5 * (lo + hi);
        (deviation(at, mid) <= max_deviation ? lo : hi) = mid;
      }
    }
    if (used) *used = lo;
    return carrot(at, lo);
  }

  /// Distance from `at` along the rest of the path to its end (0 for an empty path).
  double distanceToEnd(const Point& at) const {
    if (path_.empty()) return 0.0;
    double d = (path_[std::min(segment_ + 1, path_.size() - 1)] - at).norm();
    for (std::size_t k = segment_ + 1; k + 1 < path_.size(); ++k) {
      d += (path_[k + 1] - path_[k]).norm();
    }
    return d;
  }

 private:
  /// The largest distance of the path from `at`'s projection to carrot(at, lookahead) from the
  /// segment `at` -> carrot.
  double deviation(const Point& at, double lookahead) const {
    if (path_.size() < 2 || segment_ + 1 >= path_.size()) return 0.0;
    const Point c = carrot(at, lookahead);
    const Point p = closestOnSegment(at, path_[segment_], path_[segment_ + 1]);
    double worst = distanceToSegment(p, at, c);
    double along = (path_[segment_ + 1] - p).norm();  // from the projection to path_[k + 1]
    for (std::size_t k = segment_ + 1; k + 1 < path_.size() && along < lookahead; ++k) {
      worst = std::max(worst, distanceToSegment(path_[k], at, c));
      along += (path_[k + 1] - path_[k]).norm();
    }
    return worst;
  }

  static double distanceToSegment(const Point& q, const Point& a, const Point& b) {
    return (q - closestOnSegment(q, a, b)).norm();
  }

  std::vector<Point> path_;  //!< empty: no goal
  std::size_t segment_ = 0;  //!< progress along path_
};

}  // namespace me
