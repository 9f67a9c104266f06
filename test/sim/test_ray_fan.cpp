// RayFan (rays sharing one origin, culled per tile) against World::raycast(): the same hits to the
// bit, so the camera renders what it rendered before; and the fast paths it relies on.
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/sim/ray_fan.h"
#include "marsupial_explorer/sim/rgbd_model.h"
#include "marsupial_explorer/sim/robot_model.h"
#include "marsupial_explorer/sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace me {
namespace {

World shipped(const std::string& name) {
  return World::fromYamlFile(std::string(ME_SOURCE_DIR) + "/config/worlds/" + name + ".yaml");
}

// Camera poses: on the floor near the start looking around, and anywhere in the bounds.
std::vector<Transform> poses(const World& w, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Transform> out;
  const Aabb& b = w.bounds();
  for (int i = 0; i < n; ++i) {
    const double yaw = 2.0 * M_PI * u(rng);
    if (i % 2 == 0) {
      const Vec3d s = w.info().start_W;
      out.push_back(makeTransformXyzYaw(s.x() + 6.0 * (u(rng) - 0.5), s.y() + 2.0 * (u(rng) - 0.5),
                                        s.z(), yaw) *
                    RobotModel::husky().T_B_C());
    } else {
      Transform T = Transform::Identity();
      T.translation() = b.min + Vec3d(u(rng), u(rng), u(rng)).cwiseProduct(b.max - b.min);
      T.linear() = (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) *
                    Eigen::AngleAxisd(2.0 * (u(rng) - 0.5), Vec3d::UnitY()))
                       .toRotationMatrix();
      out.push_back(T);
    }
  }
  return out;
}

void expectSameHit(const std::optional<Hit>& a, const std::optional<Hit>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_EQ(a->distance_m, b->distance_m);  // bitwise: the same arithmetic
  EXPECT_EQ(a->point_W, b->point_W);
  EXPECT_EQ(a->normal_W, b->normal_W);
  EXPECT_EQ(a->material, b->material);
  EXPECT_EQ(a->terrain_class, b->terrain_class);
  EXPECT_EQ(a->primitive, b->primitive);
}

TEST(RayFan, TileCulledCastsEqualTheGridRayCaster) {
  // A small odd-sized camera so tiles are partial at the right and bottom edges.
  RgbdModel::Config cc;
  cc.width = 75;
  cc.height = 45;
  const RgbdModel camera(cc);
  const CameraIntrinsics& K = camera.intrinsics();
  constexpr int kTile = 16;
  std::size_t rays = 0, deferred_rays = 0, hits = 0;
  for (const char* name : {"stairs_gallery", "tunnel_junction", "mixed_terrain"}) {
    const World w = shipped(name);
    for (const Transform& T : poses(w, 24, 5)) {
      const RayFan fan(w, T.translation(), 8.0);
      const Mat3d R = T.linear();
      std::vector<std::uint32_t> cand;
      for (int v0 = 0; v0 < K.height; v0 += kTile) {
        for (int u0 = 0; u0 < K.width; u0 += kTile) {
          const int u1 = std::min(u0 + kTile, K.width) - 1, v1 = std::min(v0 + kTile, K.height) - 1;
          const double x_lo = (u0 - 0.5 - K.cx) / K.fx, x_hi = (u1 + 0.5 - K.cx) / K.fx;
          const double y_lo = (v0 - 0.5 - K.cy) / K.fy, y_hi = (v1 + 0.5 - K.cy) / K.fy;
          const Vec3d n_C[4] = {Vec3d(1, 0, -x_lo), Vec3d(-1, 0, x_hi), Vec3d(0, 1, -y_lo),
                                Vec3d(0, -1, y_hi)};
          RayFan::Plane planes[4];
          for (int i = 0; i < 4; ++i) planes[i].n_W = (R * n_C[i]).normalized();
          fan.cull(planes, 4, nullptr, &cand);
          EXPECT_LE(cand.size(), fan.size());
          for (int v = v0; v <= v1; ++v) {
            for (int u = u0; u <= u1; ++u) {
              const Vec3d d_W = R * Vec3d((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0).normalized();
              bool deferred = false;
              const auto a = fan.cast(d_W, cand, &deferred);
              const auto b = w.raycast(T.translation(), d_W, 8.0);
              expectSameHit(a, b);
              ++rays;
              deferred_rays += deferred ? 1 : 0;
              hits += a ? 1 : 0;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(hits, rays / 2);
  // Ties (two primitives ending the free run at the same distance) are rare.
  EXPECT_LT(deferred_rays, rays / 10);
}

TEST(RayFan, CullingKeepsOnlyPrimitivesInsideThePyramid) {
  const World w = World::fromYamlString(R"(
name: room
start: {position: [0, 0, 0]}
chambers:
  - {min: [-10, -10, 0], max: [10, 10, 10]}
rubble:
  - {shape: box, center: [5, 0, 1], size: [2, 2, 2]}
  - {shape: boulder, center: [-5, 0, 1], radius_m: 1.0}
)");
  const RayFan fan(w, Vec3d(0, 0, 1), 20.0);
  ASSERT_TRUE(fan.usable());
  ASSERT_EQ(fan.size(), 3u);
  // The half-space x >= 0 holds the chamber and the box, not the boulder at x = -5.
  const RayFan::Plane plus_x{Vec3d::UnitX()};
  std::vector<std::uint32_t> cand;
  fan.cull(&plus_x, 1, nullptr, &cand);
  EXPECT_EQ(cand.size(), 2u);
  const auto hit = fan.cast(Vec3d(1, 0, 0), cand);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 4.0, 1e-12);
  expectSameHit(hit, w.raycast(Vec3d(0, 0, 1), Vec3d(1, 0, 0), 20.0));
  // Out of range: the primitives beyond it are dropped at construction.
  const RayFan near(w, Vec3d(0, 0, 1), 2.0);
  EXPECT_EQ(near.size(), 1u);  // only the chamber
  EXPECT_FALSE(near.cast(Vec3d(1, 0, 0), near.all()));
  // An origin outside the world defers to World::raycast (rock at distance 0).
  const RayFan outside(w, Vec3d(100, 0, 1), 8.0);
  EXPECT_FALSE(outside.usable());
  bool deferred = false;
  expectSameHit(outside.cast(Vec3d(1, 0, 0), outside.all(), &deferred),
                w.raycast(Vec3d(100, 0, 1), Vec3d(1, 0, 0), 8.0));
  EXPECT_TRUE(deferred);
  EXPECT_FALSE(fan.cast(Vec3d::Zero(), cand));  // no direction
}

TEST(RayFan, AxisAlignedBoxNormalFastPathMatchesTheGeneralOne) {
  Primitive fast = Primitive::box(Vec3d(1.0, -2.0, 0.5), Vec3d(2.0, 1.5, 0.75));
  ASSERT_TRUE(fast.exact_identity);
  Primitive general = fast;
  general.exact_identity = false;  // the rotated-box code with R = I
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 5000; ++i) {
    const Vec3d p = fast.center + Vec3d(u(rng), u(rng), u(rng));
    EXPECT_EQ(fast.outwardNormal(p), general.outwardNormal(p)) << p.transpose();
  }
  // On faces, edges and the centre itself.
  for (const Vec3d& p :
       {Vec3d(3.0, -2.0, 0.5), Vec3d(1.0, -0.5, 1.25), Vec3d(3.0, -0.5, 1.25), fast.center}) {
    EXPECT_EQ(fast.outwardNormal(p), general.outwardNormal(p)) << p.transpose();
  }
}

TEST(RayFan, PatchBoundsRejectOnlyPointsOutsideThePolygon) {
  // surfaceMaterial() skips patches whose bounds exclude the point: same answer as contains().
  const World w = shipped("mixed_terrain");
  ASSERT_FALSE(w.patches().empty());
  std::mt19937 rng(4);
  const Aabb& b = w.bounds();
  std::uniform_real_distribution<double> ux(b.min.x(), b.max.x()), uy(b.min.y(), b.max.y()),
      uz(-0.5, 3.0);
  int in_patch = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3d p(ux(rng), uy(rng), uz(rng));
    Material expected = Material::kRock;
    for (auto it = w.patches().rbegin(); it != w.patches().rend(); ++it) {
      if (it->contains(p)) {
        expected = it->material;
        ++in_patch;
        break;
      }
    }
    EXPECT_EQ(w.surfaceMaterial(-1, p, Vec3d::UnitZ()), expected);
  }
  EXPECT_GT(in_patch, 100);
  // Points on polygon vertices and edges.
  for (const MaterialPatch& patch : w.patches()) {
    for (const Vec2d& v : patch.polygon) {
      const Vec3d p(v.x(), v.y(), std::max(patch.z_min_m, std::min(0.0, patch.z_max_m)));
      Material expected = Material::kRock;
      for (auto it = w.patches().rbegin(); it != w.patches().rend(); ++it) {
        if (it->contains(p)) {
          expected = it->material;
          break;
        }
      }
      EXPECT_EQ(w.surfaceMaterial(-1, p, Vec3d::UnitZ()), expected);
    }
  }
}

}  // namespace
}  // namespace me
