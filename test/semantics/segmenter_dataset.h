// Simulated training / evaluation frames for the terrain segmentation network: RgbdModel images of
// synthetic worlds (shipped world files or WorldGenerator worlds) from random ground-robot camera
// poses, with the per-pixel ground-truth class. Test helper (links me_sim); not thread-safe.
#pragma once

#include "marsupial_explorer/common/terrain_class.h"
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/sim/rgbd_model.h"
#include "marsupial_explorer/sim/world.h"
#include "marsupial_explorer/sim/world_builder.h"
#include "marsupial_explorer/sim/world_generator.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace me {

struct SegmenterSample {
  cv::Mat rgb;     //!< CV_8UC3, R G B
  cv::Mat labels;  //!< CV_8UC1 class, 255 = no class or no depth (not scored)
};

class SegmenterDataset {
 public:
  explicit SegmenterDataset(const std::vector<std::string>& world_files) {
    for (const auto& f : world_files) worlds_.push_back(World::fromYamlFile(f));
  }
  explicit SegmenterDataset(std::vector<World> worlds) : worlds_(std::move(worlds)) {}

  std::size_t numWorlds() const { return worlds_.size(); }

  /// The camera pose, world and noise of `seed`; images area-resized to width x height (labels
  /// nearest) when that differs from the 640x480 render.
  SegmenterSample render(std::uint64_t seed, int width, int height) const {
    SplitMix64 rng(seed * 7919 + 3);
    const World& world = worlds_[seed % worlds_.size()];
    const Transform T_W_C = samplePose(world, &rng);
    const RgbdFrame f = model_.render(world, T_W_C, seed);
    const int W = f.K.width, H = f.K.height;
    cv::Mat rgb(H, W, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
    cv::Mat labels(H, W, CV_8UC1, const_cast<std::uint8_t*>(f.labels.data()));
    cv::Mat depth(H, W, CV_16UC1, const_cast<std::uint16_t*>(f.depth_mm.data()));
    SegmenterSample s;
    s.labels = labels.clone();
    s.labels.setTo(kNoTerrainClass, depth == 0);
    s.rgb = rgb.clone();
    if (width != W || height != H) {
      cv::resize(s.rgb, s.rgb, cv::Size(width, height), 0, 0, cv::INTER_AREA);
      cv::resize(s.labels, s.labels, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
    }
    return s;
  }

 private:
  static Transform samplePose(const World& world, SplitMix64* rng) {
    const Aabb& b = world.bounds();
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const double x = rng->uniform(b.min.x(), b.max.x());
      const double y = rng->uniform(b.min.y(), b.max.y());
      const double yaw = rng->uniform(-M_PI, M_PI);
      const double pitch = rng->uniform(0.0, 25.0) * M_PI / 180.0;
      for (const GroundLevel& g : world.groundLevels(x, y)) {
        if (g.clearance_m < 1.0) continue;
        const Vec3d p(x, y, g.z_m + 0.45);
        if (world.isOccupied(p) || world.signedDistance(p) < 0.3) continue;
        Mat3d R_B_C;  // optical (z forward, x right, y down) in a body frame (x forward, z up)
        R_B_C << 0, 0, 1, -1, 0, 0, 0, -1, 0;
        const Mat3d R_W_B =
            (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()))
                .toRotationMatrix();
        Transform T = Transform::Identity();
        T.linear() = R_W_B * R_B_C;
        T.translation() = p;
        return T;
      }
    }
    throw std::runtime_error("no free camera pose found in world " + world.info().name);
  }

  std::vector<World> worlds_;
  RgbdModel model_;
};

/// The WorldGenerator worlds of seeds first_seed .. first_seed + count - 1, the families in turn
/// (drop, pit, stairs_up, stairs_down, shaft, open: seed first_seed + i has family i % 6), as
/// scripts/train_segmenter makes its training worlds with world_gen.
inline std::vector<World> generatedWorlds(std::uint32_t first_seed, int count) {
  constexpr WorldFamily kFamilies[] = {WorldFamily::kDrop,     WorldFamily::kPit,
                                       WorldFamily::kStairsUp, WorldFamily::kStairsDown,
                                       WorldFamily::kShaft,    WorldFamily::kOpen};
  const WorldGenerator generator;
  std::vector<World> worlds;
  for (int i = 0; i < count; ++i) {
    const std::uint32_t seed = first_seed + static_cast<std::uint32_t>(i);
    const WorldFamily family = kFamilies[i % 6];
    worlds.push_back(World::fromYamlString(
        generator.generate(seed, family).yaml,
        "world_gen --seed " + std::to_string(seed) + " --family " + familyName(family)));
  }
  return worlds;
}

}  // namespace me
