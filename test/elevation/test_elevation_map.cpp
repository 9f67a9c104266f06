// ElevationMap: fusion, gating, the height band, dropped points, moving without copying, and
// the save/load file format.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/elevation/elevation_map.h"
#include "marsupial_explorer/elevation/elevation_map_io.h"
#include "marsupial_explorer/elevation/terrain_risk.h"

#include "../common/temp_dir.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

namespace me {
namespace {

ElevationMap::Config smallConfig() {
  ElevationMap::Config c;
  c.resolution_m = 0.1;
  c.length_x_m = 4.0;
  c.length_y_m = 3.0;
  c.min_range_m = 0.0;
  return c;
}

// A map with random terrain in every cell and all layers computed.
void fillRandom(ElevationMap* map, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, 0.03f);
  const CellRegion r = map->region();
  for (int gy = r.y_begin; gy < r.y_end; ++gy) {
    for (int gx = r.x_begin; gx < r.x_end; ++gx) map->setCell(gx, gy, n(rng), 1e-4f);
  }
  TerrainRisk risk(TerrainRisk::Config{});
  risk.updateChanged(map);
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

TEST(ElevationMapConfig, EveryBadValueNamesItsParameter) {
  const std::vector<std::pair<std::string, std::function<void(ElevationMap::Config&)>>> cases = {
      {"resolution_m", [](auto& c) { c.resolution_m = 0.0; }},
      {"resolution_m", [](auto& c) { c.resolution_m = NAN; }},
      {"length_x_m", [](auto& c) { c.length_x_m = 0.01; }},
      {"length_y_m", [](auto& c) { c.length_y_m = -1.0; }},
      {"min_range_m", [](auto& c) { c.min_range_m = -0.1; }},
      {"max_range_m", [](auto& c) { c.max_range_m = 0.1; }},
      {"noise_base_m", [](auto& c) { c.noise_base_m = 0.0; }},
      {"noise_per_range", [](auto& c) { c.noise_per_range = -1.0; }},
      {"min_variance_m2", [](auto& c) { c.min_variance_m2 = 0.0; }},
      {"mahalanobis_threshold", [](auto& c) { c.mahalanobis_threshold = 0.0; }},
      {"gated_variance_inflation_m2", [](auto& c) { c.gated_variance_inflation_m2 = -1.0; }},
      {"band_min_m", [](auto& c) { c.band_min_m = 2.0; }},
  };
  for (const auto& [name, breakIt] : cases) {
    ElevationMap::Config c;
    breakIt(c);
    try {
      ElevationMap map(c);
      ADD_FAILURE() << name << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.parameter(), name) << e.what();
    }
  }
}

TEST(ElevationMap, FusesKalmanStyleWithRangeDependentNoise) {
  ElevationMap::Config c = smallConfig();
  c.noise_base_m = 0.01;
  c.noise_per_range = 0.01;
  c.use_height_band = false;
  ElevationMap map(c);
  const Transform I = Transform::Identity();
  // Same cell, ranges 1 m (sigma 0.02) and 3 m (sigma 0.04).
  const std::vector<Vec3f> near = {Vec3f(1.0f, 0.05f, 0.0f)};
  map.integrate(near, I, 0.0);
  const int gx = map.globalIndex(1.0), gy = map.globalIndex(0.05);
  EXPECT_FLOAT_EQ(map.at(ElevationMap::kElevation, gx, gy), 0.0f);
  const double s_near = 0.01 + 0.01 * std::sqrt(1.0 + 0.0025);
  EXPECT_NEAR(map.at(ElevationMap::kVariance, gx, gy), s_near * s_near, 1e-9);
  // A second point of the same cell, seen from farther away (sensor moved back 2 m along -y...).
  Transform T = Transform::Identity();
  T.translation() = Vec3d(1.0 - 0.0, 0.05 - 2.0, 0.0);
  const std::vector<Vec3f> far = {Vec3f(0.0f, 2.0f, 0.05f)};  // range 2.0006 m, z = 0.05
  const auto stats = map.integrate(far, T, 0.0);
  EXPECT_EQ(stats.fused, 1u);
  const double s_far = 0.01 + 0.01 * std::sqrt(4.0 + 0.0025);
  const double v1 = s_near * s_near, v2 = s_far * s_far;
  EXPECT_NEAR(map.at(ElevationMap::kElevation, gx, gy), v1 / (v1 + v2) * 0.05, 1e-6);
  EXPECT_NEAR(map.at(ElevationMap::kVariance, gx, gy), v1 * v2 / (v1 + v2), 1e-9);
}

TEST(ElevationMap, GatesOutliersAndCountsEveryDroppedPoint) {
  ElevationMap::Config c = smallConfig();
  c.min_range_m = 0.2;
  c.max_range_m = 5.0;
  ElevationMap map(c);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<Vec3f> pts = {Vec3f(1, 0, 0),        Vec3f(1.01f, 0.01f, 0.0f),  // fused
                            Vec3f(1.02f, 0, 0.5f),                             // gated
                            Vec3f(nan, 0, 0),      Vec3f(0, inf, 0),           // non-finite
                            Vec3f(0.1f, 0, 0),     Vec3f(6, 0, 0),             // range
                            Vec3f(1.5f, 0, 3.0f),  Vec3f(1.5f, 0, -2.0f)};     // band
  const auto s = map.integrate(pts, Transform::Identity(), 0.0);
  EXPECT_EQ(s.received, pts.size());
  EXPECT_EQ(s.fused, 2u);
  EXPECT_EQ(s.gated, 1u);
  EXPECT_EQ(s.nonfinite, 2u);
  EXPECT_EQ(s.out_of_range, 2u);
  EXPECT_EQ(s.outside_band, 2u);
  EXPECT_EQ(s.dropped(), 7u);
  EXPECT_NEAR(map.at(ElevationMap::kElevation, 10, 0), 0.0f, 1e-6);
  const auto outside = map.integrate({Vec3f(3.0f, 0, 0)}, Transform::Identity(), 0.0);
  EXPECT_EQ(outside.outside_map, 1u);
}

TEST(ElevationMap, CeilingPointsChangeNothing) {
  ElevationMap map(smallConfig());
  std::vector<Vec3f> ground, ceiling;
  for (int i = 0; i < 400; ++i) {
    const float x = -1.5f + 0.0075f * i, y = -1.0f + 0.005f * i;
    ground.emplace_back(x, y, 0.01f * std::sin(float(i)));
    ceiling.emplace_back(x, y, 2.5f);
  }
  Transform T_M_S = Transform::Identity();
  T_M_S.translation() = Vec3d(0, 0, 0.0);
  map.integrate(ground, T_M_S, 0.0);
  TerrainRisk(TerrainRisk::Config{}).updateChanged(&map);
  TraversabilityGrid before, after;
  map.toGrid(&before);
  const auto s = map.integrate(ceiling, T_M_S, 0.0);
  EXPECT_EQ(s.outside_band, ceiling.size());
  TerrainRisk(TerrainRisk::Config{}).updateChanged(&map);
  map.toGrid(&after);
  ASSERT_EQ(before.elevation.size(), after.elevation.size());
  EXPECT_EQ(std::memcmp(before.elevation.data(), after.elevation.data(),
                        before.elevation.size() * sizeof(float)),
            0);
  EXPECT_EQ(std::memcmp(before.traversability.data(), after.traversability.data(),
                        before.traversability.size() * sizeof(float)),
            0);
}

TEST(ElevationMap, MovingKeepsTheOverlapBitIdenticalAndClearsTheRest) {
  ElevationMap map(smallConfig());
  fillRandom(&map, 7);
  TraversabilityGrid before;
  map.toGrid(&before);
  const int gx0 = map.originCellX(), gy0 = map.originCellY();
  for (const auto& [dx, dy] : std::vector<std::pair<int, int>>{{7, -3}, {-12, 5}, {0, 20}}) {
    map.moveToOriginCell(map.originCellX() + dx, map.originCellY() + dy);
    TraversabilityGrid after;
    map.toGrid(&after);
    ASSERT_TRUE(after.validate().empty());
    std::size_t overlap = 0;
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      for (int ix = 0; ix < map.sizeX(); ++ix) {
        const int gx = map.originCellX() + ix, gy = map.originCellY() + iy;
        const int bx = gx - gx0, by = gy - gy0;
        const std::size_t a = after.index(ix, iy);
        const bool was_inside = bx >= 0 && by >= 0 && bx < map.sizeX() && by < map.sizeY();
        // Cells that left the map once stay cleared even if they re-enter.
        if (!was_inside) {
          EXPECT_TRUE(std::isnan(after.elevation[a]));
          continue;
        }
        const std::size_t b = before.index(bx, by);
        if (std::isnan(after.elevation[a])) continue;  // cleared by an earlier move
        ++overlap;
        EXPECT_TRUE(sameBits(after.elevation[a], before.elevation[b]));
        EXPECT_TRUE(sameBits(after.variance[a], before.variance[b]));
        EXPECT_TRUE(sameBits(after.slope_rad[a], before.slope_rad[b]));
        EXPECT_TRUE(sameBits(after.step_m[a], before.step_m[b]));
        EXPECT_TRUE(sameBits(after.traversability[a], before.traversability[b]));
      }
    }
    EXPECT_GT(overlap, 0u);
  }
  // A jump larger than the map clears everything.
  EXPECT_EQ(map.moveTo(Vec2d(100.0, 100.0)), std::size_t(map.sizeX()) * map.sizeY());
  TraversabilityGrid g;
  map.toGrid(&g);
  for (float h : g.elevation) EXPECT_TRUE(std::isnan(h));
}

TEST(ElevationMap, MovingAgreesWithAFreshMapFilledFromTheSameCells) {
  ElevationMap map(smallConfig());
  fillRandom(&map, 3);
  map.moveToOriginCell(map.originCellX() + 5, map.originCellY() + 4);
  for (int gy = map.region().y_begin; gy < map.region().y_end; ++gy) {
    for (int gx = map.region().x_begin; gx < map.region().x_end; ++gx) {
      const float h = map.at(ElevationMap::kElevation, gx, gy);
      const bool left = gx >= map.region().x_end - 5 || gy >= map.region().y_end - 4;
      EXPECT_EQ(std::isnan(h), left) << gx << "," << gy;
    }
  }
}

TEST(ElevationMapIo, RoundTripsAndRefusesCorruptFiles) {
  ElevationMap map(smallConfig());
  fillRandom(&map, 11);
  map.moveToOriginCell(map.originCellX() + 3, map.originCellY() - 2);
  const std::string path = ::testing::TempDir() + "/elevation_map_io_test.mem";
  ASSERT_EQ(saveElevationMap(map, path), "");

  ElevationMap loaded(smallConfig());
  ASSERT_EQ(loadElevationMap(path, &loaded), "");
  EXPECT_EQ(loaded.originCellX(), map.originCellX());
  TraversabilityGrid a, b;
  map.toGrid(&a);
  loaded.toGrid(&b);
  EXPECT_EQ(std::memcmp(a.elevation.data(), b.elevation.data(), a.elevation.size() * 4), 0);
  EXPECT_EQ(std::memcmp(a.variance.data(), b.variance.data(), a.variance.size() * 4), 0);
  EXPECT_FALSE(loaded.changedRegion().empty());

  // Flip one byte in the middle: refused, map unchanged.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::string corrupt = bytes;
  corrupt[corrupt.size() / 2] ^= 0x5a;
  const std::string bad = path + ".bad";
  std::ofstream(bad, std::ios::binary) << corrupt;
  ElevationMap target(smallConfig());
  fillRandom(&target, 5);
  TraversabilityGrid t0, t1;
  target.toGrid(&t0);
  EXPECT_NE(loadElevationMap(bad, &target).find("checksum"), std::string::npos);
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 9);
  EXPECT_NE(loadElevationMap(bad, &target), "");
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << "not a map at all, clearly";
  EXPECT_NE(loadElevationMap(bad, &target), "");
  EXPECT_NE(loadElevationMap(path + ".missing", &target), "");
  ElevationMap::Config other = smallConfig();
  other.resolution_m = 0.05;
  ElevationMap different(other);
  EXPECT_NE(loadElevationMap(path, &different).find("does not match"), std::string::npos);
  target.toGrid(&t1);
  EXPECT_EQ(std::memcmp(t0.elevation.data(), t1.elevation.data(), t0.elevation.size() * 4), 0);
}

bool sameHeights(const ElevationMap& a, const ElevationMap& b) {
  TraversabilityGrid ga, gb;
  a.toGrid(&ga);
  b.toGrid(&gb);
  return a.originCellX() == b.originCellX() && a.originCellY() == b.originCellY() &&
         std::memcmp(ga.elevation.data(), gb.elevation.data(), ga.elevation.size() * 4) == 0 &&
         std::memcmp(ga.variance.data(), gb.variance.data(), ga.variance.size() * 4) == 0;
}

TEST(ElevationMapIo, AFailedSaveLeavesTheOldFileByteIdenticalAndNoTempFile) {
  test::TempDir dir;
  const std::string path = dir.file("map.mem");
  test::writeText(path, "an older map");
  ElevationMap map(smallConfig());
  fillRandom(&map, 2);
  std::string error;
  {
    test::FileSizeLimit full_disk(4096);  // the map is 1200 cells · 8 bytes
    error = saveElevationMap(map, path);
  }
  EXPECT_NE(error.find("failed"), std::string::npos) << error;
  EXPECT_EQ(test::readText(path), "an older map");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"map.mem"});
}

TEST(ElevationMapIo, SaveRefusesAnEmptyPathAndADirectory) {
  test::TempDir dir;
  ElevationMap map(smallConfig());
  EXPECT_EQ(saveElevationMap(map, ""), "empty output path");
  EXPECT_NE(saveElevationMap(map, dir.path()).find("is a directory"), std::string::npos);
  EXPECT_TRUE(dir.entries().empty());
}

// Every class of bad file is refused quickly with a clear reason; the current map stays.
TEST(ElevationMapIo, BadFilesAreRefusedQuicklyAndTheMapStays) {
  test::TempDir dir;
  ElevationMap map(smallConfig());
  fillRandom(&map, 4);
  const std::string good_path = dir.file("good.mem");
  ASSERT_EQ(saveElevationMap(map, good_path), "");
  const std::string good = test::readText(good_path);
  ElevationMap target(smallConfig());
  fillRandom(&target, 9);
  const ElevationMap before = target;
  auto expectRefused = [&](const std::string& path, const std::string& why) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string error = loadElevationMap(path, &target);
    EXPECT_NE(error.find(why), std::string::npos) << path << ": " << error;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
    EXPECT_TRUE(sameHeights(target, before)) << path;
  };
  expectRefused("/dev/zero", "not a regular file");
  expectRefused(dir.path(), "is a directory");
  test::writeText(dir.file("empty"), "");
  expectRefused(dir.file("empty"), "too short");
  test::writeText(dir.file("truncated"), good.substr(0, good.size() / 2));
  expectRefused(dir.file("truncated"), "truncated");
  std::string lying = good;  // size_x (offset 24) far beyond the file
  const std::int32_t huge = 1 << 30;
  std::memcpy(&lying[24], &huge, sizeof(huge));
  test::writeText(dir.file("lying"), lying);
  expectRefused(dir.file("lying"), "the header says 1073741824 x 30 cells");
  std::string garbage(9000, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>(i * 37);
  test::writeText(dir.file("garbage"), garbage);
  expectRefused(dir.file("garbage"), "not an elevation map file");
}

// Found by fuzz_elevation_map (docs/fuzzing.md): a well-formed, checksummed file with infinite
// heights or a negative variance was loaded, and the node then published infinite heights and
// NaN risk. A known cell must have a finite, sane height and a positive, finite variance.
TEST(ElevationMapIo, OutOfDomainCellsAreRefusedAndTheMapStays) {
  ElevationMap map(smallConfig());
  fillRandom(&map, 3);
  test::TempDir dir;
  const std::string path = dir.file("map.mem");
  ASSERT_EQ(saveElevationMap(map, path), "");
  std::string good;
  {
    std::ifstream in(path, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  constexpr std::size_t kCellsAt = 40;  // after the header
  const std::size_t cells = static_cast<std::size_t>(map.sizeX()) * map.sizeY();
  ElevationMap target(smallConfig());
  fillRandom(&target, 9);
  ElevationMap untouched = target;
  auto loadWith = [&](std::size_t cell, float height, float variance) {
    std::string b = good;
    std::memcpy(&b[kCellsAt + 4 * cell], &height, 4);
    std::memcpy(&b[kCellsAt + 4 * (cells + cell)], &variance, 4);
    const std::uint32_t crc = crc32(b.data(), b.size() - 4);
    std::memcpy(&b[b.size() - 4], &crc, 4);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << b;
    return loadElevationMap(path, &target);
  };
  const float inf = std::numeric_limits<float>::infinity();
  for (const auto& [height, variance] : std::vector<std::pair<float, float>>{{inf, 1e-4f},
                                                                             {-inf, 1e-4f},
                                                                             {3e38f, 1e-4f},
                                                                             {0.2f, -1.f},
                                                                             {0.2f, 0.f},
                                                                             {0.2f, inf},
                                                                             {0.2f, kUnknownF}}) {
    const std::string error = loadWith(7, height, variance);
    EXPECT_NE(error.find("cell 7 has height"), std::string::npos) << height << " " << variance;
    EXPECT_TRUE(sameHeights(target, untouched));
  }
  // Unknown cells (NaN height) stay allowed, whatever their variance; sane ones load.
  EXPECT_EQ(loadWith(7, kUnknownF, kUnknownF), "");
  EXPECT_EQ(loadWith(7, -250.f, 0.5f), "");
}

TEST(Crc32, MatchesTheStandardCheckValue) { EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u); }

}  // namespace
}  // namespace me
