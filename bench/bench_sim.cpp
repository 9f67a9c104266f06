// One full OS1-64 scan (64 × 1024) and one 640 × 480 RGB-D frame in stairs_gallery, against the
// naive baseline that tests every primitive per ray, in the same run: the LiDAR through the
// uniform-grid ray caster, the camera through a RayFan (shared origin, primitives culled per
// 16 × 16-pixel tile). The frame's ray casts alone are also timed both ways (per-ray grid walk vs
// the fan). Run: bench_sim --benchmark_repetitions=3 (Release, one core).
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/ray_fan.h"
#include "marsupial_explorer/sim/rgbd_model.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

const me::World& world(bool naive) {
  static const auto load = [](bool n) {
    me::WorldConfig c;
    c.naive_raycast = n;
    return me::World::fromYamlFile(
        std::string(ME_SOURCE_DIR) + "/config/worlds/stairs_gallery.yaml", c);
  };
  static const me::World grid = load(false), naive_world = load(true);
  return naive ? naive_world : grid;
}

// The robot in the main tunnel at x = 22 m looking at the stairs, on the floor.
me::Transform T_W_B() { return me::makeTransformXyzYaw(22.0, 0.0, 0.0, 0.0); }

void lidarScan(benchmark::State& state, bool naive) {
  const me::LidarModel lidar;
  const me::Transform T_W_L = T_W_B() * me::RobotModel::husky().T_B_L();
  std::uint64_t seed = 1;
  std::size_t valid = 0;
  for (auto _ : state) {
    const me::LidarScan s = lidar.scan(world(naive), T_W_L, seed++);
    valid = s.validCount();
    benchmark::DoNotOptimize(valid);
  }
  state.counters["valid_points"] = static_cast<double>(valid);
  state.counters["primitives"] = static_cast<double>(world(naive).primitives().size());
}

void rgbdFrame(benchmark::State& state, bool naive) {
  const me::RgbdModel camera;
  const me::Transform T_W_C = T_W_B() * me::RobotModel::husky().T_B_C();
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const me::RgbdFrame f = camera.render(world(naive), T_W_C, seed++);
    benchmark::DoNotOptimize(f.depth_mm.data());
  }
}

// The 307,200 ray casts of the frame only (no shading): one World::raycast per pixel through the
// grid, or the fan with the renderer's 16 × 16 tiles.
void rgbdRays(benchmark::State& state, bool fan_cast) {
  const me::RgbdModel camera;
  const me::CameraIntrinsics& K = camera.intrinsics();
  const me::Transform T_W_C = T_W_B() * me::RobotModel::husky().T_B_C();
  const me::Mat3d R = T_W_C.linear();
  const me::Vec3d o = T_W_C.translation();
  const me::World& w = world(false);
  constexpr int kTile = 16;
  std::size_t hits = 0;
  for (auto _ : state) {
    hits = 0;
    const me::RayFan fan(w, o, 8.0);
    std::vector<std::uint32_t> cand;
    for (int v0 = 0; v0 < K.height; v0 += kTile) {
      for (int u0 = 0; u0 < K.width; u0 += kTile) {
        const int u1 = std::min(u0 + kTile, K.width) - 1, v1 = std::min(v0 + kTile, K.height) - 1;
        if (fan_cast) {
          const double x_lo = (u0 - 0.5 - K.cx) / K.fx, x_hi = (u1 + 0.5 - K.cx) / K.fx;
          const double y_lo = (v0 - 0.5 - K.cy) / K.fy, y_hi = (v1 + 0.5 - K.cy) / K.fy;
          const me::Vec3d n_C[4] = {me::Vec3d(1, 0, -x_lo), me::Vec3d(-1, 0, x_hi),
                                    me::Vec3d(0, 1, -y_lo), me::Vec3d(0, -1, y_hi)};
          me::RayFan::Plane planes[4];
          for (int i = 0; i < 4; ++i) planes[i].n_W = (R * n_C[i]).normalized();
          fan.cull(planes, 4, nullptr, &cand);
        }
        for (int v = v0; v <= v1; ++v) {
          for (int u = u0; u <= u1; ++u) {
            const me::Vec3d d =
                R * me::Vec3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0).normalized();
            const auto hit = fan_cast ? fan.cast(d, cand) : w.raycast(o, d, 8.0);
            hits += hit ? 1 : 0;
          }
        }
      }
    }
    benchmark::DoNotOptimize(hits);
  }
  state.counters["hits"] = static_cast<double>(hits);
}

void BM_LidarScan_Grid(benchmark::State& s) { lidarScan(s, false); }
void BM_LidarScan_NaiveBaseline(benchmark::State& s) { lidarScan(s, true); }
void BM_RgbdFrame_Grid(benchmark::State& s) { rgbdFrame(s, false); }
void BM_RgbdFrame_NaiveBaseline(benchmark::State& s) { rgbdFrame(s, true); }

void BM_RgbdRays_GridPerRay(benchmark::State& s) { rgbdRays(s, false); }
void BM_RgbdRays_Fan(benchmark::State& s) { rgbdRays(s, true); }

BENCHMARK(BM_LidarScan_Grid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LidarScan_NaiveBaseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdFrame_Grid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdFrame_NaiveBaseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdRays_GridPerRay)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdRays_Fan)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
