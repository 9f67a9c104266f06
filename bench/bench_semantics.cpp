// One 640x480 frame of semantic_fusion_node's core work (paper §III-B): normals from depth + T^s
// (eq. 2) + projection of a 64x1024 LiDAR cloud (eq. 3), excluding the network. Baseline in the
// same run: PCL's IntegralImageNormalEstimation on the same organised depth. Also the test ONNX
// network (a 1x1 conv, a lower bound of the DNN path) and the shipped network, 640x480 in.
// Single-threaded (cv::setNumThreads(1)).
#include "marsupial_explorer/semantics/onnx_segmenter.h"
#include "marsupial_explorer/semantics/semantic_fusion.h"

#include <benchmark/benchmark.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <opencv2/core/utility.hpp>

#include <cmath>
#include <fstream>
#include <random>

namespace {

const bool kOneThread = [] {
  cv::setNumThreads(1);
  return true;
}();

me::CameraModel camera() {
  me::CameraModel::Config c;
  c.width = 640;
  c.height = 480;
  c.fx = 613.2;
  c.fy = 613.4;
  c.cx = 319.9;
  c.cy = 239.2;
  return me::CameraModel(c);
}

/// A tunnel-like scene seen by a camera 0.6 m above the floor: floor below, a wall 4 m ahead.
struct Scene {
  me::CameraModel cam = camera();
  cv::Mat depth_m;
  me::Segmentation seg;
  std::vector<me::PointXyzi> cloud;  // 64 x 1024, LiDAR frame (x fwd, z up) at the camera
  me::Transform T_C_L;
  me::Vec3d up_C{0, -1, 0};
  Scene() {
    std::mt19937 rng(5);
    std::normal_distribution<float> noise(0.f, 0.003f);
    depth_m.create(480, 640, CV_32FC1);
    seg.labels.create(480, 640, CV_8UC1);
    seg.confidence = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0.9f));
    for (int v = 0; v < 480; ++v) {
      for (int u = 0; u < 640; ++u) {
        const me::Vec3d ray = cam.unproject(me::Vec2d(u, v));
        double z = 4.0;
        if (ray.y() > 0 && 0.6 / ray.y() < 4.0) z = 0.6 / ray.y();
        depth_m.at<float>(v, u) = float(z) + noise(rng);
        seg.labels.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>((u / 80 + v / 60) % 4);
      }
    }
    T_C_L = me::Transform::Identity();
    T_C_L.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    for (int r = 0; r < 64; ++r) {
      const double el = (-22.5 + 45.0 * r / 63) * M_PI / 180;
      for (int c = 0; c < 1024; ++c) {
        const double az = (c - 512) * 2 * M_PI / 1024;
        const float range = 3.0f;
        cloud.push_back({float(range * std::cos(el) * std::cos(az)),
                         float(range * std::cos(el) * std::sin(az)), float(range * std::sin(el)),
                         1.f});
      }
    }
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void BM_FrameNormalsDecayProjection(benchmark::State& state) {
  const Scene& s = scene();
  me::SemanticFusion fusion{me::SemanticFusion::Config{}};
  std::vector<me::SemanticPoint> out;
  std::size_t labelled = 0;
  for (auto _ : state) {
    labelled = fusion
                   .fuse(s.seg, s.depth_m, s.cam, s.up_C, s.cloud, s.T_C_L,
                         me::Transform::Identity(), &out)
                   .labelled;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["labelled"] = double(labelled);
}
BENCHMARK(BM_FrameNormalsDecayProjection)->Unit(benchmark::kMillisecond);

void BM_NormalsOnly(benchmark::State& state) {
  const Scene& s = scene();
  me::NormalEstimator normals{me::NormalEstimator::Config{}};
  cv::Mat slope;
  for (auto _ : state) {
    normals.computeSlope(s.depth_m, s.cam, s.up_C, &slope);
    benchmark::DoNotOptimize(slope.data);
  }
}
BENCHMARK(BM_NormalsOnly)->Unit(benchmark::kMillisecond);

void BM_ProjectionOnly(benchmark::State& state) {
  const Scene& s = scene();
  me::SemanticFusion fusion{me::SemanticFusion::Config{}};
  const me::SemanticFrame frame = fusion.makeFrame(s.seg, s.depth_m, s.cam, s.up_C);
  const me::SemanticProjector projector{me::SemanticProjector::Config{}};
  std::vector<me::SemanticPoint> out;
  for (auto _ : state) {
    projector.project(s.cloud, s.T_C_L, me::Transform::Identity(), s.cam, frame, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ProjectionOnly)->Unit(benchmark::kMillisecond);

void BM_PclIntegralImageNormals(benchmark::State& state) {
  const Scene& s = scene();
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>(640, 480));
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const float z = s.depth_m.at<float>(v, u);
      const me::Vec3d ray = s.cam.unproject(me::Vec2d(u, v));
      (*cloud)(u, v) = pcl::PointXYZ(float(ray.x() * z), float(ray.y() * z), z);
    }
  }
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
  ne.setMaxDepthChangeFactor(0.02f);
  ne.setNormalSmoothingSize(7.0f);  // our window: 2 * 3 + 1 pixels
  ne.setInputCloud(cloud);
  pcl::PointCloud<pcl::Normal> normals;
  for (auto _ : state) {
    ne.compute(normals);
    benchmark::DoNotOptimize(normals.points.data());
  }
}
BENCHMARK(BM_PclIntegralImageNormals)->Unit(benchmark::kMillisecond);

void BM_TestOnnxNetwork64x48(benchmark::State& state) {
  me::OnnxSegmenter seg(me::OnnxSegmenter::loadConfig(std::string(ME_SOURCE_DIR) +
                                                      "/test/data/semantics/tiny_segmenter.yaml"));
  cv::Mat rgb(480, 640, CV_8UC3, cv::Scalar(30, 200, 40));
  for (auto _ : state) {
    const me::Segmentation s = seg.segment(rgb);
    benchmark::DoNotOptimize(s.labels.data);
  }
}
BENCHMARK(BM_TestOnnxNetwork64x48)->Unit(benchmark::kMillisecond);

void BM_ShippedNetwork(benchmark::State& state) {
  const std::string yaml = std::string(ME_SOURCE_DIR) + "/models/terrain_segmenter.yaml";
  if (!std::ifstream(yaml).good()) {
    state.SkipWithError("models/terrain_segmenter.yaml not there (scripts/train_segmenter)");
    return;
  }
  me::OnnxSegmenter seg(me::OnnxSegmenter::loadConfig(yaml));
  cv::Mat rgb(480, 640, CV_8UC3);
  cv::randu(rgb, 0, 255);
  for (auto _ : state) {
    const me::Segmentation s = seg.segment(rgb);  // resize to the input size, forward, decode
    benchmark::DoNotOptimize(s.labels.data);
  }
}
BENCHMARK(BM_ShippedNetwork)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
