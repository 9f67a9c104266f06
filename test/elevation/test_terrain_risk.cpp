// TerrainRisk on analytic terrains at several resolutions: a tilted plane, Gaussian roughness,
// a step; the T^g arithmetic of paper eq. 1 with its hard limits; unknown cells; and the fast
// (summed-area / running min-max, changed region only) layers against the naive loops.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/elevation/terrain_risk.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

namespace me {
namespace {

constexpr double kDeg = M_PI / 180.0;

ElevationMap::Config mapConfig(double res) {
  ElevationMap::Config c;
  c.resolution_m = res;
  c.length_x_m = 3.0;
  c.length_y_m = 3.0;
  return c;
}

// Sets every cell of the map to f(cell centre).
void fill(ElevationMap* map, const std::function<double(double, double)>& f) {
  const CellRegion r = map->region();
  const double res = map->resolution();
  for (int gy = r.y_begin; gy < r.y_end; ++gy) {
    for (int gx = r.x_begin; gx < r.x_end; ++gx) {
      map->setCell(gx, gy, static_cast<float>(f((gx + 0.5) * res, (gy + 0.5) * res)), 1e-4f);
    }
  }
}

// Cells at least `margin` cells from the map border.
template <typename F>
void forInterior(const ElevationMap& map, int margin, F&& f) {
  const CellRegion r = map.region();
  for (int gy = r.y_begin + margin; gy < r.y_end - margin; ++gy) {
    for (int gx = r.x_begin + margin; gx < r.x_end - margin; ++gx) f(gx, gy);
  }
}

class TerrainRiskAtResolution : public ::testing::TestWithParam<double> {
 protected:
  double res() const { return GetParam(); }
  TerrainRisk::Config config_;
};

TEST_P(TerrainRiskAtResolution, TiltedPlaneHasItsSlope) {
  ElevationMap map(mapConfig(res()));
  const double slope = 10.0 * kDeg, dir = 30.0 * kDeg;
  fill(&map, [&](double x, double y) {
    return std::tan(slope) * (std::cos(dir) * x + std::sin(dir) * y);
  });
  TerrainRisk risk(config_);
  risk.updateChanged(&map);
  const int m = std::max(risk.planeHalfCells(res()), risk.stepHalfCells(res()));
  std::size_t n = 0;
  forInterior(map, m, [&](int gx, int gy) {
    ++n;
    EXPECT_NEAR(map.at(ElevationMap::kSlope, gx, gy), slope, 0.5 * kDeg);
    EXPECT_LT(map.at(ElevationMap::kRoughness, gx, gy), 1e-3);
  });
  EXPECT_GT(n, 100u);
  // On the border the window is clipped (to about half) but the fit stays exact.
  const CellRegion r = map.region();
  const int mid_y = (r.y_begin + r.y_end) / 2;
  EXPECT_NEAR(map.at(ElevationMap::kSlope, r.x_begin, mid_y), slope, 0.5 * kDeg);
}

TEST_P(TerrainRiskAtResolution, GaussianRoughnessIsRecovered) {
  ElevationMap map(mapConfig(res()));
  const double sigma = 0.02;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, sigma);
  fill(&map, [&](double, double) { return noise(rng); });
  TerrainRisk risk(config_);
  risk.updateChanged(&map);
  std::vector<double> r;
  forInterior(map, risk.planeHalfCells(res()),
              [&](int gx, int gy) { r.push_back(map.at(ElevationMap::kRoughness, gx, gy)); });
  ASSERT_FALSE(r.empty());
  std::sort(r.begin(), r.end());
  EXPECT_NEAR(r[r.size() / 2], sigma, 0.2 * sigma);
  const auto within = std::count_if(r.begin(), r.end(),
                                    [&](double v) { return std::abs(v - sigma) <= 0.2 * sigma; });
  EXPECT_GE(double(within) / r.size(), 0.95);
}

TEST_P(TerrainRiskAtResolution, StepIsSeenAtTheEdgeOnly) {
  ElevationMap map(mapConfig(res()));
  fill(&map, [](double x, double) { return x >= 0.0 ? 0.2 : 0.0; });
  TerrainRisk risk(config_);
  risk.updateChanged(&map);
  const int edge = 0;  // the first cell with x >= 0
  const int window = 2 * risk.stepHalfCells(res()) + 1;
  for (int gy = map.region().y_begin + window; gy < map.region().y_end - window; ++gy) {
    EXPECT_GE(map.at(ElevationMap::kStep, edge, gy), 0.18f);
    EXPECT_GE(map.at(ElevationMap::kStep, edge - 1, gy), 0.18f);
    EXPECT_LT(map.at(ElevationMap::kStep, edge + window, gy), 0.02f);
    EXPECT_LT(map.at(ElevationMap::kStep, edge - 1 - window, gy), 0.02f);
    EXPECT_EQ(map.at(ElevationMap::kTraversability, edge, gy), 0.0f);  // 0.2 m > h_crit
    EXPECT_NEAR(map.at(ElevationMap::kTraversability, edge + window + 4, gy), 1.0f, 1e-3);
  }
}

TEST_P(TerrainRiskAtResolution, FastLayersEqualTheNaiveLoops) {
  ElevationMap fast(mapConfig(res()));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  fill(&fast, [&](double x, double y) {
    return 0.1 * std::sin(3 * x) * std::cos(2 * y) + 0.01 * u(rng) + (x > 0.5 ? 0.08 : 0.0);
  });
  // Punch unknown holes.
  const CellRegion r = fast.region();
  for (int k = 0; k < 200; ++k) {
    const int gx = r.x_begin + int(u(rng) * (r.x_end - r.x_begin));
    const int gy = r.y_begin + int(u(rng) * (r.y_end - r.y_begin));
    fast.setCell(gx, gy, kUnknownF, kUnknownF);
  }
  ElevationMap naive = fast;
  TerrainRisk risk(config_);
  risk.updateChanged(&fast);
  updateTerrainRiskNaive(risk, &naive, naive.region());
  std::size_t known = 0;
  for (int gy = r.y_begin; gy < r.y_end; ++gy) {
    for (int gx = r.x_begin; gx < r.x_end; ++gx) {
      for (auto layer : {ElevationMap::kSlope, ElevationMap::kRoughness, ElevationMap::kStep,
                         ElevationMap::kRisk, ElevationMap::kTraversability}) {
        const float a = fast.at(layer, gx, gy), b = naive.at(layer, gx, gy);
        ASSERT_EQ(std::isnan(a), std::isnan(b)) << "layer " << layer << " at " << gx << "," << gy;
        if (!std::isnan(a)) EXPECT_NEAR(a, b, 2e-5) << "layer " << layer;
      }
      known += !std::isnan(fast.at(ElevationMap::kTraversability, gx, gy));
    }
  }
  EXPECT_GT(known, r.cellCount() / 2);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, TerrainRiskAtResolution,
                         ::testing::Values(0.02, 0.03, 0.04, 0.05));

TEST(TerrainRisk, IncrementalUpdateEqualsAFullUpdate) {
  ElevationMap a(mapConfig(0.04));
  fill(&a, [](double x, double y) { return 0.05 * std::sin(4 * x + y); });
  TerrainRisk risk(TerrainRisk::Config{});
  risk.updateChanged(&a);
  // Change a small patch: only the changed region (plus the windows) is recomputed.
  for (int gy = 3; gy < 7; ++gy) {
    for (int gx = -2; gx < 4; ++gx) a.setCell(gx, gy, 0.3f, 1e-4f);
  }
  const std::size_t written = risk.updateChanged(&a);
  const int h = risk.reachCells(0.04);
  EXPECT_EQ(written, std::size_t(6 + 2 * h) * (4 + 2 * h));
  ElevationMap b = a;
  risk.updateAll(&b);
  forInterior(a, 0, [&](int gx, int gy) {
    for (auto layer : {ElevationMap::kSlope, ElevationMap::kStep, ElevationMap::kTraversability}) {
      const float va = a.at(layer, gx, gy), vb = b.at(layer, gx, gy);
      ASSERT_EQ(std::isnan(va), std::isnan(vb));
      if (!std::isnan(va)) ASSERT_NEAR(va, vb, 1e-5);
    }
  });
}

TEST(TerrainRisk, TraversabilityArithmeticAndHardLimits) {
  TerrainRisk::Config c;
  c.s_crit_rad = 0.4;
  c.r_crit_m = 0.05;
  c.h_crit_m = 0.1;
  c.w_s = 0.5;
  c.w_r = 0.2;
  c.w_h = 0.3;
  TerrainRisk risk(c);
  TerrainTerms t{0.2f, 0.01f, 0.05f};
  risk.combine(&t);
  const double R = 0.5 * 0.5 + 0.2 * 0.2 + 0.3 * 0.5;
  EXPECT_NEAR(t.risk, R, 1e-6);
  EXPECT_NEAR(t.traversability, 1.0 - R, 1e-6);
  TerrainTerms flat{0.f, 0.f, 0.f};
  risk.combine(&flat);
  EXPECT_EQ(flat.traversability, 1.0f);
  TerrainTerms at_limit{0.4f, 0.05f, 0.1f};  // each term exactly critical: R = 1, T^g = 0
  risk.combine(&at_limit);
  EXPECT_NEAR(at_limit.traversability, 0.0f, 1e-6);
  for (TerrainTerms past : {TerrainTerms{0.41f, 0.f, 0.f}, TerrainTerms{0.f, 0.051f, 0.f},
                            TerrainTerms{0.f, 0.f, 0.11f}}) {
    risk.combine(&past);  // one term past its limit, R well below 1: still T^g = 0
    EXPECT_LT(past.risk, 0.6f);
    EXPECT_EQ(past.traversability, 0.0f);
  }
  TerrainTerms unknown{kUnknownF, 0.f, 0.f};
  risk.combine(&unknown);
  EXPECT_TRUE(std::isnan(unknown.traversability));
  EXPECT_TRUE(std::isnan(unknown.risk));
}

TEST(TerrainRisk, CellsWithTooFewKnownNeighboursStayUnknown) {
  ElevationMap map(mapConfig(0.04));
  map.setCell(0, 0, 0.0f, 1e-4f);                                     // isolated
  for (int gx = 10; gx < 30; ++gx) map.setCell(gx, 10, 0.0f, 1e-4f);  // one row: collinear
  TerrainRisk::Config c;
  c.min_known_fraction = 0.05;  // enough cells in the row's windows: only the geometry fails
  TerrainRisk risk(c);
  risk.updateChanged(&map);
  EXPECT_TRUE(std::isnan(map.at(ElevationMap::kTraversability, 0, 0)));
  EXPECT_TRUE(std::isnan(map.at(ElevationMap::kTraversability, 20, 10)));
  EXPECT_TRUE(std::isnan(map.at(ElevationMap::kSlope, 20, 10)));
  EXPECT_TRUE(std::isnan(map.at(ElevationMap::kTraversability, 5, 5)));  // no height at all
}

TEST(TerrainRiskConfig, BadValuesNameTheirParameter) {
  const std::vector<std::pair<std::string, std::function<void(TerrainRisk::Config&)>>> cases = {
      {"plane_window_m", [](auto& c) { c.plane_window_m = 0; }},
      {"step_window_m", [](auto& c) { c.step_window_m = -1; }},
      {"min_known_fraction", [](auto& c) { c.min_known_fraction = 1.5; }},
      {"min_spread_cells2", [](auto& c) { c.min_spread_cells2 = 0; }},
      {"s_crit_rad", [](auto& c) { c.s_crit_rad = 0; }},
      {"r_crit_m", [](auto& c) { c.r_crit_m = NAN; }},
      {"h_crit_m", [](auto& c) { c.h_crit_m = -0.1; }},
      {"w_s", [](auto& c) { c.w_s = -0.1; }},
      {"w_s + w_r + w_h", [](auto& c) { c.w_h = 0.5; }},
  };
  for (const auto& [name, breakIt] : cases) {
    TerrainRisk::Config c;
    breakIt(c);
    try {
      TerrainRisk r(c);
      ADD_FAILURE() << name << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.parameter(), name) << e.what();
    }
  }
}

}  // namespace
}  // namespace me
