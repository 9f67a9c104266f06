#include "marsupial_explorer/planning/floor_rise_index.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

namespace me {

FloorRiseIndex::FloorRiseIndex(const TraversabilityGrid& grid, int gap_cells, double radius_m,
                               double max_rise_m)
    : radius_m_(radius_m),
      max_rise_m_(max_rise_m),
      size_x_(grid.geometry.size_x),
      size_y_(grid.geometry.size_y) {
  const std::size_t n = grid.cellCount();
  flags_.assign(n, 0);
  sat_.assign(static_cast<std::size_t>(size_x_ + 1) * static_cast<std::size_t>(size_y_ + 1), 0);
  if (n == 0) return;
  // Unknown cells take +inf, so the window minimum is over the known ones.
  cv::Mat heights(size_y_, size_x_, CV_32FC1);
  for (int iy = 0; iy < size_y_; ++iy) {
    float* row = heights.ptr<float>(iy);
    for (int ix = 0; ix < size_x_; ++ix) {
      const float e = grid.elevation[index(ix, iy)];
      row[ix] = std::isfinite(e) ? e : std::numeric_limits<float>::infinity();
    }
  }
  // A point within the radius of the cell, the cell that holds it, and that cell's gap fill.
  const int w = static_cast<int>(std::ceil(radius_m / grid.geometry.resolution_m)) + 1 + gap_cells;
  cv::Mat lowest;
  cv::erode(heights, lowest, cv::getStructuringElement(cv::MORPH_RECT, {2 * w + 1, 2 * w + 1}),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
            cv::Scalar(std::numeric_limits<float>::infinity()));
  const std::size_t stride = static_cast<std::size_t>(size_x_) + 1;
  for (int iy = 0; iy < size_y_; ++iy) {
    const float* h = heights.ptr<float>(iy);
    const float* lo = lowest.ptr<float>(iy);
    std::uint32_t row_sum = 0;
    for (int ix = 0; ix < size_x_; ++ix) {
      const bool flag = std::isfinite(h[ix]) && static_cast<double>(h[ix]) - lo[ix] > max_rise_m;
      flags_[index(ix, iy)] = flag ? 1 : 0;
      flagged_count_ += flag;
      row_sum += flag;
      sat_[(iy + 1) * stride + ix + 1] = sat_[iy * stride + ix + 1] + row_sum;
    }
  }
}

bool FloorRiseIndex::anyFlagged(int x0, int x1, int y0, int y1) const {
  if (x0 > x1 || y0 > y1) return false;
  const std::size_t stride = static_cast<std::size_t>(size_x_) + 1;
  const auto at = [&](int ix, int iy) { return sat_[iy * stride + ix]; };
  return at(x1 + 1, y1 + 1) - at(x0, y1 + 1) - at(x1 + 1, y0) + at(x0, y0) > 0;
}

}  // namespace me
