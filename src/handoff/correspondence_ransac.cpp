#include "marsupial_explorer/handoff/correspondence_ransac.h"

#include "marsupial_explorer/common/config_check.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace me {

void CorrespondenceRansacConfig::validate() const {
  check(max_iterations, GT, 0, "max_iterations");
  checkInRange(confidence, 0.0, 1.0, "confidence");
  check(inlier_distance_m, GT, 0.0, "inlier_distance_m");
  checkInRange(edge_similarity, 0.0, 1.0, "edge_similarity");
  check(min_edge_m, GE, 0.0, "min_edge_m");
  check(min_inliers, GE, 3, "min_inliers");
}

Transform fitRigid(const std::vector<Vec3f>& source, const std::vector<Vec3f>& target,
                   const std::vector<int>& pairs) {
  if (pairs.size() < 3) throw std::invalid_argument("fitRigid needs at least 3 pairs");
  Eigen::Matrix3Xd s(3, pairs.size()), t(3, pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    s.col(k) = source[pairs[k]].cast<double>();
    t.col(k) = target[pairs[k]].cast<double>();
  }
  Transform T = Transform::Identity();
  T.matrix() = Eigen::umeyama(s, t, false);
  return T;
}

namespace {

// Pre-rejection (as in PCL's SampleConsensusPrerejective): a rigid motion keeps lengths, so the
// triangle of the three source points must match the triangle of their target points.
bool congruent(const std::vector<Vec3f>& s, const std::vector<Vec3f>& t, const int (&k)[3],
               const CorrespondenceRansacConfig& c) {
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const float ls = (s[k[a]] - s[k[b]]).norm();
    const float lt = (t[k[a]] - t[k[b]]).norm();
    if (ls < c.min_edge_m || lt < c.min_edge_m) return false;
    if (std::min(ls, lt) < c.edge_similarity * std::max(ls, lt)) return false;
  }
  return true;
}

void collectInliers(const std::vector<Vec3f>& s, const std::vector<Vec3f>& t, const Transform& T,
                    double d, std::vector<int>* inliers) {
  inliers->clear();
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Vec3f p = T.translation().cast<float>();
  const float d2 = static_cast<float>(d * d);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if ((R * s[i] + p - t[i]).squaredNorm() <= d2) inliers->push_back(static_cast<int>(i));
  }
}

// Samples needed so that an all-inlier sample is drawn with `confidence` (inlier ratio w).
double neededIterations(double w, double confidence) {
  const double p = w * w * w;
  if (p >= 1.0) return 0.0;
  if (p <= 0.0) return std::numeric_limits<double>::infinity();
  return std::log(1.0 - confidence) / std::log(1.0 - p);
}

}  // namespace

RansacResult estimateRigidRansac(const std::vector<Vec3f>& source, const std::vector<Vec3f>& target,
                                 const CorrespondenceRansacConfig& config) {
  config.validate();
  if (source.size() != target.size()) {
    throw std::invalid_argument("estimateRigidRansac: source and target sizes differ");
  }
  RansacResult best;
  const int n = static_cast<int>(source.size());
  if (n < config.min_inliers) return best;
  std::mt19937 rng(config.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<int> inliers;
  double needed = config.max_iterations;
  while (best.iterations < config.max_iterations && best.iterations < needed) {
    ++best.iterations;
    int k[3] = {pick(rng), pick(rng), pick(rng)};
    if (k[0] == k[1] || k[1] == k[2] || k[0] == k[2]) continue;
    if (!congruent(source, target, k, config)) continue;
    ++best.hypotheses;
    const Transform T = fitRigid(source, target, {k[0], k[1], k[2]});
    collectInliers(source, target, T, config.inlier_distance_m, &inliers);
    if (inliers.size() <= best.inliers.size()) continue;
    best.inliers = inliers;
    best.T_target_source = T;
    needed = neededIterations(static_cast<double>(inliers.size()) / n, config.confidence);
  }
  if (static_cast<int>(best.inliers.size()) < config.min_inliers) {
    best.inliers.clear();
    return best;
  }
  // Refit on the inliers, then once more on the refit's own inliers.
  for (int round = 0; round < 2; ++round) {
    const Transform T = fitRigid(source, target, best.inliers);
    collectInliers(source, target, T, config.inlier_distance_m, &inliers);
    if (inliers.size() < best.inliers.size()) break;
    best.T_target_source = T;
    best.inliers = inliers;
  }
  best.found = true;
  return best;
}

}  // namespace me
