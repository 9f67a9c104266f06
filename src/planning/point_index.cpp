#include "marsupial_explorer/planning/point_index.h"

#include <nanoflann.hpp>

#include <algorithm>

namespace me {

namespace {
struct Adaptor {
  const std::vector<Vec3d>* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*pts)[i][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                 Adaptor, 3, std::size_t>;
}  // namespace

struct PointIndex::Impl {
  explicit Impl(const std::vector<Vec3d>* p)
      : adaptor{p}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    tree.buildIndex();
  }
  Adaptor adaptor;
  Tree tree;
};

PointIndex::PointIndex(std::vector<Vec3d> points)
    : points_(std::move(points)), impl_(std::make_unique<Impl>(&points_)) {}

PointIndex::~PointIndex() = default;

std::vector<std::size_t> PointIndex::radiusSearch(const Vec3d& query, double radius_m,
                                                  std::size_t max_results) const {
  std::vector<std::size_t> out;
  if (points_.empty()) return out;
  std::vector<std::pair<std::size_t, double>> matches;
  nanoflann::SearchParams params;
  params.sorted = true;
  impl_->tree.radiusSearch(query.data(), radius_m * radius_m, matches, params);
  out.reserve(std::min(matches.size(), max_results));
  for (const auto& m : matches) {
    if (out.size() >= max_results) break;
    out.push_back(m.first);
  }
  return out;
}

std::vector<std::size_t> bruteForceRadiusSearch(const std::vector<Vec3d>& points,
                                                const Vec3d& query, double radius_m,
                                                std::size_t max_results) {
  std::vector<std::pair<double, std::size_t>> hits;
  const double r2 = radius_m * radius_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d2 = (points[i] - query).squaredNorm();
    if (d2 <= r2) hits.emplace_back(d2, i);
  }
  std::sort(hits.begin(), hits.end());
  if (hits.size() > max_results) hits.resize(max_results);
  std::vector<std::size_t> out;
  out.reserve(hits.size());
  for (const auto& h : hits) out.push_back(h.second);
  return out;
}

}  // namespace me
