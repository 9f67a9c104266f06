#include "marsupial_explorer/elevation/footprint_query.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/polygon_raster.h"

#include <algorithm>
#include <cmath>

namespace me {

namespace {

struct Accumulator {
  double sum = 0.0;
  float min = std::numeric_limits<float>::infinity();
  std::uint32_t known = 0;
  std::uint32_t cells = 0;

  void add(const float* row, int begin, int end) {
    cells += static_cast<std::uint32_t>(end - begin);
    for (int i = begin; i < end; ++i) {
      const float t = row[i];
      if (std::isnan(t)) continue;
      sum += t;
      min = std::min(min, t);
      ++known;
    }
  }
};

}  // namespace

void FootprintQuery::Config::validate() const {
  check(length_m, GT, 0.0, "footprint_length_m");
  check(width_m, GT, 0.0, "footprint_width_m");
}

FootprintQuery::FootprintQuery(const Config& config) : config_(config) { config_.validate(); }

FootprintStats FootprintQuery::query(const GridLayerView& v, const Pose2d& pose) const {
  return query(v, pose, config_.length_m, config_.width_m);
}

FootprintStats FootprintQuery::query(const GridLayerView& v, const Pose2d& pose, double length_m,
                                     double width_m) const {
  FootprintStats stats;
  const double l = length_m > 0.0 ? length_m : config_.length_m;
  const double w = width_m > 0.0 ? width_m : config_.width_m;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw) ||
      !std::isfinite(l) || !std::isfinite(w) || v.data == nullptr) {
    return stats;
  }
  const auto polygon = footprintRectangle(pose.x, pose.y, pose.yaw, l, w);
  Accumulator acc;
  const int sx = v.geometry.size_x;
  const int sy = v.geometry.size_y;
  forEachRowSpanInConvexPolygon(v.geometry, polygon.data(), polygon.size(),
                                [&](int iy, int begin, int end) {
                                  int row_y = iy + v.offset_y;
                                  if (row_y >= sy) row_y -= sy;
                                  const float* row = v.data + static_cast<std::size_t>(row_y) * sx;
                                  // Storage columns of local [begin, end): at most two contiguous
                                  // runs.
                                  int b = begin + v.offset_x;
                                  int e = end + v.offset_x;
                                  if (b >= sx) {
                                    b -= sx;
                                    e -= sx;
                                  }
                                  if (e <= sx) {
                                    acc.add(row, b, e);
                                  } else {
                                    acc.add(row, b, sx);
                                    acc.add(row, 0, e - sx);
                                  }
                                });
  stats.cell_count = acc.cells;
  if (acc.cells > 0) {
    stats.unknown_fraction = static_cast<float>(acc.cells - acc.known) / acc.cells;
  }
  if (acc.known > 0) {
    stats.trav_avg = static_cast<float>(acc.sum / acc.known);  // paper: T^g_avg over C(P)
    stats.trav_min = acc.min;
  }
  return stats;
}

std::vector<FootprintStats> FootprintQuery::queryBatch(const GridLayerView& v,
                                                       const std::vector<Pose2d>& poses) const {
  std::vector<FootprintStats> out;
  out.reserve(poses.size());
  for (const Pose2d& p : poses) out.push_back(query(v, p));
  return out;
}

}  // namespace me
