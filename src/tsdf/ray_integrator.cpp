// Ray-casting integration (voxblox "merged"-style): one ray per group of returns ending in the same
// voxel, traversed voxel by voxel (Amanatides & Woo) from the sensor to the surface + truncation.
#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include <cmath>
#include <limits>
#include <unordered_map>

namespace me {

namespace {
struct RayGroup {
  std::size_t first = 0;  //!< pixel whose point is cast
  float trav_sum = 0.f;
  int trav_count = 0;
};
}  // namespace

TsdfIntegrationStats RayTsdfIntegrator::integrate(const Transform& T_W_S, const RangeImage& image) {
  TsdfIntegrationStats stats;
  stats.points = image.hitCount() + image.clearCount();
  const Vec3d origin_W = T_W_S.translation();
  const std::size_t n = static_cast<std::size_t>(image.width()) * image.height();
  auto cast = [&](std::size_t k, float trav) {
    Ray ray;
    ray.origin_W = origin_W;
    ray.end_W = T_W_S * image.point(k).cast<double>();
    ray.normal_W = T_W_S.linear() * image.normal(k).cast<double>();
    ray.range_m = image.range(k);
    ray.hit = image.kind(k) == RangeImage::kHit;
    ray.incidence_cos = image.incidenceCos(k);
    ray.traversability = trav;
    ++stats.rays;
    stats.voxel_updates += castRay(ray, &stats);
  };
  if (!config_.group_rays) {
    for (std::size_t k = 0; k < n; ++k) {
      if (image.kind(k) != 0) cast(k, image.traversability(k));
    }
    return stats;
  }
  std::unordered_map<Vec3i, RayGroup, Vec3iHash> groups;
  groups.reserve(n / 2);
  std::vector<Vec3i> order;
  for (std::size_t k = 0; k < n; ++k) {
    if (image.kind(k) == 0) continue;
    const Vec3i g = layer_->voxelIndex(T_W_S * image.point(k).cast<double>());
    auto it = groups.find(g);
    if (it == groups.end()) {
      it = groups.emplace(g, RayGroup{k, 0.f, 0}).first;
      order.push_back(g);
    }
    const float t = image.traversability(k);
    if (t == t && image.kind(k) == RangeImage::kHit) {
      it->second.trav_sum += t;
      ++it->second.trav_count;
    }
  }
  for (const Vec3i& g : order) {
    const RayGroup& r = groups[g];
    cast(r.first, r.trav_count > 0 ? r.trav_sum / r.trav_count : kUnknownF);
  }
  return stats;
}

std::size_t RayTsdfIntegrator::castRay(const Ray& ray, TsdfIntegrationStats* stats) {
  const Vec3d& origin_W = ray.origin_W;
  const float range_m = ray.range_m;
  const bool hit = ray.hit;
  const float incidence_cos = ray.incidence_cos;
  const bool plane = config_.incidence_correction && ray.normal_W.squaredNorm() > 0.5;
  const Vec3d u = (ray.end_W - origin_W) / range_m;
  const double length =
      hit ? range_m + trunc_ / (config_.incidence_correction ? incidence_cos : 1.f) : range_m;
  const double vs = layer_->voxelSize();
  const Vec3d start = origin_W / vs;
  Vec3i g = layer_->voxelIndex(origin_W);
  Vec3i step;
  Vec3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    const double ua = u[a];
    step[a] = ua > 0 ? 1 : (ua < 0 ? -1 : 0);
    if (step[a] == 0) {
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    } else {
      const double next = step[a] > 0 ? g[a] + 1 : g[a];
      t_max[a] = (next - start[a]) * vs / ua;
      t_delta[a] = vs / std::fabs(ua);
    }
  }
  Vec3i cached_index(std::numeric_limits<int>::max(), 0, 0);
  Block* cached = nullptr;
  std::size_t updates = 0;
  double t = 0.0;
  while (t <= length) {
    const Vec3d c = layer_->voxelCenter(g);
    const float along = static_cast<float>((c - origin_W).dot(u));
    float sdf = trunc_;
    if (hit) sdf = plane ? static_cast<float>((c - ray.end_W).dot(ray.normal_W)) : range_m - along;
    if (sdf >= -trunc_ && along >= 0.f) {
      if (sdf > trunc_) sdf = trunc_;
      const Vec3i bi = layer_->blockOfVoxel(g);
      if (bi != cached_index) {
        cached = layer_->block(bi);
        if (cached == nullptr) {
          cached = &layer_->allocateBlock(bi);
          ++stats->blocks_allocated;
        }
        cached->setChanged(true);
        cached_index = bi;
      }
      updateVoxel(&cached->voxel(layer_->linearOfVoxel(g)), sdf,
                  weight(range_m, sdf, hit ? incidence_cos : 1.f),
                  hit ? ray.traversability : kUnknownF);
      ++updates;
    }
    const int a =
        t_max.x() < t_max.y() ? (t_max.x() < t_max.z() ? 0 : 2) : (t_max.y() < t_max.z() ? 1 : 2);
    t = t_max[a];
    t_max[a] += t_delta[a];
    g[a] += step[a];
  }
  return updates;
}

}  // namespace me
