#include "marsupial_explorer/planning/dtw.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace me {

DtwResult dtw(const Path3d& a, const Path3d& b) {
  const double inf = std::numeric_limits<double>::infinity();
  if (a.empty() && b.empty()) return {};
  if (a.empty() || b.empty()) return {inf, 0};
  const std::size_t m = b.size();
  // Rows of accumulated cost and of warping-path length (ties broken towards fewer steps).
  std::vector<double> prev(m + 1, inf), cur(m + 1, inf);
  std::vector<std::size_t> prev_n(m + 1, 0), cur_n(m + 1, 0);
  prev[0] = 0.0;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = inf;
    for (std::size_t j = 1; j <= m; ++j) {
      const double cost = (a[i - 1] - b[j - 1]).norm();
      double best = prev[j - 1];
      std::size_t best_n = prev_n[j - 1];
      if (prev[j] < best || (prev[j] == best && prev_n[j] < best_n)) {
        best = prev[j];
        best_n = prev_n[j];
      }
      if (cur[j - 1] < best || (cur[j - 1] == best && cur_n[j - 1] < best_n)) {
        best = cur[j - 1];
        best_n = cur_n[j - 1];
      }
      cur[j] = best + cost;
      cur_n[j] = best_n + 1;
    }
    std::swap(prev, cur);
    std::swap(prev_n, cur_n);
    prev[0] = inf;
  }
  return {prev[m], prev_n[m]};
}

Path3d resamplePath(const Path3d& path, double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    throw std::invalid_argument("resamplePath: spacing_m must be positive");
  }
  if (path.size() < 2) return path;
  Path3d out{path.front()};
  double carried = 0.0;  // distance since the last emitted point
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3d seg = path[i] - path[i - 1];
    const double len = seg.norm();
    double s = spacing_m - carried;
    while (s <= len) {
      out.push_back(path[i - 1] + seg * (s / len));
      s += spacing_m;
    }
    carried = len - (s - spacing_m);
  }
  if ((out.back() - path.back()).norm() > 1e-9) out.push_back(path.back());
  return out;
}

}  // namespace me
