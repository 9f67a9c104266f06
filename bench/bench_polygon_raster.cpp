// Footprint rasterization: scanline spans vs. the naive per-cell point-in-polygon test over the
// footprint's bounding box (the same cells), at the default 0.04 m Husky footprint.
#include "marsupial_explorer/common/polygon_raster.h"

#include <benchmark/benchmark.h>

#include <random>

namespace {

me::GridGeometry grid() { return me::GridGeometry{me::Vec2d(-5, -5), 0.04, 250, 250}; }

std::vector<std::array<me::Vec2d, 4>> poses() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-4.0, 4.0), yaw(-M_PI, M_PI);
  std::vector<std::array<me::Vec2d, 4>> out;
  for (int i = 0; i < 256; ++i)
    out.push_back(me::footprintRectangle(pos(rng), pos(rng), yaw(rng), 0.99, 0.67));
  return out;
}

void BM_ScanlineFootprint(benchmark::State& state) {
  const auto g = grid();
  const auto ps = poses();
  std::size_t i = 0, cells = 0;
  for (auto _ : state) {
    const auto& p = ps[i++ % ps.size()];
    me::forEachRowSpanInConvexPolygon(g, p.data(), p.size(),
                                      [&](int, int b, int e) { cells += e - b; });
    benchmark::DoNotOptimize(cells);
  }
}
BENCHMARK(BM_ScanlineFootprint);

void BM_NaiveBoundingBoxFootprint(benchmark::State& state) {
  const auto g = grid();
  const auto ps = poses();
  std::size_t i = 0, cells = 0;
  for (auto _ : state) {
    const auto& p = ps[i++ % ps.size()];
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const auto& v : p) {
      x0 = std::min(x0, v.x()), x1 = std::max(x1, v.x());
      y0 = std::min(y0, v.y()), y1 = std::max(y1, v.y());
    }
    const int ix0 = std::max(0, int((x0 - g.origin_m.x()) / g.resolution_m));
    const int ix1 = std::min(g.size_x - 1, int((x1 - g.origin_m.x()) / g.resolution_m));
    const int iy0 = std::max(0, int((y0 - g.origin_m.y()) / g.resolution_m));
    const int iy1 = std::min(g.size_y - 1, int((y1 - g.origin_m.y()) / g.resolution_m));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix)
        cells += me::pointInConvexPolygon(g.cellCenter(ix, iy), p.data(), p.size());
    benchmark::DoNotOptimize(cells);
  }
}
BENCHMARK(BM_NaiveBoundingBoxFootprint);

}  // namespace

BENCHMARK_MAIN();
