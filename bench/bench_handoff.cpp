// Co-localization (ScanColocalizer) on the real Luminar recording: scan 0 against itself moved by
// a known transform (yaw 2.5 rad, 4.2 m) plus 2 cm noise:
//   BM_Align                 one alignment with the shipped defaults (the ≤ 2 s budget): 45 m crop,
//                            1.0 m feature grid, FPFH, mutual matches, correspondence RANSAC,
//                            GICP + point-to-plane polish on the 0.4 m grid
//   BM_AlignRange60          the same with the first implementation's 60 m crop
//   BM_AlignFromGuess        GICP and acceptance only, from a guess 0.3 m / 3° off (colocalize
//   --init) BM_BaselineOriginal      the first implementation: FPFH on the 0.4 m grid (normals 1.2
//   m,
//                            FPFH 2.0 m) + PCL SampleConsensusPrerejective (k = 5, similarity
//                            0.85) + GICP; run with 1000 of its 50000 iterations, the counter
//                            `extrapolated_s` scales the SAC part to 50000
//   BM_BaselinePrerejectiveCoarse  PCL SampleConsensusPrerejective (5000 iterations) on our 1.0 m
//                            feature grid, to separate the grid size from the RANSAC scoring
// Counters: per-stage seconds, translation error [m] and rotation error [rad], success.
#include "luminar_scans.h"
#include "marsupial_explorer/common/scoped_timer.h"
#include "marsupial_explorer/handoff/scan_colocalizer.h"

#include <benchmark/benchmark.h>
#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/sample_consensus_prerejective.h>

#include <cstdlib>

namespace {

using me::Transform;
using me::Vec3f;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

struct Case {
  std::vector<Vec3f> source, target;
  Transform T_target_source;
};

const Case& benchCase() {
  static const Case c = [] {
    Case k;
    const auto scans =
        me::test::luminarScans(std::string(ME_SHARED_DATA_DIR) + "/luminar_highway_lidar.bag");
    k.source = scans.at(0);
    k.T_target_source = me::makeTransformXyzYaw(3.1, -2.8, 0.2, 2.5);
    std::mt19937 rng(7);
    k.target = me::test::movedCopy(k.source, k.T_target_source, 0.02f, &rng);
    return k;
  }();
  return c;
}

void errorCounters(benchmark::State& state, const Transform& T) {
  const Case& c = benchCase();
  state.counters["dt_m"] = (T.translation() - c.T_target_source.translation()).norm();
  state.counters["dr_rad"] = me::rotationDistance(T, c.T_target_source);
}

void runAlign(benchmark::State& state, const me::ScanColocalizerConfig& config) {
  const Case& c = benchCase();
  const me::ScanColocalizer colocalizer(config);
  me::ColocalizationResult r;
  for (auto _ : state) {
    r = colocalizer.align(c.source, c.target);
    benchmark::DoNotOptimize(r);
  }
  state.counters["features_s"] = r.features_time_s;
  state.counters["ransac_s"] = r.ransac_time_s;
  state.counters["refine_s"] = r.refine_time_s;
  state.counters["feature_points"] = r.feature_points;
  state.counters["matches"] = r.matches;
  state.counters["match_inliers"] = r.match_inliers;
  state.counters["success"] = r.success;
  errorCounters(state, r.T_target_source);
}

void BM_Align(benchmark::State& state) { runAlign(state, me::ScanColocalizerConfig{}); }
BENCHMARK(BM_Align)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AlignRange60(benchmark::State& state) {
  me::ScanColocalizerConfig config;
  config.max_range_m = 60.0;
  runAlign(state, config);
}
BENCHMARK(BM_AlignRange60)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AlignFromGuess(benchmark::State& state) {
  const Case& c = benchCase();
  const me::ScanColocalizer colocalizer(me::ScanColocalizerConfig{});
  const Transform guess = c.T_target_source * me::makeTransformXyzYaw(0.2, -0.2, 0.05, 0.05);
  me::ColocalizationResult r;
  for (auto _ : state) {
    r = colocalizer.align(c.source, c.target, guess);
    benchmark::DoNotOptimize(r);
  }
  state.counters["success"] = r.success;
  errorCounters(state, r.T_target_source);
}
BENCHMARK(BM_AlignFromGuess)->Unit(benchmark::kMillisecond)->UseRealTime();

// --- The baseline: the first implementation's pipeline, PCL throughout. ---
struct BaselineSettings {
  double voxel_m, normal_radius_m, feature_radius_m;
  int iterations, full_iterations;
};

Cloud::Ptr grid(const std::vector<Vec3f>& in, double leaf) {
  Cloud::Ptr raw(new Cloud), out(new Cloud);
  for (const auto& p : in) {
    if (p.allFinite() && p.squaredNorm() <= 60.0f * 60.0f) raw->push_back({p.x(), p.y(), p.z()});
  }
  pcl::VoxelGrid<pcl::PointXYZ> g;
  g.setLeafSize(leaf, leaf, leaf);
  g.setInputCloud(raw);
  g.filter(*out);
  return out;
}

Features::Ptr fpfh(const Cloud::Ptr& cloud, const BaselineSettings& s) {
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(cloud);
  ne.setRadiusSearch(s.normal_radius_m);
  ne.setViewPoint(0.0f, 0.0f, 0.0f);
  ne.compute(*normals);
  Features::Ptr f(new Features);
  pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> est;
  est.setInputCloud(cloud);
  est.setInputNormals(normals);
  est.setRadiusSearch(s.feature_radius_m);
  est.compute(*f);
  return f;
}

void runBaseline(benchmark::State& state, const BaselineSettings& s) {
  const Case& c = benchCase();
  double sac_s = 0.0, rest_s = 0.0;
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  for (auto _ : state) {
    me::ScopedTimer rest(nullptr);
    const Cloud::Ptr src = grid(c.source, s.voxel_m), tgt = grid(c.target, s.voxel_m);
    const Cloud::Ptr src_fine = grid(c.source, 0.4), tgt_fine = grid(c.target, 0.4);
    const Features::Ptr fs = fpfh(src, s), ft = fpfh(tgt, s);
    me::ScopedTimer sac_timer(nullptr);
    std::srand(42);
    pcl::SampleConsensusPrerejective<pcl::PointXYZ, pcl::PointXYZ, pcl::FPFHSignature33> sac;
    sac.setInputSource(src);
    sac.setSourceFeatures(fs);
    sac.setInputTarget(tgt);
    sac.setTargetFeatures(ft);
    sac.setMaximumIterations(s.iterations);
    sac.setNumberOfSamples(3);
    sac.setCorrespondenceRandomness(5);
    sac.setSimilarityThreshold(0.85f);
    sac.setMaxCorrespondenceDistance(0.8);
    sac.setInlierFraction(0.2f);
    Cloud aligned;
    sac.align(aligned);
    sac_s = sac_timer.elapsedS();
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
    gicp.setInputSource(src_fine);
    gicp.setInputTarget(tgt_fine);
    gicp.setMaxCorrespondenceDistance(1.0);
    gicp.setMaximumIterations(60);
    gicp.align(aligned, sac.getFinalTransformation());
    T = gicp.getFinalTransformation();
    rest_s = rest.elapsedS() - sac_s;
  }
  Transform Td = Transform::Identity();
  Td.matrix() = T.cast<double>();
  state.counters["sac_s"] = sac_s;
  state.counters["other_s"] = rest_s;
  state.counters["extrapolated_s"] =
      rest_s + sac_s * static_cast<double>(s.full_iterations) / s.iterations;
  errorCounters(state, Td);
}

void BM_BaselineOriginal(benchmark::State& state) {
  runBaseline(state, {0.4, 1.2, 2.0, 1000, 50000});
}
BENCHMARK(BM_BaselineOriginal)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(1);

void BM_BaselinePrerejectiveCoarse(benchmark::State& state) {
  runBaseline(state, {1.0, 2.0, 3.5, 5000, 5000});
}
BENCHMARK(BM_BaselinePrerejectiveCoarse)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(1);

}  // namespace

BENCHMARK_MAIN();
