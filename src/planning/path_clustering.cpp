#include "marsupial_explorer/planning/path_clustering.h"

#include "marsupial_explorer/common/config_check.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace me {

void PathClusteringConfig::validate() const {
  check(dtw_threshold_m, GT, 0.0, "dtw_threshold_m");
  check(resample_spacing_m, GT, 0.0, "resample_spacing_m");
}

std::vector<PathCluster> clusterPaths(const std::vector<Path3d>& paths,
                                      const std::vector<double>& scores,
                                      const PathClusteringConfig& config) {
  config.validate();
  if (scores.size() != paths.size()) {
    throw std::invalid_argument("clusterPaths: one score per path is required");
  }
  std::vector<std::size_t> order(paths.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  std::vector<Path3d> resampled(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) {
    resampled[i] = resamplePath(paths[i], config.resample_spacing_m);
  }
  std::vector<PathCluster> clusters;
  for (std::size_t idx : order) {
    bool joined = false;
    for (auto& c : clusters) {
      if (dtw(resampled[idx], resampled[c.representative]).mean_m() < config.dtw_threshold_m) {
        c.members.push_back(idx);
        joined = true;
        break;
      }
    }
    if (!joined) clusters.push_back(PathCluster{idx, {idx}});
  }
  return clusters;
}

}  // namespace me
