// The offline `colocalize` tool on files this test writes (PCD, PLY, KITTI .bin) from a real
// Luminar scan: a known transform is printed back, non-overlapping scans and unreadable scan files
// (every bad file class, within 5 s) exit 1 with the reason, a bad command line exits 2.
#include "cloud_file_cases.h"
#include "luminar_scans.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

namespace me {
namespace {

std::string tmpPath(const std::string& name) { return ::testing::TempDir() + "colocalize_" + name; }

void writePcd(const std::string& path, const std::vector<Vec3f>& pts) {
  std::ofstream f(path);
  f << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << pts.size()
    << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA ascii\n";
  for (const auto& p : pts) f << p.x() << " " << p.y() << " " << p.z() << "\n";
}

void writePly(const std::string& path, const std::vector<Vec3f>& pts) {
  std::ofstream f(path);
  f << "ply\nformat ascii 1.0\nelement vertex " << pts.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : pts) f << p.x() << " " << p.y() << " " << p.z() << "\n";
}

void writeBin(const std::string& path, const std::vector<Vec3f>& pts) {
  std::ofstream f(path, std::ios::binary);
  for (const auto& p : pts) {
    const float v[4] = {p.x(), p.y(), p.z(), 0.5f};
    f.write(reinterpret_cast<const char*>(v), sizeof v);
  }
}

struct ToolRun {
  int exit_code = -1;
  std::string out;
};

ToolRun runTool(const std::string& args) {
  ToolRun r;
  const std::string cmd = std::string(ME_COLOCALIZE_TOOL) + " " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  char buf[512];
  while (fgets(buf, sizeof buf, pipe.get())) r.out += buf;
  const int status = pclose(pipe.release());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Eigen::Matrix4d parseMatrix(const std::string& out) {
  std::istringstream in(out.substr(out.find("T_target_source =") + 17));
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) in >> M(i / 4, i % 4);
  return M;
}

class ColocalizeTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto scans =
        test::luminarScans(std::string(ME_SHARED_DATA_DIR) + "/luminar_highway_lidar.bag");
    std::vector<Vec3f> source;
    for (const auto& p : scans.at(2)) {
      if (p.allFinite() && p.norm() < 70.0f) source.push_back(p);  // keeps the files small
    }
    std::mt19937 rng(11);
    T_ = makeTransformXyzYaw(2.5, -4.0, 0.15, -2.6);
    const auto target = test::movedCopy(source, T_, 0.02f, &rng);
    writePcd(tmpPath("source.pcd"), source);
    writeBin(tmpPath("target.bin"), target);
    writePly(tmpPath("target.ply"), target);
    std::vector<Vec3f> near, far;  // no common surface (see test_scan_colocalizer)
    for (const auto& p : source) {
      if (p.y() < 25.0f) near.push_back(p);
      if (p.y() >= 30.0f) far.push_back(p);
    }
    writePcd(tmpPath("near.pcd"), near);
    writePcd(tmpPath("far.pcd"), far);
  }
  static Transform T_;
};
Transform ColocalizeTool::T_;

TEST_F(ColocalizeTool, PrintsTheKnownTransform) {
  for (const std::string target : {"target.bin", "target.ply"}) {
    const ToolRun r = runTool("--source " + tmpPath("source.pcd") + " --target " + tmpPath(target));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    Transform T = Transform::Identity();
    T.matrix() = parseMatrix(r.out);
    EXPECT_LT((T.translation() - T_.translation()).norm(), 0.1) << r.out;
    EXPECT_LT(rotationDistance(T, T_), M_PI / 180.0) << r.out;
    EXPECT_NE(r.out.find("fitness "), std::string::npos);
    EXPECT_NE(r.out.find("time "), std::string::npos);
    EXPECT_NE(r.out.find("aligned: "), std::string::npos);
  }
}

TEST_F(ColocalizeTool, StartsFromAnInitialGuess) {
  std::ostringstream init;
  init << T_.translation().x() + 0.3 << "," << T_.translation().y() - 0.2 << ","
       << T_.translation().z() << "," << yawOf(T_) + 0.03;
  const ToolRun r = runTool("--source " + tmpPath("source.pcd") + " --target " +
                            tmpPath("target.bin") + " --init " + init.str());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  Transform T = Transform::Identity();
  T.matrix() = parseMatrix(r.out);
  EXPECT_LT((T.translation() - T_.translation()).norm(), 0.1) << r.out;
}

TEST_F(ColocalizeTool, RefusesScansThatDoNotOverlap) {
  const ToolRun r = runTool("--source " + tmpPath("near.pcd") + " --target " + tmpPath("far.pcd"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("refused"), std::string::npos) << r.out;
}

TEST_F(ColocalizeTool, AnUnreadableScanExitsOneABadCommandLineTwo) {
  ToolRun r = runTool("--source " + tmpPath("missing.pcd") + " --target " + tmpPath("target.bin"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("cloud '" + tmpPath("missing.pcd") + "': no such file"), std::string::npos)
      << r.out;
  r = runTool("--source " + tmpPath("source.pcd") + " --target " + tmpPath("source.xyz"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("unknown extension"), std::string::npos) << r.out;
  r = runTool("--source " + tmpPath("source.pcd") + " --target " + tmpPath("target.bin") +
              " --init 1,2,yaw");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("--init"), std::string::npos) << r.out;
  r = runTool("--source " + tmpPath("source.pcd"));
  EXPECT_EQ(r.exit_code, 2);
  r = runTool("--source " + tmpPath("source.pcd") + " --target " + tmpPath("target.bin") +
              " --feature-voxel 1e-9");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("'feature_voxel_size_m' = 1e-09 must be >= 0.05"), std::string::npos)
      << r.out;
  r = runTool("--source " + tmpPath("source.pcd") + " --target " + tmpPath("target.bin") +
              " --voxel 0.001");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("'voxel_size_m' = 0.001 must be >= 0.05"), std::string::npos) << r.out;
  EXPECT_EQ(runTool("--help").exit_code, 0);
}

// Each bad cloud file class, as the source and as the target: exit 1 within 5 s with the path in
// the message (an empty or garbage PCD crashed the tool, a directory hung it).
TEST_F(ColocalizeTool, EveryBadCloudFileClassExitsOneNamingThePath) {
  const std::string dir = test::makeTempDir("colocalize_bad");
  for (const test::BadCloudFile& bad : test::writeBadCloudFiles(dir)) {
    for (const bool as_source : {true, false}) {
      const std::string args = as_source
                                   ? "--source " + bad.path + " --target " + tmpPath("target.bin")
                                   : "--source " + tmpPath("source.pcd") + " --target " + bad.path;
      const test::ToolRun r = test::runWithDeadline(std::string(ME_COLOCALIZE_TOOL) + " " + args);
      EXPECT_EQ(r.exit_code, 1) << bad.kind << " " << bad.path << ": " << r.output;
      EXPECT_NE(r.output.find("cloud '" + bad.path + "'"), std::string::npos) << r.output;
      EXPECT_LT(r.seconds, 5.0) << bad.kind << " " << bad.path;
    }
  }
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace me
