// The shipped network (models/terrain_segmenter.onnx, scripts/train_segmenter) on simulated
// 640x480 images from seeds never used in training: >= 90 % pixel accuracy and >= 80 % per class
// (recall), scored on pixels with a ground-truth class and depth. Also its size (<= 5 MB).
#include "marsupial_explorer/semantics/onnx_segmenter.h"
#include "segmenter_dataset.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>

namespace me {
namespace {

const std::string kRoot = ME_SOURCE_DIR;

TEST(ShippedSegmenter, AccuracyOnHeldOutSimulatedImages) {
  const SegmenterDataset data(
      {kRoot + "/config/worlds/mixed_terrain.yaml", kRoot + "/config/worlds/stairs_gallery.yaml"});
  OnnxSegmenter seg(OnnxSegmenter::loadConfig(kRoot + "/models/terrain_segmenter.yaml"));
  std::array<double, kNumTerrainClasses> correct{}, total{};
  constexpr std::uint64_t kFirstSeed = 1000001;  // training: 1.., validation: 500001..
  for (std::uint64_t seed = kFirstSeed; seed < kFirstSeed + 40; ++seed) {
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
    EXPECT_GE(recall, 0.80) << terrainClassName(TerrainClass(c));
  }
  std::printf("[ INFO     ] pixel accuracy %.4f\n", all_correct / all);
  EXPECT_GE(all_correct / all, 0.90);
}

TEST(ShippedSegmenter, ModelIsAtMostFiveMegabytes) {
  std::ifstream f(kRoot + "/models/terrain_segmenter.onnx", std::ios::binary | std::ios::ate);
  ASSERT_TRUE(f.good());
  EXPECT_LE(static_cast<long>(f.tellg()), 5L * 1024 * 1024);
}

}  // namespace
}  // namespace me
