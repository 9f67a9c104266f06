// World: ray casting against analytic shapes, occupancy and signed distance, the YAML format.
#include "marsupial_explorer/sim/world.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>

namespace me {
namespace {

// A 20 × 20 × 10 m room (floor z = 0) with a box and a pillar standing in it.
World analyticRoom() {
  return World::fromYamlString(R"(
name: analytic
start: {position: [0, 0, 0]}
chambers:
  - {min: [-10, -10, 0], max: [10, 10, 10], floor_material: asphalt}
rubble:
  - {shape: box, center: [5, 0, 1], size: [2, 2, 2], material: metal}
  - {shape: pillar, center: [-5, 0, 0], radius_m: 1.0, height_m: 4.0}
  - {shape: boulder, center: [0, 6, 2], radius_m: 1.5}
)");
}

TEST(WorldRaycast, FloorPlaneWithinOneMillimetre) {
  const World w = analyticRoom();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.9, -0.1);
  for (int i = 0; i < 200; ++i) {
    const Vec3d o(0.0, -3.0, 1.5);
    const Vec3d d = Vec3d(u(rng) + 0.5, u(rng), u(rng)).normalized();
    const auto hit = w.raycast(o, d, 100.0);
    ASSERT_TRUE(hit);
    if (hit->primitive >= 0 && hit->normal_W.z() > 0.99) {
      const double expected = -o.z() / d.z();  // plane z = 0
      EXPECT_NEAR(hit->distance_m, expected, 1e-3);
      EXPECT_EQ(hit->material, Material::kAsphalt);
      EXPECT_EQ(hit->terrain_class, TerrainClass::kOptimal);
    }
  }
}

TEST(WorldRaycast, BoxFaceWithinOneMillimetre) {
  const World w = analyticRoom();
  const Vec3d o(0.0, 0.3, 1.2);
  const auto hit = w.raycast(o, Vec3d(1.0, 0.1, 0.05), 100.0);
  ASSERT_TRUE(hit);
  const Vec3d d = Vec3d(1.0, 0.1, 0.05).normalized();
  EXPECT_NEAR(hit->distance_m, 4.0 / d.x(), 1e-3);  // face x = 4
  EXPECT_NEAR(hit->normal_W.x(), -1.0, 1e-9);
  EXPECT_EQ(hit->material, Material::kMetal);
}

TEST(WorldRaycast, CylinderWithinOneMillimetre) {
  const World w = analyticRoom();
  for (double y0 : {0.0, 0.3, 0.7, -0.95}) {
    const Vec3d o(0.0, y0, 2.0);
    const auto hit = w.raycast(o, Vec3d(-1.0, 0.0, 0.0), 100.0);
    ASSERT_TRUE(hit);
    const double expected = 5.0 - std::sqrt(1.0 - y0 * y0);
    EXPECT_NEAR(hit->distance_m, expected, 1e-3) << "y0 " << y0;
    EXPECT_NEAR(hit->normal_W.norm(), 1.0, 1e-9);
    EXPECT_NEAR(hit->normal_W.y(), y0, 1e-6);
  }
}

TEST(WorldRaycast, WallsCeilingAndRangeLimit) {
  const World w = analyticRoom();
  const auto up = w.raycast(Vec3d(0, 0, 1), Vec3d(0, 0, 1), 100.0);
  ASSERT_TRUE(up);
  EXPECT_NEAR(up->distance_m, 9.0, 1e-9);
  EXPECT_NEAR(up->normal_W.z(), -1.0, 1e-9);
  EXPECT_EQ(up->material, Material::kRock);
  EXPECT_FALSE(w.raycast(Vec3d(0, 0, 1), Vec3d(0, 0, 1), 8.5));
  const auto wall = w.raycast(Vec3d(0, -3, 1), Vec3d(0, -1, 0), 100.0);
  ASSERT_TRUE(wall);
  EXPECT_NEAR(wall->distance_m, 7.0, 1e-9);
  // Starting inside matter: a hit at distance 0.
  const auto inside = w.raycast(Vec3d(5, 0, 1), Vec3d(1, 0, 0), 10.0);
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->distance_m, 0.0);
  EXPECT_FALSE(w.raycast(Vec3d(0, 0, 1), Vec3d::Zero(), 10.0));
}

TEST(WorldRaycast, GridAgreesWithNaiveOnShippedWorlds) {
  for (const char* name : {"stairs_gallery", "tunnel_junction", "mixed_terrain"}) {
    const World w =
        World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/" + name + ".yaml");
    std::mt19937 rng(11);
    std::normal_distribution<double> n(0.0, 1.0);
    const Vec3d o = w.info().start_W + Vec3d(0.0, 0.0, 0.8);
    for (int i = 0; i < 3000; ++i) {
      const Vec3d d(n(rng), n(rng), n(rng));
      const auto a = w.raycast(o, d, 60.0);
      const auto b = w.raycastNaive(o, d, 60.0);
      ASSERT_EQ(a.has_value(), b.has_value()) << name;
      if (!a) continue;
      EXPECT_NEAR(a->distance_m, b->distance_m, 1e-9) << name;
      EXPECT_EQ(a->material, b->material) << name;
    }
  }
}

TEST(WorldQueries, OccupancyAndSignedDistance) {
  const World w = analyticRoom();
  EXPECT_FALSE(w.isOccupied(Vec3d(0, 0, 1)));
  EXPECT_TRUE(w.isOccupied(Vec3d(5, 0, 1)));                       // in the box
  EXPECT_TRUE(w.isOccupied(Vec3d(0, 0, -0.5)));                    // below the floor
  EXPECT_TRUE(w.isOccupied(Vec3d(0, 50, 1)));                      // far outside
  EXPECT_NEAR(w.signedDistance(Vec3d(0, 0, 1)), 1.0, 1e-9);        // floor below
  EXPECT_NEAR(w.signedDistance(Vec3d(-5, 0, 6)), 2.0, 1e-9);       // pillar top at 4
  EXPECT_NEAR(w.signedDistance(Vec3d(5, 0, 1.5)), -0.5, 1e-9);     // inside the box
  EXPECT_NEAR(w.signedDistance(Vec3d(0, 0, -0.25)), -0.25, 1e-9);  // in the rock
}

// A shaft rising from a tunnel's roof (world_gen's shaft family: its foot 0.3 m below the roof).
// signedDistance is the larger of the two carved volumes' inner distances, so anywhere in the
// seam it is below the 0.35 m a drone needs, although the opening is 2.6 m wide; ballFree is
// exact there, and still refuses rock, a solid and the shaft's wall.
TEST(WorldQueries, ABallPassesTheSeamWhereAShaftJoinsATunnelsRoof) {
  const World w = World::fromYamlString(R"(
name: shaft_seam
start: {position: [0, 0, 0]}
tunnels:
  - {name: main, points: [[0, 0, 0], [10, 0, 0]], width_m: 4.0, height_m: 3.0}
shafts:
  - {center: [5, 0], z_min: 2.7, z_max: 7.0, radius_m: 1.3}
rubble:
  - {shape: box, center: [8, 0, 0.5], size: [1, 1, 1]}
)");
  const double r = 0.35;
  for (double z = 2.5; z <= 3.3; z += 0.05) {
    const Vec3d p(5, 0, z);
    EXPECT_TRUE(w.ballFree(p, r)) << "z " << z;
    if (z > 2.66 && z < 3.04) EXPECT_LT(w.signedDistance(p), r) << "z " << z;  // the bound
  }
  EXPECT_TRUE(w.ballFree(Vec3d(5, 0, 5), r));    // in the shaft
  EXPECT_TRUE(w.ballFree(Vec3d(2, 0, 1.5), r));  // in the tunnel
  // What is within the radius is refused: the roof beside the shaft, its wall, the floor, the
  // box, and a centre in the rock.
  EXPECT_FALSE(w.ballFree(Vec3d(2, 0, 2.8), r));
  EXPECT_FALSE(w.ballFree(Vec3d(5, 1.1, 5), r));
  EXPECT_FALSE(w.ballFree(Vec3d(5, 0, 0.2), r));
  EXPECT_FALSE(w.ballFree(Vec3d(8, 0, 1.2), r));
  EXPECT_FALSE(w.ballFree(Vec3d(5, 0, 8), r));
  EXPECT_FALSE(w.ballFree(Vec3d(5, 0, NAN), r));
  // The clearance: the radius asked for in the seam, the roof's exact distance beside it.
  EXPECT_LT(w.signedDistance(Vec3d(5, 0, 2.9)), r);
  EXPECT_EQ(w.clearance(Vec3d(5, 0, 2.9), r), r);
  EXPECT_NEAR(w.clearance(Vec3d(2, 0, 2.8), r), 0.2, 3e-3);
  EXPECT_NEAR(w.clearance(Vec3d(2, 0, 1.5), r), 1.5, 1e-9);  // not below r: signedDistance
  EXPECT_LT(w.clearance(Vec3d(5, 0, -0.2), r), 0.0);         // in the rock
}

TEST(WorldQueries, GroundLevelsOfAColumn) {
  const World w = analyticRoom();
  const auto levels = w.groundLevels(5.0, 0.0);  // on the box
  ASSERT_EQ(levels.size(), 1u);
  EXPECT_NEAR(levels[0].z_m, 2.0, 1e-9);
  EXPECT_NEAR(levels[0].clearance_m, 8.0, 1e-9);
  EXPECT_EQ(levels[0].terrain_class, TerrainClass::kUntraversable);
  const auto floor = w.groundLevels(0.0, -5.0);
  ASSERT_EQ(floor.size(), 1u);
  EXPECT_NEAR(floor[0].z_m, 0.0, 1e-9);
  EXPECT_EQ(floor[0].material, Material::kAsphalt);
  EXPECT_TRUE(w.groundLevels(0.0, 30.0).empty());
}

// A column exactly in the plane of a tunnel segment's end face (the second segment of a bend
// starts at y = 0) ties the floor it crosses with that face: the floor still faces up.
TEST(WorldQueries, AFloorOnASeamFacesUp) {
  const World w = World::fromYamlString(
      "name: bend\nstart: {position: [1, 0, 0]}\n"
      "tunnels: [{name: t, points: [[0, 0, 0], [6, 0, 0], [6, 6, 0]], width_m: 1.3, "
      "height_m: 2.5}]\n");
  for (const double x : {6.05, 6.2, 6.4}) {
    const auto levels = w.groundLevels(x, 0.0);
    ASSERT_EQ(levels.size(), 1u) << x;
    EXPECT_NEAR(levels[0].z_m, 0.0, 1e-9);
    EXPECT_NEAR(levels[0].normal_W.z(), 1.0, 1e-9) << x;
  }
}

// Roughness blocks stand against rock: where a tunnel's wall opens into a junction (its first
// metres inside the hub) no block is left standing free in the hub, and they remain further on.
TEST(WorldQueries, WallRoughnessStaysOutOfAJunction) {
  const std::string yaml =
      "name: hub\nseed: 3\nstart: {position: [1, 0, 0]}\n"
      "junctions: [{center: [0, 0, 0], radius_m: 4.5, height_m: 3.5}]\n"
      "tunnels: [{name: t, points: [[0, 0, 0], [20, 0, 0]], width_m: 4.0, height_m: 3.0, "
      "wall_roughness_m: 0.12}]\n";
  const World w = World::fromYamlString(yaml);
  for (double x = -4.2; x <= 4.2; x += 0.1) {
    for (double y = -4.2; y <= 4.2; y += 0.1) {
      if (std::hypot(x, y) > 4.2) continue;
      for (double z : {0.3, 1.0, 2.0}) {
        ASSERT_FALSE(w.isOccupied(Vec3d(x, y, z))) << x << ", " << y << ", " << z;
      }
    }
  }
  // Beyond the hub the walls are still rough: some point within 0.12 m of the wall is rock.
  int rock = 0;
  for (double x = 6.0; x <= 18.0; x += 0.1) rock += w.isOccupied(Vec3d(x, 1.93, 1.0));
  EXPECT_GT(rock, 10);
}

// A flat tunnel and a 12° sloped tunnel (two tunnel entries) meeting at a vertex: the floor along
// the way from one into the other has no step (the flat tunnel's joint disc used to carve the
// slope's floor down to its own, leaving 2 m · tan 12° = 0.43 m at its edge); the same within one
// tunnel's polyline.
TEST(WorldQueries, GradesJoinSmoothlyAtAVertexOfTwoTunnels) {
  const double rise = 10.0 * std::tan(12.0 * M_PI / 180.0);
  const std::string slope = "[[10, 0, 0], [20, 0, " + std::to_string(rise) + "]]";
  for (const std::string& tunnels :
       {"[{name: flat, points: [[0, 0, 0], [10, 0, 0]], width_m: 4.0, height_m: 3.0}, "
        "{name: slope, points: " +
            slope + ", width_m: 4.0, height_m: 3.0}]",
        "[{name: one, points: [[0, 0, 0], [10, 0, 0], [20, 0, " + std::to_string(rise) +
            "]], width_m: 4.0, height_m: 3.0}]"}) {
    const World w = World::fromYamlString(
        "name: grade\nstart: {position: [1, 0, 0]}\ntunnels: " + tunnels + "\n");
    double z_prev = 0.0, max_step = 0.0;
    for (double x = 5.0; x <= 18.0; x += 0.05) {
      for (const double y : {-1.5, 0.0, 1.5}) {
        const auto levels = w.groundLevels(x, y);
        ASSERT_FALSE(levels.empty()) << x << ", " << y;
        if (y == 0.0) {
          max_step = std::max(max_step, std::abs(levels.back().z_m - z_prev));
          z_prev = levels.back().z_m;
        }
        // The floor at the slope's side follows the slope's plane (no lip at the disc's edge).
        const double plane = x <= 10.0 ? 0.0 : (x - 10.0) * rise / 10.0;
        EXPECT_NEAR(levels.back().z_m, plane, 0.06) << tunnels << " at " << x << ", " << y;
      }
    }
    EXPECT_LT(max_step, 0.05) << tunnels;
  }
}

// A crest (flat, then down 12°; up 12°, then flat) within one tunnel: the floor follows the two
// grades with the tunnel's full headroom over it, no rock wedge left between the two boxes' end
// faces (it stood on the floor, 0.25 m high at 5 cm past the vertex, under a 0.42 m lifted disc).
TEST(WorldQueries, ACrestLeavesNoRockOnTheFloor) {
  const double g = std::tan(12.0 * M_PI / 180.0);
  const std::string down = "[[0, 0, 0], [10, 0, 0], [20, 0, " + std::to_string(-10.0 * g) + "]]";
  const std::string up = "[[0, 0, 0], [10, 0, " + std::to_string(10.0 * g) + "], [20, 0, " +
                         std::to_string(10.0 * g) + "]]";
  for (const std::string& points : {down, up}) {
    const World w = World::fromYamlString(
        "name: crest\nstart: {position: [1, 0, 0]}\ntunnels: "
        "[{name: t, points: " +
        points + ", width_m: 4.0, height_m: 3.0}]\n");
    for (double x = 6.0; x <= 14.0; x += 0.05) {
      for (const double y : {-1.5, 0.0, 1.5}) {
        const auto levels = w.groundLevels(x, y);
        ASSERT_EQ(levels.size(), 1u) << points << " at " << x << ", " << y;
        const double plane =
            points == down ? (x <= 10.0 ? 0.0 : -(x - 10.0) * g) : (x <= 10.0 ? x * g : 10.0 * g);
        EXPECT_NEAR(levels[0].z_m, plane, 0.06) << points << " at " << x;
        EXPECT_GT(levels[0].clearance_m, 2.5) << points << " at " << x << ", " << y;
      }
    }
  }
}

TEST(WorldYaml, EveryShippedWorldLoads) {
  for (const char* name : {"stairs_gallery", "tunnel_junction", "mixed_terrain", "drop_cavern"}) {
    const World w =
        World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/" + name + ".yaml");
    EXPECT_EQ(w.info().name, name);
    EXPECT_GT(w.numCarves(), 0u);
    EXPECT_FALSE(w.info().route.empty()) << name;
    EXPECT_FALSE(w.info().checkpoints.empty()) << name;
    EXPECT_FALSE(w.isOccupied(w.info().start_W + Vec3d(0, 0, 0.5))) << name;
  }
}

void expectError(const std::string& yaml, const std::string& fragment) {
  try {
    World::fromYamlString(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(WorldYaml, MalformedInputNamesFileAndKey) {
  const std::string head = "name: x\nstart: {position: [0, 0, 0]}\n";
  const std::string room = "chambers: [{min: [-1, -1, 0], max: [1, 1, 2]}]\n";
  expectError("name: [unclosed", "YAML syntax error");
  expectError(room, "key 'name' is missing");
  expectError(head, "carves no free space");
  expectError(head + room + "tunels: []\n", "key 'tunels' is not a known key");
  expectError(head + "tunnels: [{points: [[0, 0, 0], [5, 0, 0]], width_m: -2, height_m: 3}]\n",
              "key 'tunnels[0].width_m'");
  expectError(head + "tunnels: [{points: [[0, 0, 0]], width_m: 2, height_m: 3}]\n",
              "key 'tunnels[0].points' needs at least 2 points");
  expectError(head + room + "patches: [{material: lava, polygon: [[0, 0], [1, 0], [1, 1]]}]\n",
              "key 'patches[0].material' = 'lava' is not a material");
  expectError(head + room + "rubble: [{shape: box, center: [0, 0], size: [1, 1, 1]}]\n",
              "key 'rubble[0].center' must be a list of 3 numbers");
  expectError(head + room + "rubble: [{shape: cone, center: [0, 0, 0]}]\n",
              "key 'rubble[0].shape' = 'cone'");
  expectError(head + room +
                  "stairs: [{start: [0, 0, 0], rise_m: 0.2, run_m: abc, count: 3, "
                  "width_m: 1}]\n",
              "key 'stairs[0].run_m' has the wrong type");
  expectError(head + room +
                  "checkpoints: [{name: c, position: [0, 0, -5], "
                  "ground_reachable: true}]\n",
              "checkpoint 'c'");
  try {
    World::fromYamlFile("/nonexistent/world.yaml");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.yaml"), std::string::npos);
  }
}

// Found by fuzz_world (docs/fuzzing.md): a chamber spanning 2e9 m made World::finalize size its
// acceleration grid from the extent (8e27 cells: std::length_error escaped the parser). Such a
// world is refused with a runtime_error naming the file; a solid reaching far beyond the carved
// volume is clamped into the grid before any cast, so it loads.
TEST(WorldYaml, AVolumeTooLargeForTheGridIsRefusedAndAHugeSolidIsClamped) {
  const std::string head = "name: x\nstart: {position: [0, 0, 0]}\n";
  const std::string room = "chambers: [{min: [-1, -1, 0], max: [1, 1, 2]}]\n";
  expectError(head + "chambers: [{min: [-1e9, -1e9, -1e9], max: [1e9, 1e9, 1e9]}]\n",
              "acceleration grid");
  expectError(head + "chambers: [{min: [-1, -1, 0], max: [1e300, 1, 2]}]\n", "acceleration grid");
  // 5 km x 5 km (diagonally) x 4 m is 1e8 cells; 20 km straight along x would be 3.2e5.
  expectError(head +
                  "tunnels: [{points: [[0, 0, 0], [5000, 5000, 0]], width_m: 3, "
                  "height_m: 3}]\n",
              "acceleration grid");
  // Found by fuzz_world: one segment of a rough tunnel 4.4e8 m long, whose wall blocks (one per
  // metre or so) ran out of memory before the grid was sized. Refused within a second.
  const auto t0 = std::chrono::steady_clock::now();
  expectError(head +
                  "tunnels: [{points: [[0, 0, 0], [7, 0, -444444444]], width_m: 4, "
                  "height_m: 2.6, wall_roughness_m: 0.08}]\n",
              "key 'tunnels' tunnel 'tunnels[0]': its rough walls need more than 20000 blocks");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  // Found by fuzz_world: a list used as a key (`[1, 2]: x`) let yaml-cpp's conversion error
  // escape without the file's name.
  expectError(
      head + room +
          "checkpoints: [{name: c, position: [0, 0, 0], ground_reachable: true, [1, 2]: 3}]\n",
      "key 'checkpoints[0]' has a key that is not a name (line 4)");
  // A boulder 2e12 m across whose top lies just under the chamber's floor.
  const World w = World::fromYamlString(
      head + room +
      "rubble: [{shape: boulder, center: [0, 0, -1e12], radius_m: 999999999999.4}]\n");
  EXPECT_EQ(w.numSolids(), 1u);
  EXPECT_FALSE(w.isOccupied(Vec3d(0.0, 0.0, 1.0)));
  EXPECT_NEAR(w.raycast(Vec3d(0.0, 0.0, 1.0), Vec3d(0, 0, -1), 5.0)->distance_m, 1.0, 1e-6);
}

}  // namespace
}  // namespace me
