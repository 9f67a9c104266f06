// Co-localization of two robots from one LiDAR scan each (paper §IV-B, DESIGN.md §5.5): a coarse
// voxel grid and FPFH features give mutual feature matches, a correspondence RANSAC
// (correspondence_ransac.h) the initial alignment (any yaw, metres apart), GICP on a finer grid
// the refinement (PCL). A poor alignment is refused with the reason, never returned as a silently
// wrong transform. Scans are given in frames whose origin is near their sensor (range crop and
// normal orientation use it). align() is const and may run concurrently.
#pragma once

#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/handoff/correspondence_ransac.h"

#include <optional>
#include <string>
#include <vector>

namespace me {

struct ScanColocalizerConfig {
  /// Smallest grid leaf [m]: a finer one keeps nearly every point of a LiDAR scan (and PCL's
  /// voxel grid gives up below ~1e-4 m of a 100 m scan), so features or GICP run for minutes.
  static constexpr double kMinVoxelSizeM = 0.05;

  double max_range_m = 45.0;  //!< points farther from the frame origin are ignored [m]
  // Feature stage (initial alignment).
  double feature_voxel_size_m = 1.0;  //!< leaf of the feature grid [m], >= kMinVoxelSizeM
  double normal_radius_m = 2.0;       //!< normal estimation radius on the feature grid [m]
  double feature_radius_m = 3.5;      //!< FPFH radius [m]
  bool mutual_matches = true;         //!< keep a feature match only if it is mutual
  CorrespondenceRansacConfig ransac;  //!< initial alignment from the feature matches
  // Refinement and acceptance.
  double voxel_size_m = 0.4;                 //!< refinement grid leaf [m], >= kMinVoxelSizeM
  double gicp_max_correspondence_m = 1.0;    //!< GICP correspondence distance [m]
  int gicp_iterations = 30;                  //!< GICP outer iterations
  double gicp_translation_epsilon_m = 1e-4;  //!< GICP stops when a step moves less [m] ...
  double gicp_rotation_epsilon_rad = 1e-4;   //!< ... and turns less [rad] (PCL: 2e-3)
  int polish_iterations = 20;                //!< symmetric point-to-plane ICP after GICP; 0 = off
  double polish_max_correspondence_m = 0.5;  //!< its correspondence distance [m]
  double polish_normal_radius_m = 1.0;       //!< its normal estimation radius [m]
  double inlier_distance_m = 0.3;            //!< acceptance: a source point within this of a
                                             //!< target point after refinement is an inlier [m]
  double accept_inlier_fraction = 0.5;       //!< refuse when fewer source points are inliers
  double accept_rmse_m = 0.15;               //!< refuse when the inlier RMSE is larger [m]
  std::size_t min_points = 200;  //!< refuse scans with fewer points on the refinement grid
  void validate() const;
};

struct ColocalizationResult {
  bool success = false;
  Transform T_target_source = Transform::Identity();  //!< p_target = T · p_source
  double inlier_fraction = 0.0;
  double rmse_m = 0.0;   //!< RMSE of the acceptance inliers [m]
  double fitness = 0.0;  //!< mean squared inlier distance [m^2] (Colocalize.srv's fitness)
  std::size_t dropped_points = 0;  //!< non-finite input points
  std::size_t feature_points = 0;  //!< source + target points on the feature grid
  std::size_t matches = 0;         //!< feature correspondences given to RANSAC
  std::size_t match_inliers = 0;   //!< of which RANSAC's transform explains
  double time_s = 0.0;             //!< whole call [s]
  double features_time_s = 0.0;    //!< grids, normals and FPFH [s]
  double ransac_time_s = 0.0;      //!< matching and RANSAC [s]
  double refine_time_s = 0.0;      //!< GICP and acceptance [s]
  std::string message;
};

class ScanColocalizer {
 public:
  explicit ScanColocalizer(const ScanColocalizerConfig& config);

  /// Aligns `source` onto `target`. With `initial_guess`, the feature stage is skipped and GICP
  /// starts from the guess.
  ColocalizationResult align(const std::vector<Vec3f>& source, const std::vector<Vec3f>& target,
                             const std::optional<Transform>& initial_guess = std::nullopt) const;
  const ScanColocalizerConfig& config() const { return config_; }

 private:
  ScanColocalizerConfig config_;
};

}  // namespace me
