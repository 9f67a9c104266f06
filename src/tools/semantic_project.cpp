// semantic_project: offline semantic traversability of one LiDAR cloud (paper §III-B, eqs. 2-3):
// cloud + image (network or label image) + calibration [+ aligned depth] → PCD with x y z
// intensity traversability label (label 0..3, 255 none), in the LiDAR frame. No roscore needed.
#include "marsupial_explorer/common/colormap.h"
#include "marsupial_explorer/semantics/calibration_io.h"
#include "marsupial_explorer/semantics/label_image_segmenter.h"
#include "marsupial_explorer/semantics/onnx_segmenter.h"
#include "marsupial_explorer/semantics/point_cloud_io.h"
#include "marsupial_explorer/semantics/semantic_fusion.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

namespace {

const char* kUsage = R"(usage: semantic_project --cloud in.pcd|in.ply|in.bin --image rgb.png|.jpg
         [--labels ids.png --label-map map.yaml | --model models/x.onnx]
         --camera-info K.yaml --extrinsics T_camera_lidar.yaml [--depth d.png]
         --out out.pcd [--png overlay.png]

Projects the cloud into the camera (u = K [R|t] p, with distortion), gives each point inside the
image the semantic traversability T^s = alpha * exp(-theta / alpha) of its pixel and the class of
the pixel, and writes a PCD with fields x y z intensity traversability (float32) label (uint8:
0 untraversable, 1 undesirable, 2 rough, 3 optimal, 255 none), in the LiDAR frame.

  --cloud        .pcd or .ply (x, y, z [, intensity]) or KITTI .bin (float32 x, y, z,
                 intensity); points with a NaN or |coordinate| > 1e6 m are dropped
  --image        the colour image (rgb or bgr file as OpenCV reads it)
  --labels       a mono8/mono16 label image of ids, mapped by --label-map (class: [ids])
  --model        an ONNX network; its description x.yaml (input size, mean, std, channel_classes)
                 is read from beside it (a .yaml may be given directly)
  --camera-info  ROS camera_calibration YAML (image_width, image_height, camera_matrix,
                 distortion_model, distortion_coefficients)
  --extrinsics   T_camera_lidar: [16 row-major numbers], or translation: [x, y, z] and
                 rotation: [x, y, z, w] (LiDAR -> camera optical frame)
  --depth        depth aligned to the colour image, 16-bit PNG (see --depth-scale); gives the
                 slope theta and the occlusion test. Without it theta = 0 and nothing is occluded.
  --depth-scale  metres per depth unit, > 0 (default 0.001)
  --up           x,y,z of "up" (against gravity) in the camera frame
                 (default: the LiDAR's +z, rotated into the camera)
  --out          output PCD
  --png          the image with the projected points coloured by T^s (grey: none)
  --help         this text
Exit status: 0 done, 1 bad input file, 2 bad command line.)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parseDepthScale(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || !(v > 0.0)) {
    throw UsageError("--depth-scale '" + s + "' must be a number > 0 (metres per depth unit)");
  }
  return v;
}

std::map<std::string, std::string> parseArgs(int argc, char** argv) {
  static const std::set<std::string> keys = {
      "cloud",      "image", "labels",      "label-map", "model", "camera-info",
      "extrinsics", "depth", "depth-scale", "up",        "out",   "png"};
  std::map<std::string, std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      args["help"] = "1";
      continue;
    }
    if (a.rfind("--", 0) != 0 || !keys.count(a.substr(2))) throw UsageError("unknown option " + a);
    if (i + 1 >= argc) throw UsageError(a + " needs a value");
    args[a.substr(2)] = argv[++i];
  }
  if (args.count("help")) return args;
  for (const char* k : {"cloud", "image", "camera-info", "extrinsics", "out"}) {
    if (!args.count(k)) throw UsageError(std::string("--") + k + " is required");
  }
  const bool labels = args.count("labels") || args.count("label-map");
  if (labels == bool(args.count("model"))) {
    throw UsageError("give either --labels with --label-map, or --model");
  }
  if (labels && !(args.count("labels") && args.count("label-map"))) {
    throw UsageError("--labels and --label-map go together");
  }
  if (args.count("depth-scale")) parseDepthScale(args.at("depth-scale"));
  return args;
}

cv::Mat readImage(const std::string& path, int flags, const char* what) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw std::runtime_error(std::string(what) + " '" + path + "': cannot read");
  return m;
}

me::Segmentation segment(const std::map<std::string, std::string>& args, const cv::Mat& rgb) {
  if (args.count("model")) {
    std::string yaml = args.at("model");
    if (yaml.size() > 5 && yaml.compare(yaml.size() - 5, 5, ".onnx") == 0) {
      yaml = yaml.substr(0, yaml.size() - 5) + ".yaml";
    }
    me::OnnxSegmenter seg(me::OnnxSegmenter::loadConfig(yaml));
    return seg.segment(rgb);
  }
  const cv::Mat ids = readImage(args.at("labels"), cv::IMREAD_UNCHANGED, "label image");
  if (ids.size() != rgb.size()) throw std::runtime_error("label image and image differ in size");
  me::LabelImageSegmenter seg(me::LabelImageSegmenter::loadConfig(args.at("label-map")));
  return seg.segment(ids);
}

me::Vec3d parseUp(const std::string& s) {
  me::Vec3d v;
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf", &v.x(), &v.y(), &v.z()) != 3 || v.norm() < 1e-9) {
    throw UsageError("--up needs three comma-separated numbers, not all zero");
  }
  return v.normalized();
}

void writeOverlay(const std::string& path, const cv::Mat& rgb, const me::CameraModel& cam,
                  const me::Transform& T_C_L, const std::vector<me::PointXyzi>& in,
                  const std::vector<me::SemanticPoint>& out) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  for (std::size_t i = 0; i < in.size(); ++i) {
    me::Vec2d uv;
    const me::Vec3d p_C = T_C_L * me::Vec3d(in[i].x, in[i].y, in[i].z);
    if (!cam.project(p_C, &uv) || !cam.inImage(uv)) continue;
    const me::Rgb c = me::traversabilityColor(out[i].traversability);
    cv::circle(bgr, cv::Point(int(std::lround(uv.x())), int(std::lround(uv.y()))), 1,
               cv::Scalar(c.b * 255, c.g * 255, c.r * 255), cv::FILLED);
  }
  if (!cv::imwrite(path, bgr)) throw std::runtime_error("overlay '" + path + "': cannot write");
}

int run(const std::map<std::string, std::string>& args) {
  const me::CameraModel camera(me::loadCameraInfoYaml(args.at("camera-info")));
  const me::Transform T_C_L = me::loadExtrinsicsYaml(args.at("extrinsics"));
  std::size_t dropped = 0;
  const std::vector<me::PointXyzi> cloud = me::loadLidarCloud(args.at("cloud"), &dropped);
  cv::Mat rgb = readImage(args.at("image"), cv::IMREAD_COLOR, "image");
  cv::cvtColor(rgb, rgb, cv::COLOR_BGR2RGB);
  if (rgb.cols != camera.width() || rgb.rows != camera.height()) {
    throw std::runtime_error("image '" + args.at("image") + "' is " + std::to_string(rgb.cols) +
                             "x" + std::to_string(rgb.rows) + " but the camera info says " +
                             std::to_string(camera.width()) + "x" +
                             std::to_string(camera.height()));
  }
  cv::Mat depth_m;
  if (args.count("depth")) {
    const double scale =
        args.count("depth-scale") ? parseDepthScale(args.at("depth-scale")) : 0.001;
    depth_m = me::depthToMeters(readImage(args.at("depth"), cv::IMREAD_UNCHANGED, "depth"), scale);
    if (depth_m.size() != rgb.size()) throw std::runtime_error("depth and image differ in size");
  }
  const me::Vec3d up_C =
      args.count("up") ? parseUp(args.at("up")) : me::Vec3d(T_C_L.linear() * me::Vec3d::UnitZ());
  const me::Segmentation seg = segment(args, rgb);
  me::SemanticFusion fusion{me::SemanticFusion::Config{}};
  std::vector<me::SemanticPoint> out;
  const me::ProjectionStats s =
      fusion.fuse(seg, depth_m, camera, up_C, cloud, T_C_L, me::Transform::Identity(), &out);
  me::saveSemanticPcd(args.at("out"), out);
  if (args.count("png")) writeOverlay(args.at("png"), rgb, camera, T_C_L, cloud, out);
  std::printf(
      "%zu points (%zu non-finite or out-of-bounds dropped on reading): %zu in the image, %zu "
      "occluded, %zu without a value, %zu labelled\n",
      s.points, dropped, s.in_image, s.occluded, s.no_value, s.labelled);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> args;
  try {
    args = parseArgs(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "semantic_project: " << e.what() << "\n" << kUsage << "\n";
    return 2;
  }
  if (args.count("help")) {
    std::cout << kUsage << "\n";
    return 0;
  }
  try {
    return run(args);
  } catch (const UsageError& e) {
    std::cerr << "semantic_project: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "semantic_project: " << e.what() << "\n";
    return 1;
  }
}
