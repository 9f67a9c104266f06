// A static kd-tree over 3D points (nanoflann) for the planner's neighbour queries.
// Build once, then const queries are thread-safe.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <memory>
#include <vector>

namespace me {

class PointIndex {
 public:
  explicit PointIndex(std::vector<Vec3d> points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// Indices of the points within `radius_m` of `query`, nearest first, at most `max_results`.
  std::vector<std::size_t> radiusSearch(const Vec3d& query, double radius_m,
                                        std::size_t max_results) const;
  const std::vector<Vec3d>& points() const { return points_; }

 private:
  struct Impl;
  std::vector<Vec3d> points_;
  std::unique_ptr<Impl> impl_;
};

/// The same answer as PointIndex::radiusSearch by testing every point (a baseline).
std::vector<std::size_t> bruteForceRadiusSearch(const std::vector<Vec3d>& points,
                                                const Vec3d& query, double radius_m,
                                                std::size_t max_results);

}  // namespace me
