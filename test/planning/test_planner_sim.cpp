// The hierarchical planner on maps built from simulated scans (ray-cast from the simulator's
// ground truth into the real TSDF and elevation map), with the shipped planner values (the core
// Config defaults = config/ground/planner.yaml), over 10 seeds (LocalGraphConfig::seed) per
// world. Scenarios, maps and criteria: sim_planner_scenarios.h. Per-seed figures are printed.
//
// DISABLED_SensitivitySweep prints the pass counts (seeds 1-5) with each calibrated value moved up
// and down (docs/planner_tuning.md); run it with
//   test_planner_sim --gtest_also_run_disabled_tests --gtest_filter='*Sweep*'
#include "sim_planner_scenarios.h"

#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/tsdf/unknown_clearing.h"

#include <gtest/gtest.h>

#include <functional>
#include <iomanip>
#include <iostream>

namespace me::test {
namespace {

constexpr int kSeeds = 10;
constexpr int kSweepSeeds = 5;  // the sweep's 15 configurations: seeds 1-5 each

/// Runs `plan_and_check` for the local-graph seeds 1..kSeeds (it plans into *r and says whether
/// the plan passes, and why not), prints one line per seed, and returns how many passed.
int passingSeeds(
    const std::string& label,
    const std::function<bool(int seed, PlanResult* r, std::string* why)>& plan_and_check) {
  int pass = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    PlanResult r;
    std::string why;
    const bool ok = plan_and_check(seed, &r, &why);
    pass += ok;
    std::cout << label << " seed " << seed << (ok ? " pass: " : " FAIL (" + why + "): ")
              << describePlan(r) << "\n";
  }
  return pass;
}

TEST(PlannerOnSimMaps, StairsGalleryDeploysAtTheFootOfTheStairs) {
  const SimMaps maps(stairsGalleryScenario());
  const int pass = passingSeeds("stairs_gallery", [&](int seed, PlanResult* r, std::string* why) {
    *r = planOnSimMaps(maps, shippedPlannerConfig(seed));
    return stairsGalleryPasses(*r, why);
  });
  EXPECT_GE(pass, 9) << "seeds with a deployment zone at the foot of the stairs";
}

// Every branch in every seed. (Until the world builder stopped leaving roughness blocks standing
// free inside the hub, a slab at the east tunnel's mouth shadowed the south branch from the scans
// and 4 seeds had no confident path into it.)
TEST(PlannerOnSimMaps, TunnelJunctionHasAConfidentPathIntoEveryBranchAndNoDeployment) {
  const SimMaps maps(tunnelJunctionScenario());
  const int pass = passingSeeds("tunnel_junction", [&](int seed, PlanResult* r, std::string* why) {
    const HierarchicalPlannerConfig c = shippedPlannerConfig(seed);
    *r = planOnSimMaps(maps, c);
    EXPECT_FALSE(r->deployment.has_value()) << "seed " << seed;
    EXPECT_EQ(r->decision.decision, Decision::kExplore) << "seed " << seed;
    return tunnelJunctionPasses(*r, c.deployment.go_threshold, why);
  });
  EXPECT_EQ(pass, kSeeds) << "seeds with a confident path into all four branches";
}

TEST(PlannerOnSimMaps, MixedTerrainPrefersTheDryRoute) {
  const SimMaps maps(mixedTerrainScenario());
  const GroundTruth gt(maps.world);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const PlanResult r = planOnSimMaps(maps, shippedPlannerConfig(seed));
    std::string why;
    const bool ok = mixedTerrainPasses(r, gt, &why);
    std::cout << "mixed_terrain seed " << seed << (ok ? " pass: " : " FAIL (" + why + "): ")
              << describePlan(r) << "\n";
    for (const auto& p : r.paths) {
      std::cout << "    wet " << wetLength(p.positions, gt) << " m of " << p.length_m << " m\n";
    }
    EXPECT_TRUE(ok) << "seed " << seed << ": " << why;
  }
}

// A negative obstacle: the floor ends at a 3.5 m ledge. From 3 m before it the robot
// may drive nearer, never over it; from 1 m before it, it deploys at the ledge.
TEST(PlannerOnSimMaps, DropCavernIsNeverDrivenOverAndDeploysAtTheLedge) {
  const SimMaps far(dropCavernScenario(17.0));
  const SimMaps near(dropCavernScenario(19.0));
  int deployed = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::string why;
    const PlanResult rf = planOnSimMaps(far, shippedPlannerConfig(seed));
    const bool safe = followedPathSafe(rf, far.world, &why);
    std::cout << "drop_cavern x=17 seed " << seed << (safe ? " safe: " : " UNSAFE (" + why + "): ")
              << describePlan(rf) << "\n";
    EXPECT_TRUE(safe) << "seed " << seed << ": " << why;
    const PlanResult rn = planOnSimMaps(near, shippedPlannerConfig(seed));
    const bool ok = dropCavernDeploys(rn, &why);
    deployed += ok;
    std::cout << "drop_cavern x=19 seed " << seed << (ok ? " pass: " : " FAIL (" + why + "): ")
              << describePlan(rn) << "\n";
    EXPECT_TRUE(followedPathSafe(rn, near.world, &why)) << "seed " << seed << ": " << why;
  }
  EXPECT_GE(deployed, 9) << "seeds with a deployment zone at the ledge";
}

// An opening overhead: a generated world's dead end under a shaft up to a loft. The
// Husky's level LiDAR never looks up into it; the planner deploys for the view up the shaft.
TEST(PlannerOnSimMaps, AShaftOverADeadEndDeploysUnderIt) {
  const SimMaps maps(generatedShaftScenario());
  const int deployed =
      passingSeeds("gen_shaft_1100", [&](int seed, PlanResult* r, std::string* why) {
        *r = planOnSimMaps(maps, shippedPlannerConfig(seed));
        std::string unsafe;
        EXPECT_TRUE(followedPathSafe(*r, maps.world, &unsafe)) << "seed " << seed << ": " << unsafe;
        return shaftDeploys(*r, maps.world, Vec2d(19.353, 1.031), why);
      });
  EXPECT_GE(deployed, 9) << "seeds with a deployment zone under the shaft";
}

// A start whose nearest observed floor lies beyond the edges of other nodes: gen_shaft_1100's
// start, 1.5 m from the tunnel's closed end, scanned once (the unknown clearing of ground.launch
// applied). The LiDAR sees no floor within about 1.7 m; with the root's edges as short as the
// others' (1.6 m) the root had none, and the robot never moved in the closed loop.
TEST(PlannerOnSimMaps, TheRootReachesPastTheLidarsBlindRingAtTheStart) {
  const double yaw = 325.33 * M_PI / 180.0;
  SimMaps maps(SimScenario{
      "test/data/worlds/gen_shaft_1100.yaml", {{1.234, -0.853, yaw}}, Vec3d(1.234, -0.853, yaw)});
  UnknownClearingConfig clearing;  // launch/ground.launch: 1.5 m, 0.1-1.0 m above base_link
  clearing.radius_m = 1.5;
  clearUnknownAroundBase(&maps.layer, Vec3d(1.234, -0.853, 0.0), clearing, 1e-4f, 0.3f);
  int exploring = 0, exploring_without = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::string why;
    HierarchicalPlannerConfig c = shippedPlannerConfig(seed);
    ASSERT_DOUBLE_EQ(c.local_graph.root_neighbour_radius_m, 2.5);  // the shipped reach
    const PlanResult r = planOnSimMaps(maps, c);
    std::cout << "gen_shaft_1100 start seed " << seed << ": " << describePlan(r) << "\n";
    exploring += r.decision.decision == Decision::kExplore;
    EXPECT_TRUE(followedPathSafe(r, maps.world, &why)) << "seed " << seed << ": " << why;
    c.local_graph.root_neighbour_radius_m = c.local_graph.neighbour_radius_m;  // no longer reach
    exploring_without += planOnSimMaps(maps, c).decision.decision == Decision::kExplore;
  }
  EXPECT_GE(exploring, 9) << "seeds whose graph leads the robot away from its start";
  EXPECT_LE(exploring_without, 1) << "the same without the root's longer reach";
  HierarchicalPlannerConfig c = shippedPlannerConfig(1);
  c.local_graph.root_neighbour_radius_m = c.local_graph.neighbour_radius_m - 0.1;
  EXPECT_THROW(HierarchicalPlanner{c}, ConfigError);
}

TEST(PlannerOnSimMaps, DISABLED_SensitivitySweep) {
  const SimWorlds worlds;
  using Edit = std::function<void(HierarchicalPlannerConfig*, double)>;
  struct Row {
    std::string name;
    double base;
    std::vector<double> values;
    Edit edit;
  };
  const HierarchicalPlannerConfig base;
  const std::vector<Row> rows = {
      {"phi_deploy",
       base.deployment.phi_deploy,
       {-0.1, +0.1},
       [](HierarchicalPlannerConfig* c, double v) { c->deployment.phi_deploy = v; }},
      {"phi_min",
       base.gain.gain.phi_min,
       {-0.05, +0.05},
       [](HierarchicalPlannerConfig* c, double v) {
         c->gain.gain.phi_min = v;
         c->global_graph.phi_min = v;
       }},
      {"c_crit",
       base.confidence.c_crit,
       {-0.01, +0.01},
       [](HierarchicalPlannerConfig* c, double v) { c->confidence.c_crit = v; }},
      {"w_g",
       base.confidence.w_g,
       {-1.0, +1.0},
       [](HierarchicalPlannerConfig* c, double v) { c->confidence.w_g = v; }},
      {"w_s",
       base.confidence.w_s,
       {-1.0, +1.0},
       [](HierarchicalPlannerConfig* c, double v) { c->confidence.w_s = v; }},
      {"w_v",
       base.confidence.w_v,
       {-0.5, +0.5},
       [](HierarchicalPlannerConfig* c, double v) { c->confidence.w_v = v; }},
      {"lambda",
       base.confidence.lambda,
       {-0.5, +1.0},
       [](HierarchicalPlannerConfig* c, double v) { c->confidence.lambda = v; }},
  };
  auto line = [](const std::string& what, const SimPassCounts& n) {
    std::cout << "| " << what << " | " << n.stairs << " | " << n.tunnel << " ("
              << n.tunnel_deployments << ") | " << n.mixed << " |" << std::endl;
  };
  std::cout << "| setting | stairs_gallery | tunnel_junction (deployments) | mixed_terrain |\n"
            << "|---|---|---|---|\n";
  line("shipped", countPasses(worlds, base, kSweepSeeds));
  for (const Row& row : rows) {
    for (double dv : row.values) {
      HierarchicalPlannerConfig c = base;
      row.edit(&c, row.base + dv);
      std::ostringstream what;
      what << row.name << " " << row.base + dv << " (" << std::showpos << dv << ")";
      try {
        c.validate();
      } catch (const std::exception& e) {
        std::cout << "| " << what.str() << " | invalid: " << e.what() << " | | |\n";
        continue;
      }
      line(what.str(), countPasses(worlds, c, kSweepSeeds));
    }
  }
}

}  // namespace
}  // namespace me::test
