// Calibration and cloud files of semantic_project: ROS camera_calibration YAML, both extrinsics
// forms, KITTI .bin and the semantic PCD.
#include "marsupial_explorer/common/transform.h"
#include "marsupial_explorer/semantics/calibration_io.h"
#include "marsupial_explorer/semantics/point_cloud_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace me {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationIo, ReadsRosCameraCalibrationYaml) {
  const auto path = write("cam.yaml",
                          "image_width: 640\nimage_height: 480\ncamera_name: color\n"
                          "camera_matrix:\n  rows: 3\n  cols: 3\n"
                          "  data: [613.2, 0, 319.9, 0, 613.4, 239.2, 0, 0, 1]\n"
                          "distortion_model: plumb_bob\n"
                          "distortion_coefficients:\n  rows: 1\n  cols: 5\n"
                          "  data: [0.1, -0.2, 0.001, 0.002, 0.0]\n"
                          "rectification_matrix:\n  rows: 3\n  cols: 3\n"
                          "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n");
  const CameraModel::Config c = loadCameraInfoYaml(path);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_DOUBLE_EQ(c.fx, 613.2);
  EXPECT_DOUBLE_EQ(c.fy, 613.4);
  EXPECT_DOUBLE_EQ(c.cx, 319.9);
  EXPECT_DOUBLE_EQ(c.cy, 239.2);
  EXPECT_EQ(c.distortion_model, "plumb_bob");
  ASSERT_EQ(c.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(c.distortion[1], -0.2);
}

TEST(CalibrationIo, CameraErrorsNameFileAndKey) {
  auto path = write("cam_bad.yaml", "image_width: 640\nimage_height: 480\n");
  std::string e = errorOf([&] { loadCameraInfoYaml(path); });
  EXPECT_NE(e.find("cam_bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("camera_matrix"), std::string::npos) << e;
  path = write("cam_zero.yaml",
               "image_width: 640\nimage_height: 480\ncamera_matrix: {data: [0, 0, 320, 0, 0, 240, "
               "0, 0, 1]}\n");
  e = errorOf([&] { loadCameraInfoYaml(path); });
  EXPECT_NE(e.find("fx"), std::string::npos) << e;
  e = errorOf([&] { loadCameraInfoYaml("/nonexistent/cam.yaml"); });
  EXPECT_NE(e.find("/nonexistent/cam.yaml"), std::string::npos) << e;
}

TEST(CalibrationIo, BothExtrinsicsFormsAgree) {
  const Transform T = makeTransform(Vec3d(0.1, -0.2, 0.3), Quatd(0.5, -0.5, 0.5, -0.5));
  std::ostringstream m;
  m << "T_camera_lidar: [";
  for (int i = 0; i < 16; ++i) m << (i ? ", " : "") << T.matrix()(i / 4, i % 4);
  m << "]\n";
  const Transform A = loadExtrinsicsYaml(write("ext_m.yaml", m.str()));
  const Transform B = loadExtrinsicsYaml(
      write("ext_q.yaml", "translation: [0.1, -0.2, 0.3]\nrotation: [-0.5, 0.5, -0.5, 0.5]\n"));
  EXPECT_LT((A.matrix() - T.matrix()).norm(), 1e-5);
  EXPECT_LT((B.matrix() - T.matrix()).norm(), 1e-9);
  std::string e =
      errorOf([&] { loadExtrinsicsYaml(write("ext_bad.yaml", "T_camera_lidar: [1, 2]\n")); });
  EXPECT_NE(e.find("ext_bad.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 16"), std::string::npos) << e;
  e = errorOf([&] { loadExtrinsicsYaml(write("ext_none.yaml", "foo: 1\n")); });
  EXPECT_NE(e.find("translation"), std::string::npos) << e;
  e = errorOf([&] {
    loadExtrinsicsYaml(write("ext_skew.yaml",
                             "T_camera_lidar: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"));
  });
  EXPECT_NE(e.find("orthonormal"), std::string::npos) << e;
}

TEST(PointCloudIo, KittiBinInAndSemanticPcdOutReadBack) {
  const std::string bin = ::testing::TempDir() + "/cloud.bin";
  const float data[12] = {1, 2, 3, 0.5f, NAN, 0, 0, 1, -1, -2, -3, 0.25f};
  std::ofstream(bin, std::ios::binary).write(reinterpret_cast<const char*>(data), sizeof(data));
  std::size_t dropped = 0;
  const auto points = loadLidarCloud(bin, &dropped);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(dropped, 1u);
  EXPECT_FLOAT_EQ(points[1].z, -3.f);
  EXPECT_FLOAT_EQ(points[1].intensity, 0.25f);
  std::ofstream(bin, std::ios::binary | std::ios::app).write("xyz", 3);
  EXPECT_NE(errorOf([&] { loadLidarCloud(bin); }).find("multiple of 16"), std::string::npos);

  const std::string pcd = ::testing::TempDir() + "/sem.pcd";
  std::vector<SemanticPoint> out(2);
  out[0] = SemanticPoint{1, 2, 3, 4, 0.5f, 3};
  out[1] = SemanticPoint{5, 6, 7, 8, kUnknownF, kNoTerrainClass};
  saveSemanticPcd(pcd, out);
  const auto back = loadLidarCloud(pcd);  // NaN traversability is not a NaN position: both kept
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FLOAT_EQ(back[1].x, 5.f);
  EXPECT_FLOAT_EQ(back[1].intensity, 8.f);
}

}  // namespace
}  // namespace me
