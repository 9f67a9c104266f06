// Elevation mapping on the default map (10 m x 10 m at 0.04 m, 250 x 250 cells) and a synthetic
// 64 x 1024 LiDAR scan of an analytic terrain (slope, bumps, a step, a box, a 2.5 m ceiling):
//   BM_ScanIntegrateAndLayers  one scan fused and every layer updated (the <= 10 ms budget)
//   BM_LayersFast              all layers over the whole map: summed-area tables + running min/max
//   BM_LayersNaiveLoops        the same layers by per-cell window loops (baseline 1)
//   BM_LayersNaivePclSlope     PCL NormalEstimation for slope + per-cell loops for the rest
//                              (baseline 2, the "naive way")
//   BM_FootprintQuery          one 0.99 x 0.67 m footprint query (the <= 5 us budget)
// Equality is checked once before timing and reported as counters (max |fast - naive|, and the
// PCL slope's median / p95 difference from ours in degrees).
#include "marsupial_explorer/elevation/footprint_query.h"
#include "marsupial_explorer/elevation/terrain_risk.h"

#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using me::Vec3f;

constexpr double kSensorHeight = 0.7;  // above the ground at the robot [m]
constexpr double kCeiling = 2.5;       // tunnel ceiling above the ground [m]

double terrain(double x, double y) {
  double z = 0.05 * x + 0.03 * std::sin(1.3 * y) * std::cos(0.9 * x);  // slope and bumps
  if (x > 2.0) z += 0.15;                                              // a step
  if (std::abs(x + 2.0) < 0.5 && std::abs(y - 1.5) < 0.5) z += 0.4;    // a box
  return z;
}

// One ray against terrain and ceiling: march then bisect. NaN = no return within 30 m.
Vec3f castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double step = 0.05;
  double t_prev = 0.0;
  for (double t = step; t < 30.0; t += step) {
    const Eigen::Vector3d p = o + t * d;
    if (p.z() >= kCeiling) return (o + t * d).cast<float>();
    if (p.z() <= terrain(p.x(), p.y())) {
      double lo = t_prev, hi = t;
      for (int k = 0; k < 20; ++k) {
        const double mid = 0.5 * (lo + hi);
        const Eigen::Vector3d q = o + mid * d;
        (q.z() <= terrain(q.x(), q.y()) ? hi : lo) = mid;
      }
      return (o + hi * d).cast<float>();
    }
    t_prev = t;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  return Vec3f(nan, nan, nan);
}

// A 64-beam (-22.5..22.5 deg) x 1024 scan in the sensor frame, with 1 cm range noise.
const std::vector<Vec3f>& scan() {
  static const std::vector<Vec3f> points = [] {
    std::vector<Vec3f> out;
    out.reserve(64 * 1024);
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 0.01);
    const Eigen::Vector3d o(0.0, 0.0, terrain(0, 0) + kSensorHeight);
    for (int b = 0; b < 64; ++b) {
      const double el = (-22.5 + 45.0 * b / 63.0) * M_PI / 180.0;
      for (int a = 0; a < 1024; ++a) {
        const double az = 2.0 * M_PI * a / 1024.0;
        const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
        Vec3f p = castRay(o, d);
        if (p.allFinite()) p += (noise(rng) * d).cast<float>();
        out.push_back((p - o.cast<float>()));
      }
    }
    return out;
  }();
  return points;
}

me::Transform sensorPose() {
  me::Transform T = me::Transform::Identity();
  T.translation() = Eigen::Vector3d(0.0, 0.0, terrain(0, 0) + kSensorHeight);
  return T;
}

me::ElevationMap filledMap() {
  me::ElevationMap map{me::ElevationMap::Config{}};
  map.integrate(scan(), sensorPose(), terrain(0, 0));
  return map;
}

void BM_ScanIntegrateAndLayers(benchmark::State& state) {
  me::ElevationMap map{me::ElevationMap::Config{}};
  me::TerrainRisk risk{me::TerrainRisk::Config{}};
  const auto& points = scan();
  me::IntegrationStats stats;
  int k = 0;
  for (auto _ : state) {
    // The robot moves one cell back and forth: the map shifts, every scan changes the map.
    map.moveTo(me::Vec2d((k++ % 2) * 0.04, 0.0));
    stats = map.integrate(points, sensorPose(), terrain(0, 0));
    benchmark::DoNotOptimize(risk.updateChanged(&map));
  }
  state.counters["points"] = double(points.size());
  state.counters["fused"] = double(stats.fused);
  state.counters["band_dropped"] = double(stats.outside_band);
}
BENCHMARK(BM_ScanIntegrateAndLayers)->Unit(benchmark::kMillisecond);

void BM_LayersFast(benchmark::State& state) {
  me::ElevationMap map = filledMap();
  me::TerrainRisk risk{me::TerrainRisk::Config{}};
  for (auto _ : state) benchmark::DoNotOptimize(risk.updateAll(&map));
  // Equality with the naive loops (once, outside the timing).
  me::ElevationMap naive = map;
  me::updateTerrainRiskNaive(risk, &naive, naive.region());
  double max_diff = 0.0;
  std::size_t mismatch = 0, known = 0;
  for (auto layer : {me::ElevationMap::kSlope, me::ElevationMap::kRoughness,
                     me::ElevationMap::kStep, me::ElevationMap::kTraversability}) {
    const float* a = map.layerData(layer);
    const float* b = naive.layerData(layer);
    for (int i = 0; i < map.sizeX() * map.sizeY(); ++i) {
      if (std::isnan(a[i]) != std::isnan(b[i])) ++mismatch;
      if (!std::isnan(a[i]) && !std::isnan(b[i]))
        max_diff = std::max(max_diff, double(std::abs(a[i] - b[i])));
      known += layer == me::ElevationMap::kTraversability && !std::isnan(a[i]);
    }
  }
  state.counters["cells"] = double(map.sizeX() * map.sizeY());
  state.counters["known_Tg"] = double(known);
  state.counters["max_abs_diff_vs_naive"] = max_diff;
  state.counters["unknown_mismatch"] = double(mismatch);
}
BENCHMARK(BM_LayersFast)->Unit(benchmark::kMillisecond);

void BM_LayersNaiveLoops(benchmark::State& state) {
  me::ElevationMap map = filledMap();
  me::TerrainRisk risk{me::TerrainRisk::Config{}};
  for (auto _ : state)
    benchmark::DoNotOptimize(me::updateTerrainRiskNaive(risk, &map, map.region()));
}
BENCHMARK(BM_LayersNaiveLoops)->Unit(benchmark::kMillisecond);

// Cell centres with a known height as a PCL cloud (built outside the timing).
pcl::PointCloud<pcl::PointXYZ>::Ptr cellCloud(const me::ElevationMap& map,
                                              std::vector<std::size_t>* storage) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  const me::CellRegion r = map.region();
  for (int gy = r.y_begin; gy < r.y_end; ++gy) {
    for (int gx = r.x_begin; gx < r.x_end; ++gx) {
      const float z = map.at(me::ElevationMap::kElevation, gx, gy);
      if (std::isnan(z)) continue;
      cloud->push_back(pcl::PointXYZ(float((gx + 0.5) * map.resolution()),
                                     float((gy + 0.5) * map.resolution()), z));
      storage->push_back(map.storageIndex(gx, gy));
    }
  }
  return cloud;
}

void BM_LayersNaivePclSlope(benchmark::State& state) {
  me::ElevationMap map = filledMap();
  me::TerrainRisk risk{me::TerrainRisk::Config{}};
  std::vector<std::size_t> storage;
  const auto cloud = cellCloud(map, &storage);
  // The plane window's inscribed radius: the same neighbourhood scale as ours.
  const double radius = 0.5 * risk.config().plane_window_m;
  pcl::PointCloud<pcl::Normal> normals;
  for (auto _ : state) {
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(cloud);
    ne.setSearchMethod(
        pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    ne.setRadiusSearch(radius);
    ne.compute(normals);
    benchmark::DoNotOptimize(me::updateTerrainRiskNaive(risk, &map, map.region()));  // r, h, R
  }
  // Slope agreement of PCL's normals with our plane fit, on cells both know.
  me::ElevationMap fast = filledMap();
  risk.updateAll(&fast);
  // "Smooth" cells: no step or box edge in the window (our step < 2 cm), where a total-least-
  // squares normal (PCL) and a z-on-xy plane fit (ours) should agree.
  std::vector<double> diff_deg, smooth_deg;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    const float ours = fast.layerData(me::ElevationMap::kSlope)[storage[i]];
    if (std::isnan(ours) || !std::isfinite(normals[i].normal_z)) continue;
    const double pcl_slope = std::acos(std::min(1.0f, std::abs(normals[i].normal_z)));
    diff_deg.push_back(std::abs(pcl_slope - ours) * 180.0 / M_PI);
    if (fast.layerData(me::ElevationMap::kStep)[storage[i]] < 0.02f) {
      smooth_deg.push_back(diff_deg.back());
    }
  }
  std::sort(diff_deg.begin(), diff_deg.end());
  std::sort(smooth_deg.begin(), smooth_deg.end());
  if (!diff_deg.empty()) {
    state.counters["slope_diff_median_deg"] = diff_deg[diff_deg.size() / 2];
    state.counters["slope_diff_p95_deg"] = diff_deg[diff_deg.size() * 95 / 100];
  }
  if (!smooth_deg.empty()) {
    state.counters["smooth_slope_diff_median_deg"] = smooth_deg[smooth_deg.size() / 2];
    state.counters["smooth_slope_diff_p95_deg"] = smooth_deg[smooth_deg.size() * 95 / 100];
  }
  state.counters["points"] = double(cloud->size());
}
BENCHMARK(BM_LayersNaivePclSlope)->Unit(benchmark::kMillisecond);

void BM_FootprintQuery(benchmark::State& state) {
  me::ElevationMap map = filledMap();
  me::TerrainRisk risk{me::TerrainRisk::Config{}};
  risk.updateAll(&map);
  const me::FootprintQuery q{me::FootprintQuery::Config{}};
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-4.0, 4.0), yaw(-M_PI, M_PI);
  std::vector<me::Pose2d> poses;
  for (int i = 0; i < 1024; ++i) poses.push_back({pos(rng), pos(rng), yaw(rng)});
  const me::GridLayerView view = map.view(me::ElevationMap::kTraversability);
  std::size_t i = 0, cells = 0;
  for (auto _ : state) {
    const me::FootprintStats s = q.query(view, poses[i++ % poses.size()]);
    cells += s.cell_count;
    benchmark::DoNotOptimize(s);
  }
  state.counters["cells_per_query"] = double(cells) / std::max<std::size_t>(1, i);
}
BENCHMARK(BM_FootprintQuery)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
