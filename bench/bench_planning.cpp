// One full planning cycle (paper §III-C) of the ground planner with a 600-node G_L in a 20 m box
// on a cross junction of 6 m wide drifts (TSDF at 0.1 m + traversability grid at 0.1 m, through the
// real map adapters): G_L, gains, Dijkstra, G_PW, DTW clustering, confidence. Between cycles a few
// blocks ahead of the robot change, as after a scan. Baseline in the same run: brute-force
// neighbour search and no gain cache. Stage times are counters (ms, mean per cycle). Run:
// bench_planning --benchmark_repetitions=3 (Release, one core).
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/planning/grid_terrain_map.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"
#include "tsdf_corridors.h"

#include <benchmark/benchmark.h>

#include <memory>

namespace {

using me::test::Rect;

struct Maps {
  me::Layer layer;
  me::GridTerrainMap terrain;
  Maps(const me::test::CorridorTsdfWorld& w) : layer(w.layer()), terrain(w.grid(10.0, 0.1)) {}
};

const Maps& maps() {
  static const Maps m([] {
    me::test::CorridorTsdfWorld w;
    w.corridors = {Rect{-3.0, 30.0, -3.0, 3.0}, Rect{4.0, 10.0, -30.0, 30.0}};  // 6 m mine drifts
    w.voxel_m = 0.1;
    w.known_radius_m = 13.0;  // the whole 20 m box is observed; frontiers lie beyond it
    return w;
  }());
  return m;
}

me::HierarchicalPlannerConfig config(bool baseline) {
  me::HierarchicalPlannerConfig c;
  c.local_graph.half_extent_xy_m = 10.0;
  c.local_graph.max_nodes = 600;
  c.local_graph.brute_force_neighbours = baseline;
  c.gain.use_cache = !baseline;
  return c;
}

void planningCycle(benchmark::State& state, bool baseline) {
  const Maps& m = maps();
  me::TsdfVolumetricMap volume(m.layer, me::TsdfVolumetricMap::Config{});
  me::HierarchicalPlanner planner(config(baseline));
  const me::PlanarPose robot{me::Vec3d(0.0, 0.0, 0.4), 0.0};
  // The blocks a scan from the robot would touch first: a 2 m cube ahead of it.
  std::vector<me::Vec3i> scan_blocks;
  for (double x = 1.0; x < 3.0; x += m.layer.blockSize()) {
    for (double y = -1.0; y < 1.0; y += m.layer.blockSize()) {
      scan_blocks.push_back(m.layer.blockOfVoxel(m.layer.voxelIndex(me::Vec3d(x, y, 0.5))));
    }
  }
  planner.plan(robot, &m.terrain, volume);  // warm: the first cycle of a mission fills the cache
  me::PlannerTiming sum;
  std::size_t nodes = 0, paths = 0, cycles = 0;
  const auto hits0 = planner.gainEvaluator().cacheHits();
  const auto misses0 = planner.gainEvaluator().cacheMisses();
  for (auto _ : state) {
    volume.markChanged(scan_blocks);
    const me::PlanResult r = planner.plan(robot, &m.terrain, volume);
    benchmark::DoNotOptimize(r.decision.utility);
    sum.local_graph_s += r.timing.local_graph_s;
    sum.gains_s += r.timing.gains_s;
    sum.dijkstra_s += r.timing.dijkstra_s;
    sum.pathways_s += r.timing.pathways_s;
    sum.clustering_s += r.timing.clustering_s;
    sum.confidence_s += r.timing.confidence_s;
    nodes += r.local.nodes.size();
    paths += r.paths.size();
    ++cycles;
  }
  const double n = static_cast<double>(cycles);
  state.counters["local_graph_ms"] = 1e3 * sum.local_graph_s / n;
  state.counters["gains_ms"] = 1e3 * sum.gains_s / n;
  state.counters["dijkstra_ms"] = 1e3 * sum.dijkstra_s / n;
  state.counters["pathways_ms"] = 1e3 * sum.pathways_s / n;
  state.counters["clustering_ms"] = 1e3 * sum.clustering_s / n;
  state.counters["confidence_ms"] = 1e3 * sum.confidence_s / n;
  state.counters["gl_nodes"] = static_cast<double>(nodes) / n;
  state.counters["candidate_paths"] = static_cast<double>(paths) / n;
  const double hits = static_cast<double>(planner.gainEvaluator().cacheHits() - hits0);
  const double misses = static_cast<double>(planner.gainEvaluator().cacheMisses() - misses0);
  state.counters["gain_cache_hit_rate"] = hits + misses > 0 ? hits / (hits + misses) : 0.0;
  state.counters["gains_per_cycle"] = (hits + misses) / n;
}

// The map queries a cycle is made of, on the same map.
void BM_FrustumCount(benchmark::State& state) {
  const me::TsdfVolumetricMap volume(maps().layer, me::TsdfVolumetricMap::Config{});
  const me::Transform T = me::makeTransformXyzYaw(1.0, 0.0, 1.0, 0.3);
  for (auto _ : state) benchmark::DoNotOptimize(volume.frustumCounts(T));
}
void BM_SegmentFree(benchmark::State& state) {
  const me::TsdfVolumetricMap volume(maps().layer, me::TsdfVolumetricMap::Config{});
  const me::Vec3d a(0.0, 0.0, 0.8), b(1.4, 0.5, 0.8);
  for (auto _ : state) benchmark::DoNotOptimize(volume.isSegmentFree(a, b, 0.3));
}
void BM_SemanticFootprint(benchmark::State& state) {
  const me::TsdfVolumetricMap volume(maps().layer, me::TsdfVolumetricMap::Config{});
  const me::PlanarPose pose{me::Vec3d(2.0, 0.3, 0.8), 0.4};
  for (auto _ : state) benchmark::DoNotOptimize(volume.semanticFootprint(pose, 0.99, 0.67));
}
BENCHMARK(BM_FrustumCount)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SegmentFree)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SemanticFootprint)->Unit(benchmark::kMicrosecond);

void BM_PlanningCycle(benchmark::State& state) { planningCycle(state, false); }
void BM_PlanningCycleBaseline(benchmark::State& state) { planningCycle(state, true); }
BENCHMARK(BM_PlanningCycle)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PlanningCycleBaseline)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
