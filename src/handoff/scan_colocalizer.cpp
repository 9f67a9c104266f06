#include "marsupial_explorer/handoff/scan_colocalizer.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/scoped_timer.h"

#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <cmath>
#include <sstream>

namespace me {

void ScanColocalizerConfig::validate() const {
  check(max_range_m, GT, 0.0, "max_range_m");
  check(feature_voxel_size_m, GE, kMinVoxelSizeM, "feature_voxel_size_m");
  check(normal_radius_m, GT, feature_voxel_size_m, "normal_radius_m");
  check(feature_radius_m, GT, normal_radius_m, "feature_radius_m");
  ransac.validate();
  check(voxel_size_m, GE, kMinVoxelSizeM, "voxel_size_m");
  check(gicp_max_correspondence_m, GT, 0.0, "gicp_max_correspondence_m");
  check(gicp_iterations, GT, 0, "gicp_iterations");
  check(gicp_translation_epsilon_m, GT, 0.0, "gicp_translation_epsilon_m");
  check(gicp_rotation_epsilon_rad, GT, 0.0, "gicp_rotation_epsilon_rad");
  check(polish_iterations, GE, 0, "polish_iterations");
  check(polish_max_correspondence_m, GT, 0.0, "polish_max_correspondence_m");
  check(polish_normal_radius_m, GT, voxel_size_m, "polish_normal_radius_m");
  check(inlier_distance_m, GT, 0.0, "inlier_distance_m");
  checkInRange(accept_inlier_fraction, 0.0, 1.0, "accept_inlier_fraction");
  check(accept_rmse_m, GT, 0.0, "accept_rmse_m");
  check(min_points, GT, std::size_t{0}, "min_points");
}

namespace {
using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;
using Feature = pcl::FPFHSignature33;
using Features = pcl::PointCloud<Feature>;

// Finite points within range, in PCL form; counts the non-finite ones.
Cloud::Ptr cropped(const std::vector<Vec3f>& in, double max_range_m, std::size_t* dropped) {
  Cloud::Ptr raw(new Cloud);
  raw->reserve(in.size());
  const float r2 = static_cast<float>(max_range_m * max_range_m);
  for (const auto& p : in) {
    if (!p.allFinite()) {
      ++*dropped;
      continue;
    }
    if (p.squaredNorm() <= r2) raw->push_back(Point(p.x(), p.y(), p.z()));
  }
  return raw;
}

Cloud::Ptr voxelized(const Cloud::Ptr& in, double leaf_m) {
  Cloud::Ptr out(new Cloud);
  pcl::VoxelGrid<Point> grid;
  const float leaf = static_cast<float>(leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(in);
  grid.filter(*out);
  return out;
}

Features::Ptr fpfh(const Cloud::Ptr& cloud, const ScanColocalizerConfig& c) {
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<Point, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setRadiusSearch(c.normal_radius_m);
  ne.setViewPoint(0.0f, 0.0f, 0.0f);  // the frame origin is near the sensor
  ne.compute(*normals);
  Features::Ptr f(new Features);
  pcl::FPFHEstimation<Point, pcl::Normal, Feature> est;
  est.setInputCloud(cloud);
  est.setInputNormals(normals);
  est.setRadiusSearch(c.feature_radius_m);
  est.compute(*f);
  return f;
}

bool finiteFeature(const Feature& f) {
  for (float v : f.histogram) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// Nearest-feature matches source → target (kept only when mutual, if asked), as point pairs.
void matchFeatures(const Cloud& source, const Features::Ptr& fs, const Cloud& target,
                   const Features::Ptr& ft, bool mutual, std::vector<Vec3f>* s_pts,
                   std::vector<Vec3f>* t_pts) {
  pcl::KdTreeFLANN<Feature> target_tree, source_tree;
  target_tree.setInputCloud(ft);
  if (mutual) source_tree.setInputCloud(fs);
  std::vector<int> idx(1);
  std::vector<float> sq(1);
  for (std::size_t i = 0; i < fs->size(); ++i) {
    if (!finiteFeature((*fs)[i]) || target_tree.nearestKSearch((*fs)[i], 1, idx, sq) != 1) continue;
    const int j = idx[0];
    if (mutual &&
        (source_tree.nearestKSearch((*ft)[j], 1, idx, sq) != 1 || idx[0] != static_cast<int>(i))) {
      continue;
    }
    s_pts->push_back(source[i].getVector3fMap());
    t_pts->push_back(target[j].getVector3fMap());
  }
}

// Fraction of source points with a target point within `d` after T, and their RMSE.
void overlap(const Cloud& source, const Cloud::Ptr& target, const Transform& T, double d,
             double* fraction, double* rmse) {
  pcl::KdTreeFLANN<Point> tree;
  tree.setInputCloud(target);
  std::vector<int> idx(1);
  std::vector<float> sq(1);
  std::size_t inliers = 0;
  double sum = 0.0;
  const Eigen::Matrix4f M = T.matrix().cast<float>();
  for (const auto& p : source.points) {
    const Eigen::Vector4f q = M * Eigen::Vector4f(p.x, p.y, p.z, 1.0f);
    if (tree.nearestKSearch(Point(q.x(), q.y(), q.z()), 1, idx, sq) == 1 && sq[0] <= d * d) {
      ++inliers;
      sum += sq[0];
    }
  }
  *fraction = source.empty() ? 0.0 : static_cast<double>(inliers) / source.size();
  *rmse = inliers ? std::sqrt(sum / inliers) : std::numeric_limits<double>::infinity();
}

// The feature stage: FPFH on the coarse grids, mutual matches, RANSAC. Fills the result's
// feature counts and stage times; returns the initial alignment, or nothing (message set).
std::optional<Transform> initialAlignment(const Cloud::Ptr& source_raw,
                                          const Cloud::Ptr& target_raw,
                                          const ScanColocalizerConfig& c, ColocalizationResult* r) {
  ScopedTimer features_timer(nullptr);
  const Cloud::Ptr source = voxelized(source_raw, c.feature_voxel_size_m);
  const Cloud::Ptr target = voxelized(target_raw, c.feature_voxel_size_m);
  r->feature_points = source->size() + target->size();
  const Features::Ptr fs = fpfh(source, c);
  const Features::Ptr ft = fpfh(target, c);
  r->features_time_s = features_timer.elapsedS();

  ScopedTimer ransac_timer(nullptr);
  std::vector<Vec3f> s_pts, t_pts;
  matchFeatures(*source, fs, *target, ft, c.mutual_matches, &s_pts, &t_pts);
  r->matches = s_pts.size();
  const RansacResult ransac = estimateRigidRansac(s_pts, t_pts, c.ransac);
  r->match_inliers = ransac.inliers.size();
  r->ransac_time_s = ransac_timer.elapsedS();
  if (!ransac.found) {
    std::ostringstream os;
    os << "refused: the feature-based initial alignment found no consistent match (" << r->matches
       << " feature matches, need " << c.ransac.min_inliers << " consistent)";
    r->message = os.str();
    return std::nullopt;
  }
  return ransac.T_target_source;
}

Transform toTransform(const Eigen::Matrix4f& M) {
  Transform T = Transform::Identity();
  T.matrix() = M.cast<double>();
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();  // float drift
  return T;
}

// GICP from `guess`. PCL stops early when its BFGS step fails, keeping the last good iterate;
// a few restarts from there (the covariances are kept) continue.
Eigen::Matrix4f gicpRefine(const Cloud::Ptr& source, const Cloud::Ptr& target,
                           const Eigen::Matrix4f& guess, const ScanColocalizerConfig& c) {
  pcl::GeneralizedIterativeClosestPoint<Point, Point> gicp;
  gicp.setInputSource(source);
  gicp.setInputTarget(target);
  gicp.setMaxCorrespondenceDistance(c.gicp_max_correspondence_m);
  gicp.setMaximumIterations(c.gicp_iterations);
  gicp.setTransformationEpsilon(c.gicp_translation_epsilon_m);
  gicp.setRotationEpsilon(c.gicp_rotation_epsilon_rad);
  Eigen::Matrix4f M = guess;
  Cloud refined;
  for (int restart = 0; restart < 3; ++restart) {
    gicp.align(refined, M);
    if (!gicp.getFinalTransformation().allFinite()) break;
    M = gicp.getFinalTransformation();
    if (gicp.hasConverged()) break;
  }
  return M;
}

pcl::PointCloud<pcl::PointNormal>::Ptr withNormals(const Cloud::Ptr& cloud, double radius_m) {
  pcl::PointCloud<pcl::Normal> normals;
  pcl::NormalEstimation<Point, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setRadiusSearch(radius_m);
  ne.setViewPoint(0.0f, 0.0f, 0.0f);
  ne.compute(normals);
  pcl::PointCloud<pcl::PointNormal>::Ptr out(new pcl::PointCloud<pcl::PointNormal>);
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    if (!std::isfinite(normals[i].normal_x)) continue;
    pcl::PointNormal p;
    p.getVector3fMap() = (*cloud)[i].getVector3fMap();
    p.getNormalVector3fMap() = normals[i].getNormalVector3fMap();
    out->push_back(p);
  }
  return out;
}

// Symmetric point-to-plane ICP from GICP's result: GICP's steps get short near the optimum
// (a residual ~0.1°), this converges in a few linear steps.
Eigen::Matrix4f polish(const Cloud::Ptr& source, const Cloud::Ptr& target,
                       const Eigen::Matrix4f& guess, const ScanColocalizerConfig& c) {
  const auto src = withNormals(source, c.polish_normal_radius_m);
  const auto tgt = withNormals(target, c.polish_normal_radius_m);
  if (src->size() < 3 || tgt->size() < 3) return guess;
  pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
  icp.setUseSymmetricObjective(true);
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  icp.setMaxCorrespondenceDistance(c.polish_max_correspondence_m);
  icp.setMaximumIterations(c.polish_iterations);
  icp.setTransformationEpsilon(1e-10);
  icp.setEuclideanFitnessEpsilon(1e-10);
  pcl::PointCloud<pcl::PointNormal> out;
  icp.align(out, guess);
  const Eigen::Matrix4f M = icp.getFinalTransformation();
  return M.allFinite() ? M : guess;
}

Transform refine(const Cloud::Ptr& source, const Cloud::Ptr& target, const Transform& guess,
                 const ScanColocalizerConfig& c) {
  Eigen::Matrix4f M = gicpRefine(source, target, guess.matrix().cast<float>(), c);
  if (c.polish_iterations > 0) M = polish(source, target, M, c);
  return toTransform(M);
}

void accept(const ScanColocalizerConfig& c, ColocalizationResult* r) {
  std::ostringstream os;
  os << "inlier fraction " << r->inlier_fraction << ", rmse " << r->rmse_m << " m";
  if (r->feature_points > 0) {
    os << ", " << r->match_inliers << " of " << r->matches << " feature matches consistent";
  } else {
    os << ", refined from the initial guess";
  }
  if (r->inlier_fraction < c.accept_inlier_fraction) {
    r->message = "refused: " + os.str() + " (inlier fraction below " +
                 std::to_string(c.accept_inlier_fraction) + ")";
  } else if (!(r->rmse_m <= c.accept_rmse_m)) {
    r->message = "refused: " + os.str() + " (rmse above " + std::to_string(c.accept_rmse_m) + " m)";
  } else {
    r->success = true;
    r->message = "aligned: " + os.str();
  }
}
}  // namespace

ScanColocalizer::ScanColocalizer(const ScanColocalizerConfig& config) : config_(config) {
  config_.validate();
}

ColocalizationResult ScanColocalizer::align(const std::vector<Vec3f>& source_in,
                                            const std::vector<Vec3f>& target_in,
                                            const std::optional<Transform>& initial_guess) const {
  const ScopedTimer timer(nullptr);
  ColocalizationResult r;
  const Cloud::Ptr source_raw = cropped(source_in, config_.max_range_m, &r.dropped_points);
  const Cloud::Ptr target_raw = cropped(target_in, config_.max_range_m, &r.dropped_points);
  const Cloud::Ptr source = voxelized(source_raw, config_.voxel_size_m);
  const Cloud::Ptr target = voxelized(target_raw, config_.voxel_size_m);
  if (source->size() < config_.min_points || target->size() < config_.min_points) {
    std::ostringstream os;
    os << "refused: too few points after filtering (source " << source->size() << ", target "
       << target->size() << ", need " << config_.min_points << ")";
    r.message = os.str();
    r.time_s = timer.elapsedS();
    return r;
  }
  const std::optional<Transform> guess =
      initial_guess ? initial_guess : initialAlignment(source_raw, target_raw, config_, &r);
  if (!guess) {
    r.time_s = timer.elapsedS();
    return r;
  }
  const ScopedTimer refine_timer(nullptr);
  r.T_target_source = refine(source, target, *guess, config_);
  overlap(*source, target, r.T_target_source, config_.inlier_distance_m, &r.inlier_fraction,
          &r.rmse_m);
  r.fitness = r.rmse_m * r.rmse_m;
  accept(config_, &r);
  r.refine_time_s = refine_timer.elapsedS();
  r.time_s = timer.elapsedS();
  return r;
}

}  // namespace me
