// The shipped network (models/terrain_segmenter.onnx, scripts/train_segmenter) on simulated
// 640x480 images through OnnxSegmenter, scored per pixel (recall per class, pixel accuracy) on
// pixels with a ground-truth class and depth: frames of the shipped worlds from seeds never used
// in training (>= 90 % pixel accuracy, >= 80 % per class), and frames of generated worlds from
// evaluation seeds (world_gen seeds >= 2000, never trained on; the targets: >= 95 % pixel accuracy,
// >= 90 % per class). Also its size (<= 5 MB).
#include "marsupial_explorer/semantics/onnx_segmenter.h"
#include "segmenter_dataset.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>

namespace me {
namespace {

const std::string kRoot = ME_SOURCE_DIR;

/// Scores the shipped network on the 640x480 frames of seeds first_seed .. first_seed + count - 1
/// and checks every class's recall against min_recall, the pixel accuracy against min_accuracy.
void expectAccuracy(const SegmenterDataset& data, std::uint64_t first_seed, int count,
                    double min_recall, double min_accuracy) {
  OnnxSegmenter seg(OnnxSegmenter::loadConfig(kRoot + "/models/terrain_segmenter.yaml"));
  std::array<double, kNumTerrainClasses> correct{}, total{};
  for (std::uint64_t seed = first_seed; seed < first_seed + count; ++seed) {
    const SegmenterSample s = data.render(seed, 640, 480);
    const Segmentation out = seg.segment(s.rgb);
    for (int v = 0; v < s.labels.rows; ++v) {
      for (int u = 0; u < s.labels.cols; ++u) {
        const std::uint8_t truth = s.labels.at<std::uint8_t>(v, u);
        if (truth >= kNumTerrainClasses) continue;
        total[truth] += 1;
        correct[truth] += out.labels.at<std::uint8_t>(v, u) == truth;
      }
    }
  }
  double all_correct = 0, all = 0;
  for (int c = 0; c < kNumTerrainClasses; ++c) {
    all_correct += correct[c];
    all += total[c];
    ASSERT_GT(total[c], 1000) << terrainClassName(TerrainClass(c)) << " barely in the test set";
    const double recall = correct[c] / total[c];
    std::printf("[ INFO     ] %-13s %.4f of %.0f pixels\n", terrainClassName(TerrainClass(c)),
                recall, total[c]);
    EXPECT_GE(recall, min_recall) << terrainClassName(TerrainClass(c));
  }
  std::printf("[ INFO     ] pixel accuracy %.4f of %.0f pixels (%d frames)\n", all_correct / all,
              all, count);
  EXPECT_GE(all_correct / all, min_accuracy);
}

TEST(ShippedSegmenter, AccuracyOnHeldOutSimulatedImages) {
  const SegmenterDataset data(
      {kRoot + "/config/worlds/mixed_terrain.yaml", kRoot + "/config/worlds/stairs_gallery.yaml"});
  // Training: 1.., validation: 500001.. (and other worlds).
  expectAccuracy(data, 1000001, 40, 0.80, 0.90);
}

TEST(ShippedSegmenter, AccuracyOnEvaluationSeedWorlds) {
  // World seeds 2000-2011, two of each family; scripts/train_segmenter trains on world seeds
  // 1000-1039 and validates on 1040-1045 (and on the shipped worlds). Frame i is in world i % 12.
  const auto t0 = std::chrono::steady_clock::now();
  const SegmenterDataset data(generatedWorlds(2000, 12));
  std::printf("[ INFO     ] 12 worlds generated in %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  expectAccuracy(data, 3000000, 48, 0.90, 0.95);
}

TEST(ShippedSegmenter, ModelIsAtMostFiveMegabytes) {
  std::ifstream f(kRoot + "/models/terrain_segmenter.onnx", std::ios::binary | std::ios::ate);
  ASSERT_TRUE(f.good());
  EXPECT_LE(static_cast<long>(f.tellg()), 5L * 1024 * 1024);
}

}  // namespace
}  // namespace me
