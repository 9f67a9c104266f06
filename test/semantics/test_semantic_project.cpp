// semantic_project end to end: a KITTI cloud, a label image + map (and the test ONNX network),
// ROS camera YAML, quaternion extrinsics and a depth PNG → the output PCD's label and T^s fields;
// .ply and .pcd clouds alike; bad cloud files (exit 1) and a bad --depth-scale (exit 2) refused.
#include "cloud_file_cases.h"
#include "marsupial_explorer/semantics/point_cloud_io.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace me {
namespace {

const std::string kTool = ME_SEMANTIC_PROJECT;
const std::string kDir = ::testing::TempDir() + "/semantic_project_test";

std::string file(const std::string& name) { return kDir + "/" + name; }

int runTool(const std::string& args, std::string* err = nullptr) {
  const std::string cmd = kTool + " " + args + " >" + file("stdout") + " 2>" + file("stderr");
  const int status = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(file("stderr"));
    *err = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return WEXITSTATUS(status);
}

struct PcdPoint {
  float f[5];
  std::uint8_t label;
};

std::vector<PcdPoint> readSemanticPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, fields;
  while (std::getline(in, line) && line.rfind("DATA", 0) != 0) {
    if (line.rfind("FIELDS", 0) == 0) fields = line;
  }
  EXPECT_EQ(fields, "FIELDS x y z intensity traversability label");
  std::vector<PcdPoint> out;
  PcdPoint p;
  while (in.read(reinterpret_cast<char*>(p.f), 20) && in.read(reinterpret_cast<char*>(&p.label), 1))
    out.push_back(p);
  return out;
}

class SemanticProjectTool : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(std::system(("mkdir -p " + kDir).c_str()), 0);
    std::ofstream(file("cam.yaml")) << "image_width: 64\nimage_height: 48\n"
                                       "camera_matrix: {rows: 3, cols: 3, data: [50, 0, 31.5, 0, "
                                       "50, 23.5, 0, 0, 1]}\n"
                                       "distortion_model: plumb_bob\n"
                                       "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, "
                                       "0, 0, 0]}\n";
    // LiDAR x forward, z up → optical (quaternion of R = [0 -1 0; 0 0 -1; 1 0 0]).
    std::ofstream(file("ext.yaml")) << "translation: [0, 0, 0]\nrotation: [0.5, -0.5, 0.5, 0.5]\n";
    std::ofstream(file("map.yaml")) << "undesirable: [6]\nrough: [10]\noptimal: [20]\n";
    // Left half optimal (id 20, green), right half undesirable (id 6, blue); a wall at 3 m.
    cv::Mat ids(48, 64, CV_8UC1, cv::Scalar(20)), bgr(48, 64, CV_8UC3, cv::Scalar(30, 200, 40));
    ids.colRange(32, 64).setTo(6);
    bgr.colRange(32, 64).setTo(cv::Scalar(230, 30, 20));
    ASSERT_TRUE(cv::imwrite(file("ids.png"), ids));
    ASSERT_TRUE(cv::imwrite(file("rgb.png"), bgr));
    ASSERT_TRUE(cv::imwrite(file("depth.png"), cv::Mat(48, 64, CV_16UC1, cv::Scalar(3000))));
    // Points: left of the axis at 2 m, right at 2 m, behind the wall at 5 m, behind the LiDAR.
    const float pts[4][4] = {{2, 0.5f, 0, 1}, {2, -0.5f, 0, 2}, {5, 0.2f, 0, 3}, {-2, 0, 0, 4}};
    std::ofstream(file("cloud.bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(pts), sizeof(pts));
  }
  std::string common() const {
    return "--cloud " + file("cloud.bin") + " --image " + file("rgb.png") + " --camera-info " +
           file("cam.yaml") + " --extrinsics " + file("ext.yaml") + " --out " + file("out.pcd");
  }
};

TEST_F(SemanticProjectTool, LabelImageWithDepth) {
  std::string err;
  ASSERT_EQ(runTool(common() + " --labels " + file("ids.png") + " --label-map " + file("map.yaml") +
                        " --depth " + file("depth.png") + " --png " + file("overlay.png"),
                    &err),
            0)
      << err;
  const auto pts = readSemanticPcd(file("out.pcd"));
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_EQ(pts[0].label, 3);                           // +y = left in the image: optimal
  EXPECT_NEAR(pts[0].f[4], std::exp(-M_PI / 2), 1e-3);  // a wall: θ = 90° against LiDAR z
  EXPECT_EQ(pts[1].label, 1);
  EXPECT_EQ(pts[2].label, 255);  // occluded by the wall
  EXPECT_TRUE(std::isnan(pts[2].f[4]));
  EXPECT_EQ(pts[3].label, 255);  // behind the camera
  EXPECT_FLOAT_EQ(pts[1].f[3], 2.f);
  EXPECT_FALSE(cv::imread(file("overlay.png")).empty());
}

TEST_F(SemanticProjectTool, OnnxModel) {
  std::string err;
  ASSERT_EQ(runTool(common() + " --model " + std::string(ME_SOURCE_DIR) +
                        "/test/data/semantics/tiny_segmenter.onnx",
                    &err),
            0)
      << err;
  const auto pts = readSemanticPcd(file("out.pcd"));
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_EQ(pts[0].label, 3);  // green: optimal, T^s = 1 without depth (θ = 0)
  EXPECT_NEAR(pts[0].f[4], 1.0f, 1e-6);
  EXPECT_EQ(pts[1].label, 1);  // blue: undesirable, T^s = α = 0.2
  EXPECT_NEAR(pts[1].f[4], 0.2f, 1e-6);
  EXPECT_EQ(pts[2].label, 3);  // no depth: no occlusion test
}

TEST_F(SemanticProjectTool, HelpAndErrors) {
  std::string err;
  EXPECT_EQ(runTool("--help"), 0);
  EXPECT_EQ(runTool("--cloud a.bin", &err), 2);
  EXPECT_NE(err.find("--image is required"), std::string::npos) << err;
  EXPECT_EQ(runTool(common(), &err), 2);  // neither labels nor model
  EXPECT_NE(err.find("either --labels"), std::string::npos) << err;
  EXPECT_EQ(runTool(common() + " --model /nonexistent/x.onnx", &err), 1);
  EXPECT_NE(err.find("/nonexistent/x.yaml"), std::string::npos) << err;
  std::ofstream(file("cam_bad.yaml")) << "image_width: 64\n";
  EXPECT_EQ(runTool("--cloud " + file("cloud.bin") + " --image " + file("rgb.png") +
                        " --camera-info " + file("cam_bad.yaml") + " --extrinsics " +
                        file("ext.yaml") + " --out " + file("o.pcd") + " --model x.onnx",
                    &err),
            1);
  EXPECT_NE(err.find("cam_bad.yaml"), std::string::npos) << err;
}

TEST_F(SemanticProjectTool, DepthScaleMustBePositive) {
  std::string err;
  for (const char* bad : {"-1", "0", "abc", "nan", "1e-3x"}) {
    EXPECT_EQ(
        runTool(common() + " --labels " + file("ids.png") + " --label-map " + file("map.yaml") +
                    " --depth " + file("depth.png") + " --depth-scale " + bad,
                &err),
        2)
        << bad;
    EXPECT_NE(err.find("--depth-scale '" + std::string(bad) + "' must be a number > 0"),
              std::string::npos)
        << err;
  }
  // Refused before any file is read.
  EXPECT_EQ(runTool("--cloud x.bin --image x.png --camera-info x.yaml --extrinsics x.yaml --out "
                    "o.pcd --model x.onnx --depth-scale -1",
                    &err),
            2);
  EXPECT_NE(err.find("--depth-scale '-1'"), std::string::npos) << err;
}

// Each bad cloud file class: exit 1 within 5 s with the path in the message (an empty or garbage
// PCD crashed the tool, a directory hung it).
TEST_F(SemanticProjectTool, EveryBadCloudFileClassExitsOneNamingThePath) {
  const std::string labels = " --labels " + file("ids.png") + " --label-map " + file("map.yaml");
  for (const test::BadCloudFile& bad : test::writeBadCloudFiles(kDir)) {
    const test::ToolRun r =
        test::runWithDeadline(kTool + " --cloud " + bad.path + " --image " + file("rgb.png") +
                              " --camera-info " + file("cam.yaml") + " --extrinsics " +
                              file("ext.yaml") + " --out " + file("o.pcd") + labels);
    EXPECT_EQ(r.exit_code, 1) << bad.kind << " " << bad.path << ": " << r.output;
    EXPECT_NE(r.output.find("cloud '" + bad.path + "'"), std::string::npos) << r.output;
    EXPECT_LT(r.seconds, 5.0) << bad.kind << " " << bad.path;
  }
}

TEST_F(SemanticProjectTool, PlyAndPcdCloudsAreProjectedAsTheBin) {
  const std::vector<Vec3f> pts = {{2, 0.5f, 0}, {2, -0.5f, 0}, {5, 0.2f, 0}, {-2, 0, 0}};
  test::writeAsciiPly(file("cloud.ply"), pts);
  test::writeBinaryPcd(file("cloud.pcd"), pts, {1, 2, 3, 4});
  const std::string rest = " --image " + file("rgb.png") + " --camera-info " + file("cam.yaml") +
                           " --extrinsics " + file("ext.yaml") + " --labels " + file("ids.png") +
                           " --label-map " + file("map.yaml");
  ASSERT_EQ(runTool("--cloud " + file("cloud.bin") + " --out " + file("bin.pcd") + rest), 0);
  const auto ref = readSemanticPcd(file("bin.pcd"));
  for (const std::string name : {"cloud.ply", "cloud.pcd"}) {
    ASSERT_EQ(runTool("--cloud " + file(name) + " --out " + file(name + ".out.pcd") + rest), 0);
    const auto got = readSemanticPcd(file(name + ".out.pcd"));
    ASSERT_EQ(got.size(), ref.size()) << name;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      EXPECT_EQ(got[i].label, ref[i].label) << name << " " << i;
      EXPECT_EQ(std::memcmp(got[i].f, ref[i].f, 12), 0) << name << " " << i;  // x y z
    }
  }
}

}  // namespace
}  // namespace me
