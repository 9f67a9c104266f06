// WorldGenerator: determinism, and every family's worlds against their ground truth (the Husky's
// Reachability from the start, computed here again from the written file).
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <tuple>

namespace me {
namespace {

TEST(WorldGenerator, SameSeedSameBytes) {
  const WorldGenerator g;
  const WorldGenerator::Result a = g.generate(1000, WorldFamily::kPit);
  const WorldGenerator::Result b = g.generate(1000, WorldFamily::kPit);
  EXPECT_EQ(a.yaml, b.yaml);
  EXPECT_EQ(toYaml(a.info), toYaml(b.info));
  EXPECT_NE(a.yaml, g.generate(1001, WorldFamily::kPit).yaml);
}

TEST(WorldGenerator, FamilyNames) {
  for (const std::string& name : familyNames()) {
    const auto f = familyFromName(name);
    ASSERT_TRUE(f.has_value()) << name;
    if (name != "any") {
      EXPECT_EQ(familyName(*f), name);
    }
  }
  EXPECT_EQ(familyFromName("any"), WorldFamily::kMixed);
  EXPECT_FALSE(familyFromName("cliff").has_value());
  // Mixed picks concrete families, and more than one over a dozen seeds.
  std::set<WorldFamily> seen;
  for (std::uint32_t s = 1000; s < 1012; ++s) {
    const WorldFamily f = WorldGenerator::concreteFamily(s, WorldFamily::kMixed);
    EXPECT_NE(f, WorldFamily::kMixed);
    seen.insert(f);
  }
  EXPECT_GE(seen.size(), 3u);
  EXPECT_EQ(WorldGenerator::concreteFamily(5, WorldFamily::kShaft), WorldFamily::kShaft);
}

TEST(WorldGenerator, ConfigIsValidated) {
  WorldGenerator::Config c;
  c.max_attempts = 0;
  EXPECT_THROW(WorldGenerator{c}, ConfigError);
  c = WorldGenerator::Config();
  c.barrier_tolerance_m = 0.0;
  EXPECT_THROW(WorldGenerator{c}, ConfigError);
}

class EveryFamily : public ::testing::TestWithParam<std::tuple<WorldFamily, std::uint32_t>> {};

TEST_P(EveryFamily, LoadsAndAgreesWithItsGroundTruth) {
  const auto [family, seed] = GetParam();
  const WorldGenerator g;
  const WorldGenerator::Result r = g.generate(seed, family);
  // The file loads with the reader's validation (start and checkpoints on a floor).
  const World w = World::fromYamlString(r.yaml, "generated.yaml");
  EXPECT_EQ(w.info().name, r.info.name);
  EXPECT_EQ(r.info.family, familyName(family));
  // Ground truth computed here, independently of the generator's own check.
  const ReachabilityMap m =
      Reachability(RobotModel::husky().reachabilityConfig()).compute(w, w.info().start_W);
  ASSERT_TRUE(m.start_valid);
  ASSERT_GE(w.info().checkpoints.size(), 3u);
  std::size_t reachable = 0, unreachable = 0, narrows = 0;
  for (const Checkpoint& c : w.info().checkpoints) {
    EXPECT_EQ(m.isReachable(c.position_W, 0.3), c.ground_reachable) << "checkpoint " << c.name;
    (c.ground_reachable ? reachable : unreachable) += 1;
    narrows += c.name.rfind("narrows", 0) == 0;  // the gap of a narrows, which the Husky passes
  }
  EXPECT_GE(narrows, 1u);
  EXPECT_GE(reachable, 2u);
  // Every world has floor patches, solids (boulders, rubble or narrows) and a route.
  EXPECT_FALSE(w.patches().empty());
  for (const MaterialPatch& p : w.patches()) {  // shoelace: every patch covers some floor
    double area2 = 0.0;
    for (std::size_t i = 0; i < p.polygon.size(); ++i) {
      const Vec2d& a = p.polygon[i];
      const Vec2d& b = p.polygon[(i + 1) % p.polygon.size()];
      area2 += a.x() * b.y() - a.y() * b.x();
    }
    EXPECT_GT(0.5 * std::abs(area2), 1.0) << p.name;
  }
  EXPECT_GT(w.numSolids(), 0u);
  EXPECT_GE(w.info().route.size(), 3u);
  const Vec3d extent = w.bounds().max - w.bounds().min;
  EXPECT_LE(std::max(extent.x(), extent.y()), 62.0);
  if (familyHasBarrier(family)) {
    EXPECT_GE(unreachable, 2u);
    EXPECT_FALSE(m.deployment_boundary_W.empty());
    EXPECT_TRUE(r.info.has_barrier);
    EXPECT_GE(r.info.beyond_volume_m3, 50.0);
  } else {
    EXPECT_EQ(unreachable, 0u);
    EXPECT_TRUE(m.deployment_boundary_W.empty());
    EXPECT_FALSE(r.info.has_barrier);
    EXPECT_LT(r.info.beyond_volume_m3, 1.0);
  }
  EXPECT_EQ(r.info.boundary_points, m.deployment_boundary_W.size());
  EXPECT_EQ(r.info.checkpoints_agreeing, r.info.checkpoints);
}

INSTANTIATE_TEST_SUITE_P(
    Families, EveryFamily,
    ::testing::Combine(::testing::Values(WorldFamily::kDrop, WorldFamily::kPit,
                                         WorldFamily::kStairsUp, WorldFamily::kStairsDown,
                                         WorldFamily::kShaft, WorldFamily::kOpen),
                       ::testing::Values(1000u, 1001u, 1002u, 1003u)),
    [](const auto& info) {
      return familyName(std::get<0>(info.param)) + "_" + std::to_string(std::get<1>(info.param));
    });

// Mixed worlds: each seed's family, generated as that family would be.
TEST(WorldGenerator, MixedIsTheSeedsFamily) {
  const WorldGenerator g;
  for (std::uint32_t seed = 1100; seed < 1104; ++seed) {
    const WorldFamily f = WorldGenerator::concreteFamily(seed, WorldFamily::kMixed);
    const WorldGenerator::Result r = g.generate(seed, WorldFamily::kMixed);
    EXPECT_EQ(r.info.family, familyName(f));
    EXPECT_EQ(r.yaml, g.generate(seed, f).yaml);
    EXPECT_EQ(r.info.has_barrier, familyHasBarrier(f)) << seed;
  }
}

// The analysis on the shipped worlds, whose barriers are known (docs/worlds.md).
TEST(WorldGenerator, AnalyzesTheShippedWorlds) {
  const WorldGenerator g;
  auto shipped = [](const std::string& name) {
    return World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/" + name + ".yaml");
  };
  // stairs_short: one barrier, the stairs' foot (x 10-12 m), the stairs and gallery beyond.
  const GeneratedWorldInfo s = g.analyze(shipped("stairs_short"));
  EXPECT_TRUE(s.start_valid);
  EXPECT_TRUE(s.has_barrier);
  EXPECT_EQ(s.checkpoints_agreeing, s.checkpoints);
  EXPECT_GT(s.beyond_volume_m3, 100.0);
  for (const auto& b : s.barriers) {
    EXPECT_GT(b.centroid_W.x(), 10.0);
    EXPECT_LT(b.centroid_W.x(), 12.0);
  }
  // stairs_gallery: the stairs, the pit and the shaft each lead beyond.
  const GeneratedWorldInfo sg = g.analyze(shipped("stairs_gallery"));
  bool stairs = false, pit = false, shaft = false;
  for (const auto& b : sg.barriers) {
    if (!b.leads_beyond) continue;
    stairs |= b.centroid_W.x() > 27.0 && b.centroid_W.x() < 30.5;
    pit |=
        std::abs(b.centroid_W.x() - 12.0) < 2.0 && b.centroid_W.y() > 7.0 && b.centroid_W.y() < 9.0;
    shaft |= (b.centroid_W.head<2>() - Vec2d(20.0, 0.0)).norm() < 1.5;
  }
  EXPECT_TRUE(stairs);
  EXPECT_TRUE(pit);
  EXPECT_TRUE(shaft);
  // tunnel_junction: every branch is drivable; what lies beyond the reach (the top of the
  // lifted disc at south_rising's sloped dead end, pockets by boulders) is far below the 50 m³
  // that makes a barrier worth a deployment.
  const GeneratedWorldInfo tj = g.analyze(shipped("tunnel_junction"));
  EXPECT_EQ(tj.checkpoints_agreeing, tj.checkpoints);
  EXPECT_LT(tj.beyond_volume_m3, 50.0);
}

// The summary a tool prints names the family and the barrier's place.
TEST(WorldGenerator, InfoSummary) {
  const WorldGenerator g;
  const WorldGenerator::Result r = g.generate(1002, WorldFamily::kDrop);
  const std::string text = toYaml(r.info);
  EXPECT_NE(text.find("family: drop"), std::string::npos) << text;
  EXPECT_NE(text.find("has_barrier: true"), std::string::npos) << text;
  ASSERT_FALSE(r.info.barriers.empty());
  // The ledge checkpoint lies within a few metres of a barrier that leads beyond.
  const World w = World::fromYamlString(r.yaml);
  Vec3d ledge = Vec3d::Constant(1e9);
  for (const Checkpoint& c : w.info().checkpoints) {
    if (c.name == "ledge") ledge = c.position_W;
  }
  double nearest = 1e9;
  for (const auto& b : r.info.barriers) {
    if (b.leads_beyond) nearest = std::min(nearest, (b.centroid_W - ledge).head<2>().norm());
  }
  EXPECT_LT(nearest, 3.0);
}

}  // namespace
}  // namespace me
