// The tsdf_integrate tool: PCD scans of the analytic cylinder world with poses (map checked
// against the true signed distance, OctoMap comparison line), KITTI .bin scans, the real Luminar
// recording from a bag, PLY scans, and bad arguments (exit 2) and every bad cloud file class
// (exit 1, within 5 s) refused with a message.
#include "analytic_world.h"
#include "cloud_file_cases.h"

#include "marsupial_explorer/tsdf/map_io.h"
#include "marsupial_explorer/tsdf/map_queries.h"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>

namespace me {
namespace {

struct Result {
  int status = -1;
  std::string output;
};

/// `prefix` runs before the tool in the same shell (e.g. a ulimit).
Result run(const std::string& args, const std::string& prefix = "") {
  const std::string cmd = prefix + std::string(ME_TSDF_INTEGRATE) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p) != nullptr) r.output += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string tempDir() {
  char dir[] = "/tmp/me_tsdf_integrate_XXXXXX";
  return mkdtemp(dir) ? std::string(dir) : std::string();
}

void writePcd(const std::string& path, const std::vector<Vec3f>& pts, int rows, int cols) {
  std::ofstream f(path);
  f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << cols
    << "\nHEIGHT " << rows << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size()
    << "\nDATA ascii\n";
  for (const Vec3f& p : pts) f << p.x() << " " << p.y() << " " << p.z() << "\n";
}

TEST(TsdfIntegrateTool, PcdScansWithPosesMatchTheWorldAndCompareWithOctomap) {
  const std::string dir = tempDir();
  ASSERT_FALSE(dir.empty());
  test::CylinderOnPlane world;
  test::LidarModel lidar;
  lidar.rows = 32;
  lidar.cols = 512;
  lidar.max_range_m = 30.0;
  std::string scans;
  std::ofstream poses(dir + "/poses.txt");
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * M_PI * i / 3;
    const Transform T = makeTransformXyzYaw(3.5 * std::cos(a), 3.5 * std::sin(a), 1.2, a + M_PI);
    const std::string path = dir + "/scan" + std::to_string(i) + ".pcd";
    writePcd(path, test::simulateScan(world, T, lidar), lidar.rows, lidar.cols);
    scans += " " + path;
    const Eigen::Quaterniond q(T.linear());
    poses << T.translation().x() << " " << T.translation().y() << " " << T.translation().z() << " "
          << q.x() << " " << q.y() << " " << q.z() << " " << q.w() << "\n";
  }
  poses.close();
  const Result r = run("--scans" + scans + " --poses " + dir + "/poses.txt --voxel 0.1 --out " +
                       dir + "/map.tsdf --octomap " + dir + "/map.bt --compare-octomap");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("scan 2 ("), std::string::npos) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("ratio: ([0-9.]+)"))) << r.output;
  EXPECT_GT(std::stod(m[1]), 1.0) << r.output;  // faster than OctoMap on the same scans
  Layer layer(Layer::Config{0.1, 8});
  loadLayer(dir + "/map.tsdf", &layer);
  MapQueries q(layer, MapQueries::Config{});
  std::size_t occupied = 0, near = 0;
  for (const auto& kv : layer.blocks()) {
    for (std::size_t i = 0; i < kv.second->voxelCount(); ++i) {
      if (q.state(&kv.second->voxel(i)) != VoxelState::kOccupied) continue;
      ++occupied;
      // Occupied = fused distance below half a voxel: on a surface or inside a solid, never in
      // true free space beyond a voxel.
      near += world.signedDistance(layer.voxelCenter(layer.globalIndex(kv.first, i))) < 0.1;
    }
  }
  ASSERT_GT(occupied, 1000u);
  EXPECT_GT(static_cast<double>(near) / occupied, 0.98);
  octomap::OcTree tree(dir + "/map.bt");
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.1);
  std::system(("rm -rf " + dir).c_str());
}

TEST(TsdfIntegrateTool, KittiBinScansAtTheOrigin) {
  const std::string dir = tempDir();
  test::CylinderOnPlane world;
  world.center = Vec2d(4.0, 0.0);
  test::LidarModel lidar;
  lidar.rows = 16;
  lidar.cols = 256;
  const auto pts = test::simulateScan(world, makeTransformXyzYaw(0, 0, 1.0, 0), lidar);
  std::ofstream f(dir + "/000000.bin", std::ios::binary);
  for (const Vec3f& p : pts) {
    if (!p.allFinite()) continue;
    const float v[4] = {p.x(), p.y(), p.z(), 0.5f};
    f.write(reinterpret_cast<const char*>(v), sizeof(v));
  }
  f.close();
  const Result ok = run("--scans " + dir + "/000000.bin --voxel 0.2 --rows 16 --cols 256");
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("tsdf: 1 scans"), std::string::npos) << ok.output;
  std::ofstream(dir + "/bad.bin") << "12345";
  const Result bad = run("--scans " + dir + "/bad.bin");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.output.find("not a multiple of 16"), std::string::npos) << bad.output;
  std::system(("rm -rf " + dir).c_str());
}

TEST(TsdfIntegrateTool, RealLuminarBag) {
  const Result r = run("--bag " + std::string(ME_SHARED_DATA_DIR) +
                       "/luminar_highway_lidar.bag --topic /luminar_pointcloud --voxel 0.2 "
                       "--max-range 30 --compare-octomap");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("no TF in the bag"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("scan 4 ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ratio: "), std::string::npos) << r.output;
}

TEST(TsdfIntegrateTool, BadInputIsRefusedWithAMessage) {
  Result r = run("--scans /nonexistent/a.pcd");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cloud '/nonexistent/a.pcd': no such file"), std::string::npos)
      << r.output;
  r = run("--scans x.pcd --voxel -1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--voxel must be > 0"), std::string::npos) << r.output;
  r = run("--scans x.pcd --voxel 1e-6");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--voxel 1e-06 m is below the limit of 0.01 m"), std::string::npos)
      << r.output;
  r = run("--bag x.bag");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--bag needs --topic"), std::string::npos) << r.output;
  r = run("");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(run("--voxel abc").status, 2);
  EXPECT_EQ(run("--help").status, 0);
}

// Each bad cloud file class: exit 1 within 5 s with the path in the message (an empty or garbage
// PCD crashed the tool, a directory hung it, a lying header allocated gigabytes).
TEST(TsdfIntegrateTool, EveryBadCloudFileClassExitsOneNamingThePath) {
  const std::string dir = test::makeTempDir("tsdf_integrate_bad");
  for (const test::BadCloudFile& bad : test::writeBadCloudFiles(dir)) {
    const test::ToolRun r =
        test::runWithDeadline(std::string(ME_TSDF_INTEGRATE) + " --scans " + bad.path);
    EXPECT_EQ(r.exit_code, 1) << bad.kind << " " << bad.path << ": " << r.output;
    EXPECT_NE(r.output.find("cloud '" + bad.path + "'"), std::string::npos) << r.output;
    EXPECT_LT(r.seconds, 5.0) << bad.kind << " " << bad.path;
  }
  std::system(("rm -rf " + dir).c_str());
}

TEST(TsdfIntegrateTool, PlyScansAreIntegrated) {
  const std::string dir = test::makeTempDir("tsdf_integrate_ply");
  test::CylinderOnPlane world;
  test::LidarModel lidar;
  lidar.rows = 16;
  lidar.cols = 256;
  std::vector<Vec3f> pts;
  for (const Vec3f& p : test::simulateScan(world, makeTransformXyzYaw(0, 0, 1.0, 0), lidar)) {
    if (p.allFinite()) pts.push_back(p);
  }
  test::writeAsciiPly(dir + "/scan.ply", pts);
  const Result r = run("--scans " + dir + "/scan.ply --voxel 0.2 --rows 16 --cols 256");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(
      r.output.find("scan 0 (" + dir + "/scan.ply): " + std::to_string(pts.size()) + " points"),
      std::string::npos)
      << r.output;
  std::system(("rm -rf " + dir).c_str());
}

std::string readAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// --out / --octomap on a nearly full disk (a file size limit of 20 KiB, SIGXFSZ ignored so the
// write fails with EFBIG as on a full disk): exit 1 naming the path, old files byte-identical, no
// temp file; an output path that is a directory is refused.
TEST(TsdfIntegrateTool, AFailedOutputWriteLeavesTheOldFilesAndNoTempFile) {
  const std::string dir = tempDir();
  test::CylinderOnPlane world;
  world.center = Vec2d(4.0, 0.0);
  test::LidarModel lidar;
  lidar.rows = 16;
  lidar.cols = 256;
  const auto pts = test::simulateScan(world, makeTransformXyzYaw(0, 0, 1.0, 0), lidar);
  {
    std::ofstream f(dir + "/000000.bin", std::ios::binary);
    for (const Vec3f& p : pts) {
      if (!p.allFinite()) continue;
      const float v[4] = {p.x(), p.y(), p.z(), 0.5f};
      f.write(reinterpret_cast<const char*>(v), sizeof(v));
    }
  }
  const std::string scan = "--scans " + dir + "/000000.bin --voxel 0.1 --rows 16 --cols 256";
  const std::string map = dir + "/map.tsdf", bt = dir + "/map.bt";
  std::ofstream(map) << "the previous map";
  Result r = run(scan + " --out " + map, "trap '' XFSZ; ulimit -f 40; exec ");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("TSDF map not saved: writing '" + map + "' failed"), std::string::npos)
      << r.output;
  EXPECT_EQ(readAll(map), "the previous map");
  r = run(scan + " --out " + dir, "");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("is a directory"), std::string::npos) << r.output;
  // The same scan unlimited: written, and the .bt export replaces an old one.
  std::ofstream(bt) << "an old octomap";
  r = run(scan + " --out " + map + " --octomap " + bt);
  ASSERT_EQ(r.status, 0) << r.output;
  Layer layer(Layer::Config{0.1, 8});
  loadLayer(map, &layer);
  EXPECT_GT(layer.blockCount(), 0u);
  EXPECT_NE(readAll(bt), "an old octomap");
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"000000.bin", "map.bt", "map.tsdf"}));
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace
}  // namespace me
