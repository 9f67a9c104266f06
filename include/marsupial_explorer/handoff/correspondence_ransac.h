// Robust rigid transform from putative point correspondences (the initial alignment of the
// co-localization, paper §IV-B): RANSAC over 3-point samples with edge-length pre-rejection, the
// hypothesis scored by the correspondences it explains (no nearest-neighbour search per
// hypothesis), an adaptive iteration count and a least-squares refit on the inliers.
// Pure and thread-safe (the random generator is local to each call).
#pragma once

#include "marsupial_explorer/common/types.h"

#include <vector>

namespace me {

struct CorrespondenceRansacConfig {
  int max_iterations = 50000;      //!< hard cap on drawn samples
  double confidence = 0.9999;      //!< stop once a better hypothesis is this unlikely to exist
  double inlier_distance_m = 1.5;  //!< |T·s − t| below this makes a correspondence an inlier [m]
  double edge_similarity = 0.9;    //!< pre-rejection: every sample edge-length ratio ≥ this
  double min_edge_m = 1.0;         //!< sample points closer than this are degenerate [m]
  int min_inliers = 6;             //!< fewer inliers than this is no consistent match
  unsigned seed = 42;              //!< makes the result repeatable
  void validate() const;
};

struct RansacResult {
  bool found = false;
  Transform T_target_source = Transform::Identity();  //!< target ≈ T · source
  std::vector<int> inliers;                           //!< indices into the correspondences
  int iterations = 0;                                 //!< samples drawn
  int hypotheses = 0;                                 //!< samples that passed pre-rejection
};

/// `source[i]` ↔ `target[i]` are the putative correspondences (same size).
RansacResult estimateRigidRansac(const std::vector<Vec3f>& source, const std::vector<Vec3f>& target,
                                 const CorrespondenceRansacConfig& config);

/// Least-squares rigid transform (Umeyama, no scale) of the listed pairs; needs ≥ 3.
Transform fitRigid(const std::vector<Vec3f>& source, const std::vector<Vec3f>& target,
                   const std::vector<int>& pairs);

}  // namespace me
