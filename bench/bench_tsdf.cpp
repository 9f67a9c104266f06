// TSDF benchmarks (DESIGN.md §5.3): one organised 64 × 1024 scan of an analytic tunnel at 0.1 m
// voxels and 20 m range, integrated by our projective integrator, the grouped and the naive
// per-point ray caster, and octomap::OcTree::insertPointCloud, in the same run; plus one frustum
// count and one voxel lookup. Run single-threaded in Release (docs/bench_tsdf.md).
#include "analytic_world.h"

#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/tsdf/map_queries.h"
#include "marsupial_explorer/tsdf/tsdf_integrator.h"

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <random>

namespace {

using me::Layer;
using me::RangeImage;
using me::Transform;

constexpr double kVoxel = 0.1;
constexpr float kMaxRange = 20.f;

struct Scene {
  me::test::Tunnel tunnel;
  me::test::LidarModel lidar;
  Transform T_W_S = me::makeTransformXyzYaw(0.3, -0.2, 0.0, 0.1);
  std::vector<me::Vec3f> points_S;
  Scene() {
    lidar.rows = 64;
    lidar.cols = 1024;
    points_S = me::test::simulateScan(tunnel, T_W_S, lidar);
  }
  RangeImage image() const {
    RangeImage::Config rc;
    rc.max_range_m = kMaxRange;
    RangeImage im(lidar.geometry(), rc);
    im.build(points_S, {});
    return im;
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void integrate(benchmark::State& state, const std::string& method, bool group) {
  const Scene& s = scene();
  me::TsdfIntegratorConfig ic;
  ic.method = method;
  ic.group_rays = group;
  std::size_t blocks = 0, bytes = 0, voxels = 0;
  for (auto _ : state) {
    Layer layer(Layer::Config{kVoxel, 8});
    auto integrator = me::makeTsdfIntegrator(ic, &layer);
    RangeImage::Config rc;
    rc.max_range_m = kMaxRange;
    RangeImage image(s.lidar.geometry(), rc);
    image.build(s.points_S, {});  // binning is part of the cost
    integrator->integrate(s.T_W_S, image);
    benchmark::DoNotOptimize(layer.blockCount());
    blocks = layer.blockCount();
    bytes = layer.memoryBytes();
    voxels = layer.voxelCount();
  }
  state.counters["blocks"] = static_cast<double>(blocks);
  state.counters["bytes_per_voxel"] = static_cast<double>(bytes) / static_cast<double>(voxels);
}

void BM_TsdfProjective(benchmark::State& state) { integrate(state, "projective", true); }
void BM_TsdfRayGrouped(benchmark::State& state) { integrate(state, "ray", true); }
void BM_TsdfRayNaivePerPoint(benchmark::State& state) { integrate(state, "ray", false); }

void BM_OctomapInsertPointCloud(benchmark::State& state) {
  const Scene& s = scene();
  octomap::Pointcloud cloud;
  for (const me::Vec3f& p_S : s.points_S) {
    if (!p_S.allFinite()) continue;
    const me::Vec3d p = s.T_W_S * p_S.cast<double>();
    cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                    static_cast<float>(p.z()));
  }
  const me::Vec3d o = s.T_W_S.translation();
  for (auto _ : state) {
    octomap::OcTree tree(kVoxel);
    tree.insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()), kMaxRange);
    benchmark::DoNotOptimize(tree.size());
  }
}

struct Mapped {
  Layer layer{Layer::Config{kVoxel, 8}};
  Mapped() {
    me::TsdfIntegratorConfig ic;
    auto integrator = me::makeTsdfIntegrator(ic, &layer);
    const RangeImage im = scene().image();
    integrator->integrate(scene().T_W_S, im);
  }
};
const Mapped& mapped() {
  static const Mapped m;
  return m;
}

void BM_FrustumCount10m(benchmark::State& state) {
  me::MapQueries q(mapped().layer, me::MapQueries::Config{});
  me::FrustumConfig f;  // 90° × 60°, 10 m, 0.4 m sub-sampling
  const auto dirs = me::MapQueries::frustumDirections(f);
  const Transform T = me::makeTransformXyzYaw(-2.0, 0.0, 0.0, 0.0);
  me::FrustumCounts c;
  for (auto _ : state) {
    c = q.frustum(T, f, dirs);
    benchmark::DoNotOptimize(c);
  }
  state.counters["samples"] = static_cast<double>(c.total());
  state.counters["rays"] = static_cast<double>(dirs.size());
}

void BM_VoxelLookup(benchmark::State& state) {
  const Layer& layer = mapped().layer;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-18, 18), yz(-2.4, 2.4);
  std::vector<me::Vec3d> queries(4096);
  for (auto& p : queries) p = me::Vec3d(x(rng), yz(rng), yz(rng));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(layer.voxelAt(queries[i++ & 4095]));
  }
}

BENCHMARK(BM_TsdfProjective)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TsdfRayGrouped)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TsdfRayNaivePerPoint)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctomapInsertPointCloud)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrustumCount10m)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VoxelLookup)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
