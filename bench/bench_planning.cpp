// One full planning cycle (paper §III-C) of the ground planner with a 600-node G_L in a 20 m box
// on a cross junction of 6 m wide drifts (TSDF at 0.1 m + traversability grid at 0.1 m, through the
// real map adapters): G_L, gains, Dijkstra, G_PW, DTW clustering, confidence. Between cycles a scan
// update changes the layer (see ScanUpdate) and marks its blocks changed. Baseline in the same run:
// brute-force neighbour search, no gain cache and no map memo. Stage times are counters (ms, mean
// per cycle). The FineTerrain pair plans on the mission's 0.04 m grid with and without the
// floor-level edge check. Run: bench_planning --benchmark_repetitions=3 (Release, one core).
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/planning/floor_along_path.h"
#include "marsupial_explorer/planning/grid_terrain_map.h"
#include "marsupial_explorer/planning/hierarchical_planner.h"
#include "marsupial_explorer/planning/local_graph.h"
#include "marsupial_explorer/planning/tsdf_volumetric_map.h"
#include "tsdf_corridors.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>

namespace {

using me::test::Rect;

me::test::CorridorTsdfWorld world(double known_radius_m) {
  me::test::CorridorTsdfWorld w;
  w.corridors = {Rect{-3.0, 30.0, -3.0, 3.0}, Rect{4.0, 10.0, -30.0, 30.0}};  // 6 m mine drifts
  w.voxel_m = 0.1;
  w.known_radius_m = known_radius_m;
  return w;
}

struct Maps {
  me::Layer layer;           //!< observed within 13 m: the whole 20 m box, frontiers beyond it
  me::Layer layer_advanced;  //!< the same, observed within 13.4 m (the frontier one scan later)
  me::GridTerrainMap terrain;
  //! the mission's elevation map: 10 m × 10 m at 0.04 m (config/ground/elevation.yaml), the walls
  //! 1 m high as the elevation node maps them (its height band), so the floor check has work
  me::GridTerrainMap terrain_fine;
  Maps()
      : layer(world(13.0).layer()),
        layer_advanced(world(13.4).layer()),
        terrain(world(13.0).grid(10.0, 0.1)),
        terrain_fine(withWalls(world(13.0), 5.0, 0.04)) {}

  static me::TraversabilityGrid withWalls(const me::test::CorridorTsdfWorld& w, double extent_m,
                                          double resolution_m) {
    me::TraversabilityGrid g = w.grid(extent_m, resolution_m);
    for (int iy = 0; iy < g.geometry.size_y; ++iy) {
      for (int ix = 0; ix < g.geometry.size_x; ++ix) {
        const me::Vec2d c = g.geometry.cellCenter(ix, iy);
        if (w.wallDistance(c.x(), c.y()) <= 0.0) g.elevation[g.index(ix, iy)] = 1.0f;
      }
    }
    return g;
  }
};

const Maps& maps() {
  static const Maps m;
  return m;
}

/// What a LiDAR scan from the standing robot does to the layer, alternating between two states so
/// that every cycle sees the same amount of change:
///  - every observed voxel within `reobserve_radius_m` of the robot is observed again (its weight
///    changes, its state does not) — these blocks are all marked changed, as the TSDF node
///    publishes them;
///  - a person (0.4 × 0.4 × 1.7 m, occupied) walks across the drift 2 m ahead of the robot, one
///    of five positions 0.4 m apart per scan (its old and new voxels change state);
///  - with `frontier`: the observed region grows from 13 m to 13.4 m around the robot and back
///    (the frontier within every outward frustum's reach changes state).
class ScanUpdate {
 public:
  ScanUpdate(const Maps& m, me::Layer* layer, bool frontier) : maps_(m), layer_(layer) {
    const double reobserve_radius_m = 10.0;
    for (const auto& kv : m.layer.blocks()) {
      const me::Vec3d c = (kv.first.cast<double>().array() + 0.5) * layer->blockSize();
      if (c.head<2>().norm() <= reobserve_radius_m) reobserved_.push_back(kv.first);
    }
    if (frontier) {
      for (const auto& kv : m.layer_advanced.blocks()) {
        const me::Block* old = m.layer.block(kv.first);
        if (old == nullptr || !(*old == *kv.second)) frontier_.push_back(kv.first);
      }
    }
  }
  /// Applies scan number `k` to the layer; the changed blocks into *changed.
  void apply(int k, std::vector<me::Vec3i>* changed) {
    changed->clear();
    const float weight = k % 2 ? 11.f : 10.f;
    for (const me::Vec3i& b : reobserved_) {
      me::Block* block = layer_->block(b);
      for (std::size_t i = 0; i < block->voxelCount(); ++i) {
        if (block->voxel(i).weight > 0.f) block->voxel(i).weight = weight;
      }
      changed->push_back(b);
    }
    movePerson(k % 5, changed);
    const me::Layer& source = k % 2 ? maps_.layer_advanced : maps_.layer;
    for (const me::Vec3i& b : frontier_) {
      const me::Block* from = source.block(b);
      if (from == nullptr) {
        layer_->removeBlock(b);
      } else {
        me::Block& to = layer_->allocateBlock(b);
        for (std::size_t i = 0; i < to.voxelCount(); ++i) to.voxel(i) = from->voxel(i);
      }
      changed->push_back(b);
    }
  }
  std::size_t frontierBlocks() const { return frontier_.size(); }

 private:
  void movePerson(int position, std::vector<me::Vec3i>* changed) {
    for (const me::Vec3i& g : person_) {  // restore the voxels of the old position
      *layer_->voxel(g) = *maps_.layer.voxel(g);
      changed->push_back(layer_->blockOfVoxel(g));
    }
    person_.clear();
    const me::Vec3d lo(1.8, -1.0 + 0.4 * position, 0.0), hi = lo + me::Vec3d(0.4, 0.4, 1.7);
    for (me::Vec3i g = layer_->voxelIndex(lo); g.x() < layer_->voxelIndex(hi).x(); ++g.x()) {
      for (g.y() = layer_->voxelIndex(lo).y(); g.y() < layer_->voxelIndex(hi).y(); ++g.y()) {
        for (g.z() = layer_->voxelIndex(lo).z(); g.z() < layer_->voxelIndex(hi).z(); ++g.z()) {
          me::TsdfVoxel* v = layer_->voxel(g);
          v->distance = 0.f;  // on the surface: occupied
          v->weight = 10.f;
          person_.push_back(g);
          changed->push_back(layer_->blockOfVoxel(g));
        }
      }
    }
  }

  const Maps& maps_;
  me::Layer* layer_;
  std::vector<me::Vec3i> reobserved_, frontier_, person_;
};

me::HierarchicalPlannerConfig config(bool baseline) {
  me::HierarchicalPlannerConfig c;
  c.local_graph.half_extent_xy_m = 10.0;
  c.local_graph.max_nodes = 600;
  c.local_graph.brute_force_neighbours = baseline;
  c.gain.use_cache = !baseline;
  return c;
}

me::TsdfVolumetricMap::Config volumeConfig(bool baseline) {
  me::TsdfVolumetricMap::Config c;
  c.memoize = !baseline;
  return c;
}

double threadCpuS() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::vector<me::Vec3i> unique(std::vector<me::Vec3i> blocks) {
  std::set<std::tuple<int, int, int>> seen;
  std::vector<me::Vec3i> out;
  for (const auto& b : blocks) {
    if (seen.emplace(b.x(), b.y(), b.z()).second) out.push_back(b);
  }
  return out;
}

/// `fine_terrain`: the planner reads the 0.04 m grid; `floor`: the floor-level edge check on.
void planningCycle(benchmark::State& state, bool baseline, bool frontier, bool fine_terrain = false,
                   bool floor = true, bool overhead = true) {
  const Maps& m = maps();
  me::Layer layer(m.layer);
  ScanUpdate scan(m, &layer, frontier);
  me::TsdfVolumetricMap volume(layer, volumeConfig(baseline));
  me::HierarchicalPlannerConfig c = config(baseline);
  if (!floor) c.local_graph.floor.radius_m = 0.0;
  c.overhead.enabled = overhead;
  me::HierarchicalPlanner planner(c);
  const me::GridTerrainMap& terrain = fine_terrain ? m.terrain_fine : m.terrain;
  const me::PlanarPose robot{me::Vec3d(0.0, 0.0, 0.4), 0.0};
  std::vector<me::Vec3i> changed;
  int k = 0;
  planner.plan(robot, &terrain, volume);  // warm: the first cycle of a mission fills the caches
  me::PlannerTiming sum;
  std::size_t nodes = 0, paths = 0, cycles = 0, marked = 0;
  const auto hits0 = planner.gainEvaluator().cacheHits();
  const auto misses0 = planner.gainEvaluator().cacheMisses();
  const auto memo0 = volume.memoStats();
  double mark_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();  // the scan's integration is the TSDF node's work, not the planner's
    scan.apply(k++, &changed);
    changed = unique(std::move(changed));
    marked += changed.size();
    state.ResumeTiming();
    const double t0 = threadCpuS();
    volume.markChanged(changed);  // the planner's side of a block update
    mark_s += threadCpuS() - t0;
    const me::PlanResult r = planner.plan(robot, &terrain, volume);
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
  const auto memo = volume.memoStats();
  state.counters["mark_changed_cpu_ms"] = 1e3 * mark_s / n;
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
  state.counters["blocks_marked"] = static_cast<double>(marked) / n;
  state.counters["blocks_state_changed"] =
      static_cast<double>(memo.blocks_state_changed - memo0.blocks_state_changed) / n;
  // Frustum counts actually walked per cycle (the baseline walks one per gain).
  state.counters["frusta_walked"] =
      baseline ? (hits + misses) / n
               : static_cast<double>(memo.frustum_misses - memo0.frustum_misses) / n;
  state.counters["frusta_walked_unchanged"] =
      static_cast<double>(memo.frusta_recomputed_same - memo0.frusta_recomputed_same) / n;
  state.counters["collision_checks_new"] =
      baseline ? 0.0 : static_cast<double>(memo.collision_misses - memo0.collision_misses) / n;
  state.counters["collision_checks_walked"] =
      baseline ? 0.0
               : static_cast<double>(memo.collision_misses - memo0.collision_misses -
                                     (memo.collision_box_passes - memo0.collision_box_passes)) /
                     n;
}

// The memo must not change a single answer: the same scans through a memoised and a plain map
// give the same graphs, gains and decisions (checked before the timed runs; fails the benchmark).
void BM_MemoMatchesPlain(benchmark::State& state) {
  const Maps& m = maps();
  me::Layer layer_a(m.layer), layer_b(m.layer);
  ScanUpdate scan_a(m, &layer_a, true), scan_b(m, &layer_b, true);
  me::TsdfVolumetricMap memo(layer_a, volumeConfig(false)), plain(layer_b, volumeConfig(true));
  me::HierarchicalPlannerConfig c = config(false);
  c.gain.use_cache = false;  // the gain cache may reuse a gain from another yaw of the same bin
  me::HierarchicalPlanner pa(c), pb(c);
  const me::PlanarPose robot{me::Vec3d(0.0, 0.0, 0.4), 0.0};
  std::vector<me::Vec3i> changed;
  std::size_t compared = 0;
  for (auto _ : state) {
    for (int k = 0; k < 8; ++k) {
      const me::PlanResult a = pa.plan(robot, &m.terrain, memo);
      const me::PlanResult b = pb.plan(robot, &m.terrain, plain);
      bool same = a.local.nodes.size() == b.local.nodes.size() &&
                  a.candidate.nodes.size() == b.candidate.nodes.size() &&
                  a.paths.size() == b.paths.size() && a.decision.decision == b.decision.decision &&
                  a.frontier_count == b.frontier_count &&
                  a.local.graph.edgeCount() == b.local.graph.edgeCount() &&
                  a.pathways.graph.edgeCount() == b.pathways.graph.edgeCount();
      for (std::size_t i = 0; same && i < a.local.nodes.size(); ++i) {
        same = a.local.nodes[i].volumetric_gain == b.local.nodes[i].volumetric_gain &&
               a.local.nodes[i].position == b.local.nodes[i].position;
      }
      for (std::size_t i = 0; same && i < a.candidate.nodes.size(); ++i) {
        same = a.candidate.nodes[i].volumetric_gain == b.candidate.nodes[i].volumetric_gain &&
               a.candidate.nodes[i].confidence == b.candidate.nodes[i].confidence;
      }
      if (!same) {
        state.SkipWithError(
            ("memoised and plain map differ in cycle " + std::to_string(k)).c_str());
        return;
      }
      compared += a.local.nodes.size() + a.candidate.nodes.size();
      scan_a.apply(k, &changed);
      memo.markChanged(unique(changed));
      scan_b.apply(k, &changed);
      plain.markChanged(unique(changed));
    }
  }
  state.counters["nodes_compared"] = static_cast<double>(compared);
  state.counters["frontier_blocks"] = static_cast<double>(scan_a.frontierBlocks());
}
BENCHMARK(BM_MemoMatchesPlain)->Iterations(1)->Unit(benchmark::kMillisecond);

// The map queries a cycle is made of, on the same map (plain, no memo).
void BM_FrustumCount(benchmark::State& state) {
  const me::TsdfVolumetricMap volume(maps().layer, volumeConfig(true));
  const me::Transform T = me::makeTransformXyzYaw(1.0, 0.0, 1.0, 0.3);
  for (auto _ : state) benchmark::DoNotOptimize(volume.frustumCounts(T));
}
void BM_SegmentFree(benchmark::State& state) {
  const me::TsdfVolumetricMap volume(maps().layer, volumeConfig(true));
  const me::Vec3d a(0.0, 0.0, 0.8), b(1.4, 0.5, 0.8);
  for (auto _ : state) benchmark::DoNotOptimize(volume.isSegmentFree(a, b, 0.3));
}
void BM_SemanticFootprint(benchmark::State& state) {
  const me::TsdfVolumetricMap volume(maps().layer, volumeConfig(true));
  const me::PlanarPose pose{me::Vec3d(2.0, 0.3, 0.8), 0.4};
  for (auto _ : state) benchmark::DoNotOptimize(volume.semanticFootprint(pose, 0.99, 0.67));
}
BENCHMARK(BM_FrustumCount)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SegmentFree)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SemanticFootprint)->Unit(benchmark::kMicrosecond);

void BM_PlanningCycle(benchmark::State& state) { planningCycle(state, false, false); }
void BM_PlanningCycleBaseline(benchmark::State& state) { planningCycle(state, true, false); }
void BM_PlanningCycleFrontierScan(benchmark::State& state) { planningCycle(state, false, true); }
void BM_PlanningCycleFrontierScanBaseline(benchmark::State& state) {
  planningCycle(state, true, true);
}
// The floor-level edge check's cost on the mission's terrain grid (0.04 m), with and without it.
void BM_PlanningCycleFineTerrain(benchmark::State& state) {
  planningCycle(state, false, false, true, true);
}
void BM_PlanningCycleFineTerrainNoFloorCheck(benchmark::State& state) {
  planningCycle(state, false, false, true, false);
}
// The openings-overhead rule's cost (a node's column and two rings of columns read upward, for
// the nodes whose level view is no frontier): the same cycle without it.
void BM_PlanningCycleNoOverhead(benchmark::State& state) {
  planningCycle(state, false, false, false, true, false);
}
BENCHMARK(BM_PlanningCycle)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PlanningCycleNoOverhead)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PlanningCycleFineTerrain)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PlanningCycleFineTerrainNoFloorCheck)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PlanningCycleBaseline)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PlanningCycleFrontierScan)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_PlanningCycleFrontierScanBaseline)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// The floor's end along a penalized path (the deployment zone's clearance from a rim), against
// the T^g footprint queries the same path's nodes already get (the baseline), on the mission's
// 0.04 m grid: 11.5 m of path over known floor, so the whole path is sampled (the worst case).
me::Path3d floorPath() {
  me::Path3d p;
  for (double x = -2.5; x <= 4.5 + 1e-9; x += 0.5) p.push_back(me::Vec3d(x, 0.0, 0.5));
  for (double y = 0.5; y <= 4.5 + 1e-9; y += 0.5) p.push_back(me::Vec3d(4.5, y, 0.5));
  return p;
}
void BM_FloorEndAlongPath(benchmark::State& state) {
  const me::Path3d path = floorPath();
  const me::FloorRuleConfig c;
  for (auto _ : state) {
    benchmark::DoNotOptimize(me::floorEndAlong(path, maps().terrain_fine, c));
  }
  state.counters["path_nodes"] = static_cast<double>(path.size());
}
// The same path on the centre line only, without the last footprint's reach (the observed-floor
// rule first sampled only that line): the cost of the two wheel tracks and the reach ahead.
void BM_FloorEndAlongPathCentreLine(benchmark::State& state) {
  const me::Path3d path = floorPath();
  me::FloorRuleConfig c;
  c.track_offset_m = 0.0;
  c.reach_ahead_m = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(me::floorEndAlong(path, maps().terrain_fine, c));
  }
  state.counters["path_nodes"] = static_cast<double>(path.size());
}
void BM_FloorEndAlongPathBaselineFootprints(benchmark::State& state) {
  const me::Path3d path = floorPath();
  for (auto _ : state) {
    for (std::size_t k = 0; k < path.size(); ++k) {
      const me::Vec3d d =
          k + 1 < path.size() ? me::Vec3d(path[k + 1] - path[k]) : me::Vec3d(path[k] - path[k - 1]);
      const me::PlanarPose pose{path[k], std::atan2(d.y(), d.x())};
      benchmark::DoNotOptimize(maps().terrain_fine.geometricFootprint(pose, 0.99, 0.67));
    }
  }
}
// The aerial G_L (config/aerial/planner.yaml: a 20 x 20 x 12 m box, 12 attempts per node, a
// 0.5 m body radius) with and without nodes along narrow passages (passage_width_m 2 m): in the
// 6 m drifts (no passage: the cost is the span test alone) and in 1.8 m crawlways of the same
// 2.5 m height (every sampled node walks along the crawlway). Counter: nodes per graph.
void aerialLocalGraph(benchmark::State& state, double corridor_width_m, double passage_width_m) {
  me::test::CorridorTsdfWorld w = world(13.0);
  if (corridor_width_m < 6.0) {
    const double h = 0.5 * corridor_width_m;
    w.corridors = {Rect{-3.0, 30.0, -h, h}, Rect{7.0 - h, 7.0 + h, -30.0, 30.0}};
  }
  static std::map<double, me::Layer> layers;
  auto it = layers.find(corridor_width_m);
  if (it == layers.end()) it = layers.emplace(corridor_width_m, w.layer()).first;
  const me::TsdfVolumetricMap volume(it->second, volumeConfig(true));
  me::LocalGraphConfig c;
  c.mode = me::PlannerMode::kAerial;
  c.half_extent_z_m = 6.0;
  c.attempts_per_node = 12;
  c.collision_radius_m = 0.5;
  c.passage_width_m = passage_width_m;
  me::LocalGraphBuilder builder(c);
  const me::PlanarPose robot{me::Vec3d(0.0, 0.0, 1.2), 0.0};
  double nodes = 0.0;
  for (auto _ : state) {
    std::uint64_t next_id = 1;
    const me::IndexedGraph g = builder.build(robot, nullptr, volume, &next_id);
    nodes += static_cast<double>(g.nodes.size());
    benchmark::DoNotOptimize(g.nodes.data());
  }
  state.counters["nodes"] = nodes / static_cast<double>(state.iterations());
}
void BM_AerialLocalGraphDrifts(benchmark::State& s) { aerialLocalGraph(s, 6.0, 2.0); }
void BM_AerialLocalGraphDriftsBaseline(benchmark::State& s) { aerialLocalGraph(s, 6.0, 0.0); }
void BM_AerialLocalGraphCrawlways(benchmark::State& s) { aerialLocalGraph(s, 1.8, 2.0); }
void BM_AerialLocalGraphCrawlwaysBaseline(benchmark::State& s) { aerialLocalGraph(s, 1.8, 0.0); }
BENCHMARK(BM_AerialLocalGraphDrifts)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AerialLocalGraphDriftsBaseline)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AerialLocalGraphCrawlways)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_AerialLocalGraphCrawlwaysBaseline)->Unit(benchmark::kMillisecond)->MinTime(2.0);

BENCHMARK(BM_FloorEndAlongPath)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FloorEndAlongPathCentreLine)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FloorEndAlongPathBaselineFootprints)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
