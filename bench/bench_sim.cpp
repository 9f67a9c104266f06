// One full OS1-64 scan (64 × 1024) and one 640 × 480 RGB-D frame in stairs_gallery: the
// uniform-grid ray caster against the naive baseline that tests every primitive per ray, in the
// same run. Run: bench_sim --benchmark_repetitions=3 (Release, one core).
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/sim/lidar_model.h"
#include "marsupial_explorer/sim/rgbd_model.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"

#include <benchmark/benchmark.h>

#include <string>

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

void BM_LidarScan_Grid(benchmark::State& s) { lidarScan(s, false); }
void BM_LidarScan_NaiveBaseline(benchmark::State& s) { lidarScan(s, true); }
void BM_RgbdFrame_Grid(benchmark::State& s) { rgbdFrame(s, false); }
void BM_RgbdFrame_NaiveBaseline(benchmark::State& s) { rgbdFrame(s, true); }

BENCHMARK(BM_LidarScan_Grid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LidarScan_NaiveBaseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdFrame_Grid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RgbdFrame_NaiveBaseline)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
