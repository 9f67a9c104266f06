// Layer geometry, traversability fusion, queries against brute force, mirror, mesh, clearing.
#include "analytic_world.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/tsdf/map_queries.h"
#include "marsupial_explorer/tsdf/tsdf_integrator.h"
#include "marsupial_explorer/tsdf/tsdf_mesh.h"
#include "marsupial_explorer/tsdf/tsdf_mirror.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <stdexcept>
#include <tuple>

namespace me {
namespace {

/// A plane world (cylinder far away) seen from above, T^s set per point.
struct PlaneScan {
  test::CylinderOnPlane world;
  test::LidarModel lidar;
  Transform T_W_S = makeTransformXyzYaw(0.0, 0.0, 1.0, 0.0);
  PlaneScan() {
    world.center = Vec2d(100, 100);
    lidar.rows = 32;
    lidar.cols = 512;
    lidar.min_elevation_rad = -0.9;
    lidar.max_elevation_rad = -0.2;
  }
  RangeImage image(float trav) const {
    RangeImage::Config rc;
    rc.max_range_m = 5.f;
    rc.clearing_range_m = 5.f;
    RangeImage im(lidar.geometry(), rc);
    const auto pts = test::simulateScan(world, T_W_S, lidar);
    im.build(pts, std::vector<float>(pts.size(), trav));
    return im;
  }
};

TsdfIntegratorConfig integratorConfig(const std::string& method = "projective") {
  TsdfIntegratorConfig c;
  c.truncation_distance_m = 0.3f;
  c.method = method;
  return c;
}

TEST(TsdfLayer, IndexingIsConsistentForNegativeCoordinates) {
  for (int n : {8, 16}) {
    Layer layer(Layer::Config{0.1, n});
    const Vec3i g = layer.voxelIndex(Vec3d(-0.05, -1.23, 2.01));
    EXPECT_EQ(g, Vec3i(-1, -13, 20));
    const Vec3i b = layer.blockOfVoxel(g);
    EXPECT_EQ(layer.globalIndex(b, layer.linearOfVoxel(g)), g);
    layer.allocateBlock(b);
    EXPECT_NE(layer.voxelAt(Vec3d(-0.05, -1.23, 2.01)), nullptr);
    EXPECT_EQ(layer.voxelAt(Vec3d(50, 50, 50)), nullptr);
    const double per_voxel =
        static_cast<double>(layer.memoryBytes()) / static_cast<double>(layer.voxelCount());
    EXPECT_LT(per_voxel, 16.0 + 250.0 / layer.voxelsPerBlock() + 1.0);
  }
  EXPECT_EQ(sizeof(TsdfVoxel), 16u);
  EXPECT_THROW(Layer(Layer::Config{0.1, 12}), ConfigError);
  EXPECT_THROW(Layer(Layer::Config{0.1, 32}), ConfigError);
  EXPECT_THROW(Layer(Layer::Config{0.0, 8}), ConfigError);
}

TEST(TsdfLayer, FlatIndexAgreesWithTheBlockMapUnderInsertsAndRemovals) {
  // Random inserts and removals in a small box (long probe runs, wrap-around, backward shifts),
  // checked against the owning map after every step; copies and moves keep a usable index.
  Layer layer(Layer::Config{0.1, 8});
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> c(-6, 6);
  std::map<std::tuple<int, int, int>, Block*> truth;
  for (int step = 0; step < 6000; ++step) {
    const Vec3i b(c(rng), c(rng), c(rng) / 3);
    const auto key = std::make_tuple(b.x(), b.y(), b.z());
    if (rng() % 3 == 0) {
      EXPECT_EQ(layer.removeBlock(b), truth.erase(key) > 0);
    } else {
      Block& blk = layer.allocateBlock(b);
      if (truth.count(key)) {
        EXPECT_EQ(truth[key], &blk);
      }
      truth[key] = &blk;
      blk.voxel(0).distance = static_cast<float>(b.x() + 100 * b.y() + 10000 * b.z());
    }
    if (step % 97 == 0 || step > 5900) {
      ASSERT_EQ(layer.blockCount(), truth.size());
      for (int x = -6; x <= 6; ++x) {
        for (int y = -6; y <= 6; ++y) {
          for (int z = -2; z <= 2; ++z) {
            const auto it = truth.find(std::make_tuple(x, y, z));
            const Block* got = layer.block(Vec3i(x, y, z));
            ASSERT_EQ(got, it == truth.end() ? nullptr : it->second) << x << " " << y << " " << z;
            if (got) {
              EXPECT_EQ(layer.blockVoxels(Vec3i(x, y, z)), got->data());
              EXPECT_EQ(layer.voxel(Vec3i(8 * x, 8 * y, 8 * z)), &got->voxel(0));
            }
          }
        }
      }
    }
  }
  const Layer copy(layer);
  EXPECT_TRUE(copy == layer);
  for (const auto& kv : truth) {
    const Vec3i b(std::get<0>(kv.first), std::get<1>(kv.first), std::get<2>(kv.first));
    ASSERT_NE(copy.block(b), nullptr);
    EXPECT_NE(copy.block(b), kv.second);  // its own blocks
  }
  Layer moved(std::move(layer));
  EXPECT_TRUE(moved == copy);
  EXPECT_EQ(layer.blockCount(), 0u);  // NOLINT(bugprone-use-after-move): left empty and usable
  EXPECT_EQ(layer.block(Vec3i(0, 0, 0)), nullptr);
  layer.allocateBlock(Vec3i(1, 2, 3));
  EXPECT_NE(layer.block(Vec3i(1, 2, 3)), nullptr);
  moved.clear();
  EXPECT_EQ(moved.block(Vec3i(1, 2, 0)), nullptr);
  // Assigning a block of another size would move its storage: refused.
  Block small(Vec3i(0, 0, 0), 8), big(Vec3i(0, 0, 0), 16);
  EXPECT_THROW(small = big, std::invalid_argument);
}

TEST(TsdfIntegrator, RejectsBadConfig) {
  Layer layer(Layer::Config{0.1, 8});
  TsdfIntegratorConfig c;
  c.truncation_distance_m = 0.05f;  // below the voxel size
  EXPECT_THROW(makeTsdfIntegrator(c, &layer), ConfigError);
  c = TsdfIntegratorConfig();
  c.method = "magic";
  EXPECT_THROW(makeTsdfIntegrator(c, &layer), ConfigError);
}

class TraversabilityFusion : public ::testing::TestWithParam<std::string> {};

TEST_P(TraversabilityFusion, WeightedMeanOnlyInOccupiedVoxelsAndNanLeavesIt) {
  const PlaneScan scan;
  Layer layer(Layer::Config{0.1, 8});
  auto integrator = makeTsdfIntegrator(integratorConfig(GetParam()), &layer);
  integrator->integrate(scan.T_W_S, scan.image(0.2f));
  integrator->integrate(scan.T_W_S, scan.image(0.8f));
  MapQueries q(layer, MapQueries::Config{});
  std::size_t occupied_with_trav = 0;
  std::vector<std::pair<Vec3i, float>> before;
  for (const auto& kv : layer.blocks()) {
    for (std::size_t i = 0; i < kv.second->voxelCount(); ++i) {
      const TsdfVoxel& v = kv.second->voxel(i);
      const VoxelState s = q.state(&v);
      if (s != VoxelState::kOccupied) {
        EXPECT_EQ(v.traversability_weight, 0.f);  // free voxels never carry T^s
        EXPECT_TRUE(std::isnan(v.traversability));
      } else if (v.traversability_weight > 0.f) {
        ++occupied_with_trav;
        EXPECT_NEAR(v.traversability, 0.5f, 1e-4f);
        before.emplace_back(layer.globalIndex(kv.first, i), v.traversability);
      }
    }
  }
  EXPECT_GT(occupied_with_trav, 500u);
  integrator->integrate(scan.T_W_S, scan.image(kUnknownF));
  for (const auto& [g, t] : before) {
    const TsdfVoxel* v = layer.voxel(g);
    if (q.state(v) == VoxelState::kOccupied) {
      EXPECT_EQ(v->traversability, t);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, TraversabilityFusion,
                         ::testing::Values(std::string("projective"), std::string("ray")));

TEST(TsdfIntegrator, RaysWithoutReturnClearUpToTheClearingRange) {
  Layer layer(Layer::Config{0.1, 8});
  auto integrator = makeTsdfIntegrator(integratorConfig(), &layer);
  RangeImage::Config rc;
  rc.max_range_m = 10.f;
  rc.clearing_range_m = 4.f;
  rc.fill_empty_pixels = false;
  RangeImageGeometry g;
  g.width = 360;
  g.height = 5;
  g.min_elevation_rad = -0.05f;
  g.max_elevation_rad = 0.05f;
  RangeImage image(g, rc);
  image.build({Vec3f(30.f, 0.f, 0.f)}, {});  // a return far beyond max range
  ASSERT_EQ(image.clearCount(), 1u);
  integrator->integrate(Transform::Identity(), image);
  MapQueries q(layer, MapQueries::Config{});
  EXPECT_EQ(q.state(Vec3d(2.0, 0.0, 0.0)), VoxelState::kFree);
  EXPECT_EQ(q.state(Vec3d(3.8, 0.0, 0.0)), VoxelState::kFree);
  EXPECT_EQ(q.state(Vec3d(4.5, 0.0, 0.0)), VoxelState::kUnknown);
  rc.allow_clearing = false;
  RangeImage no_clear(g, rc);
  no_clear.build({Vec3f(30.f, 0.f, 0.f)}, {});
  EXPECT_EQ(no_clear.clearCount() + no_clear.hitCount(), 0u);
}

Layer mappedCylinder(double voxel = 0.1, int voxels_per_side = 8) {
  test::CylinderOnPlane world;
  world.center = Vec2d(3.0, 0.0);
  world.radius = 0.6;
  Layer layer(Layer::Config{voxel, voxels_per_side});
  auto integrator = makeTsdfIntegrator(integratorConfig(), &layer);
  test::LidarModel lidar;
  lidar.rows = 32;
  lidar.cols = 512;
  RangeImage::Config rc;
  rc.max_range_m = 8.f;
  rc.clearing_range_m = 8.f;
  RangeImage image(lidar.geometry(), rc);
  for (int i = 0; i < 3; ++i) {
    const Transform T = makeTransformXyzYaw(0.0, -0.5 + 0.5 * i, 1.0, 0.0);
    const auto pts = test::simulateScan(world, T, lidar);
    std::vector<float> trav(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) trav[k] = 0.3f + 0.05f * (k % 7);
    image.build(pts, trav);
    integrator->integrate(T, image);
  }
  return layer;
}

TEST(MapQueries, FootprintAverageEqualsBruteForce) {
  const Layer layer = mappedCylinder();
  MapQueries q(layer, MapQueries::Config{});
  for (const auto& [x, y, yaw] :
       {std::tuple<double, double, double>{1.5, 0.2, 0.3}, {2.0, -1.0, -0.7}, {3.0, 0.0, 0.0}}) {
    const auto rect = footprintRectangle(x, y, yaw, 1.2, 0.8);
    const Polygon2d poly(rect.begin(), rect.end());
    const double z0 = -0.3, z1 = 0.25;
    const FootprintStats s = q.footprint(poly, z0, z1);
    double sum = 0.0;
    std::size_t n = 0;
    float t_min = 1e9f;
    for (const auto& kv : layer.blocks()) {
      for (std::size_t i = 0; i < kv.second->voxelCount(); ++i) {
        const TsdfVoxel& v = kv.second->voxel(i);
        const Vec3d c = layer.voxelCenter(layer.globalIndex(kv.first, i));
        if (c.z() < z0 || c.z() > z1 || q.state(&v) != VoxelState::kOccupied ||
            !(v.traversability_weight > 0.f)) {
          continue;
        }
        const Vec2d c2 = c.head<2>();
        if (!pointInConvexPolygon(c2, poly.data(), poly.size())) continue;
        sum += v.traversability;
        t_min = std::min(t_min, v.traversability);
        ++n;
      }
    }
    ASSERT_GT(n, 10u);
    EXPECT_NEAR(s.trav_avg, sum / n, 1e-5);
    EXPECT_EQ(s.trav_min, t_min);
    EXPECT_GT(s.cell_count, 0u);
  }
  EXPECT_THROW(q.footprint({Vec2d(0, 0), Vec2d(1, 0)}, 0, 1), std::invalid_argument);
}

TEST(MapQueries, FrustumCountsEqualBruteForceVisibility) {
  const Layer layer = mappedCylinder(0.2);
  MapQueries q(layer, MapQueries::Config{});
  FrustumConfig f;
  f.max_range_m = 6.0;
  f.subsample_m = 0.4;
  const Transform T = makeTransformXyzYaw(0.0, 0.0, 1.0, 0.1);
  const FrustumCounts fast = q.frustum(T, f);
  // Brute force: every sample separately; visible when no nearer sample of its ray is occupied.
  FrustumCounts brute;
  const int steps = static_cast<int>(std::floor(f.max_range_m / f.subsample_m + 1e-9));
  for (const Vec3d& d : MapQueries::frustumDirections(f)) {
    for (int k = 1; k <= steps; ++k) {
      bool occluded = false;
      for (int j = 1; j < k && !occluded; ++j) {
        occluded = q.state(T * (d * (j * f.subsample_m))) == VoxelState::kOccupied;
      }
      if (occluded) continue;
      const VoxelState s = q.state(T * (d * (k * f.subsample_m)));
      ++(s == VoxelState::kOccupied ? brute.occupied
                                    : (s == VoxelState::kFree ? brute.free : brute.unknown));
    }
  }
  EXPECT_EQ(fast.unknown, brute.unknown);
  EXPECT_EQ(fast.free, brute.free);
  EXPECT_EQ(fast.occupied, brute.occupied);
  EXPECT_GT(fast.free, 100u);
  EXPECT_GT(fast.occupied, 10u);
}

/// The frustum count by definition, one sample at a time: sample k of a ray is the voxel
/// floor(o / s_v + k · (R·d) · (subsample / s_v)), the same arithmetic the query uses, and a ray
/// stops after its first occupied sample.
FrustumCounts referenceFrustum(const MapQueries& q, const Transform& T, const FrustumConfig& f) {
  const Layer& layer = q.layer();
  const double inv_vs = 1.0 / layer.voxelSize();
  const Vec3d o = T.translation() * inv_vs;
  const int steps = static_cast<int>(std::floor(f.max_range_m / f.subsample_m + 1e-9));
  FrustumCounts c;
  for (const Vec3d& d : MapQueries::frustumDirections(f)) {
    const Vec3d s = (T.linear() * d) * (f.subsample_m * inv_vs);
    for (int k = 1; k <= steps; ++k) {
      const Vec3d p(o.x() + k * s.x(), o.y() + k * s.y(), o.z() + k * s.z());
      const Vec3i g(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())),
                    static_cast<int>(std::floor(p.z())));
      const VoxelState st = q.state(layer.voxel(g));
      ++(st == VoxelState::kOccupied ? c.occupied : (st == VoxelState::kFree ? c.free : c.unknown));
      if (st == VoxelState::kOccupied) break;
    }
  }
  return c;
}

// Random poses (inside, at the edge of and far from the mapped volume) and frustum shapes, for
// 8³ and 16³ blocks. Frusta with many samples per block box take the dense block grid (and its
// AVX2 index loop where the CPU has it); sparse ones (long range, coarse sub-sampling) take the
// hashed block cache: both must count exactly what the per-sample definition counts.
TEST(MapQueries, FrustumCountsEqualAPerSampleReferenceOnRandomPosesAndShapes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-3.0, 9.0), uy(-4.0, 4.0), uz(-0.5, 2.5),
      uyaw(-M_PI, M_PI), unit(0.0, 1.0);
  std::size_t cases = 0, occupied = 0, free = 0;
  for (const auto& [voxel, n] : {std::pair<double, int>{0.1, 8}, {0.2, 8}, {0.1, 16}}) {
    const Layer layer = mappedCylinder(voxel, n);
    MapQueries q(layer, MapQueries::Config{});
    for (int i = 0; i < 60; ++i) {
      FrustumConfig f;
      f.horizontal_fov_rad = 0.2 + 6.0 * unit(rng);
      f.vertical_fov_rad = 0.2 + 2.5 * unit(rng);
      f.max_range_m = 1.0 + 11.0 * unit(rng);
      // Mostly fine sub-sampling (the dense grid); every fourth coarse (the hashed cache).
      f.subsample_m =
          f.max_range_m * (i % 4 == 3 ? 0.2 + 0.3 * unit(rng) : 0.03 + 0.05 * unit(rng));
      const double far = i % 10 == 9 ? 1e3 : 0.0;  // no block in reach
      const Transform T = makeTransformXyzYaw(ux(rng) + far, uy(rng), uz(rng), uyaw(rng));
      const FrustumCounts fast = q.frustum(T, f);
      const FrustumCounts ref = referenceFrustum(q, T, f);
      ASSERT_EQ(fast.unknown, ref.unknown) << "case " << i << " voxel " << voxel << " n " << n;
      ASSERT_EQ(fast.free, ref.free) << "case " << i << " voxel " << voxel << " n " << n;
      ASSERT_EQ(fast.occupied, ref.occupied) << "case " << i << " voxel " << voxel << " n " << n;
      ++cases;
      occupied += ref.occupied;
      free += ref.free;
    }
  }
  EXPECT_EQ(cases, 180u);
  EXPECT_GT(occupied, 1000u);  // the cases see the map, not only unknown space
  EXPECT_GT(free, 10000u);
}

TEST(MapQueries, CapsuleCollisionAndPointQueries) {
  const Layer layer = mappedCylinder();
  MapQueries::Config qc;
  qc.unknown_is_occupied = false;
  MapQueries q(layer, qc);
  EXPECT_EQ(q.state(Vec3d(1.0, 0.0, 1.0)), VoxelState::kFree);
  // Just below the floor (z = 0.02) where the scans see it. From 1 m height the ±0.39 rad lidar
  // sees the floor only beyond 0.98 / tan(0.39) = 2.4 m: nearer, below it, stays unknown.
  EXPECT_EQ(q.state(Vec3d(3.0, 1.5, -0.05)), VoxelState::kOccupied);
  EXPECT_EQ(q.state(Vec3d(1.0, 0.0, -0.05)), VoxelState::kUnknown);
  EXPECT_EQ(q.state(Vec3d(100.0, 0.0, 1.0)), VoxelState::kUnknown);
  EXPECT_TRUE(std::isnan(q.distance(Vec3d(100.0, 0.0, 1.0))));
  EXPECT_NEAR(q.distance(Vec3d(1.0, 0.0, 0.55)), 0.3f, 1e-4f);  // truncated free space
  EXPECT_FALSE(q.edgeInCollision(Vec3d(0.5, 0.0, 0.8), Vec3d(1.8, 0.0, 0.8), 0.3));
  EXPECT_TRUE(q.edgeInCollision(Vec3d(0.5, 0.0, 0.8), Vec3d(1.8, 0.0, 0.8), 0.9));  // floor
  EXPECT_TRUE(q.edgeInCollision(Vec3d(1.5, 0.0, 0.8), Vec3d(4.0, 0.0, 0.8), 0.1));  // cylinder
  MapQueries strict(layer, MapQueries::Config{});
  EXPECT_TRUE(strict.edgeInCollision(Vec3d(90, 0, 1), Vec3d(91, 0, 1), 0.2));  // unknown
}

TEST(TsdfMirror, EqualsTheSourceAfterAnySequenceOfUpdates) {
  test::CylinderOnPlane world;
  Layer source(Layer::Config{0.2, 8});
  auto integrator = makeTsdfIntegrator(integratorConfig("projective"), &source);
  TsdfMirror mirror(TsdfMirror::Config{source.config()});
  test::LidarModel lidar;
  lidar.rows = 16;
  lidar.cols = 256;
  RangeImage::Config rc;
  rc.max_range_m = 8.f;
  rc.clearing_range_m = 8.f;
  RangeImage image(lidar.geometry(), rc);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::uniform_int_distribution<int> action(0, 9);
  for (int step = 0; step < 25; ++step) {
    const int a = action(rng);
    if (a == 0) {
      source.clear();
      mirror.apply(extractBlocks(&source, true, true));
    } else {
      const Transform T = makeTransformXyzYaw(u(rng), u(rng), 1.0 + 0.1 * u(rng), u(rng));
      image.build(test::simulateScan(world, T, lidar), {});
      integrator->integrate(T, image);
      mirror.apply(extractBlocks(&source, a == 1, true));  // sometimes a full map
    }
    ASSERT_TRUE(mirror.layer() == source) << "step " << step;
  }
  EXPECT_GT(source.blockCount(), 0u);
  // A geometry mismatch is refused and changes nothing.
  VoxelBlockArray bad = extractBlocks(&source, false, false);
  bad.voxels_per_side = 16;
  EXPECT_THROW(mirror.apply(bad), std::runtime_error);
  VoxelBlockArray broken = extractBlocks(&source, true, false);
  ASSERT_FALSE(broken.blocks.empty());
  broken.blocks.back().data.resize(10);
  EXPECT_THROW(mirror.apply(broken), std::runtime_error);
  EXPECT_TRUE(mirror.layer() == source);
}

TEST(TsdfMesh, VerticesLieOnTheSurfaceAndCarryTraversability) {
  const Layer layer = mappedCylinder();
  const TsdfMesh mesh = extractMesh(layer, 1e-4f);
  ASSERT_GT(mesh.triangleCount(), 100u);
  ASSERT_EQ(mesh.colors.size(), mesh.vertices.size());
  test::CylinderOnPlane world;
  world.center = Vec2d(3.0, 0.0);
  world.radius = 0.6;
  std::size_t near = 0, with_trav = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    near += std::fabs(world.signedDistance(mesh.vertices[i].cast<double>())) < 0.1;
    with_trav += !std::isnan(mesh.traversability[i]);
  }
  EXPECT_GT(static_cast<double>(near) / mesh.vertices.size(), 0.95);
  EXPECT_GT(static_cast<double>(with_trav) / mesh.vertices.size(), 0.8);
}

}  // namespace
}  // namespace me
