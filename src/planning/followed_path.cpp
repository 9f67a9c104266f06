#include "marsupial_explorer/planning/followed_path.h"

#include <algorithm>

namespace me {

Path3d followedPath(const PlanResult& r, bool handed_off) {
  if (handed_off) return {};
  if (r.status == PlannerStatus::kRepositioning && r.repositioning) return *r.repositioning;
  if (r.decision.decision == Decision::kNoPath || r.decision.path_index >= r.paths.size()) {
    return {};
  }
  const Path3d& p = r.paths[r.decision.path_index].positions;
  const std::size_t end = std::min(p.size(), r.decision.follow_end);
  return Path3d(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(end));
}

std::optional<std::size_t> waypointIndex(const Path3d& path, double lookahead_m) {
  if (path.size() < 2) return std::nullopt;
  double along = 0.0;
  std::size_t k = 1;
  for (; k < path.size(); ++k) {
    along += (path[k] - path[k - 1]).norm();
    if (along >= lookahead_m) break;
  }
  return std::min(k, path.size() - 1);
}

}  // namespace me
