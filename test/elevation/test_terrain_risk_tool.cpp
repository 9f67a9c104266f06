// The terrain_risk tool on files this test writes: a flat patch as .pcd, .ply and .bin gives the
// same grid; one absurd point is dropped, not a reason to refuse the cloud; every bad cloud file
// class exits 1 within 5 s naming the path; bad arguments exit 2.
#include "cloud_file_cases.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace me {
namespace {

std::string tool(const std::string& args) { return std::string(ME_TERRAIN_RISK) + " " + args; }

class TerrainRiskTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(test::makeTempDir("terrain_risk_tool"));
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < 40; ++j) flat_.emplace_back(0.05f * i, 0.05f * j, 0.01f * (i % 2));
    }
  }
  static std::string path(const std::string& name) { return *dir_ + "/" + name; }
  static std::string* dir_;
  static std::vector<Vec3f> flat_;
};
std::string* TerrainRiskTool::dir_ = nullptr;
std::vector<Vec3f> TerrainRiskTool::flat_;

TEST_F(TerrainRiskTool, EveryFormatGivesTheSameGrid) {
  const std::vector<float> in(flat_.size(), 1.f);
  test::writeBinaryPcd(path("flat.pcd"), flat_, in);
  test::writeAsciiPly(path("flat.ply"), flat_);
  test::writeKittiBin(path("flat.bin"), flat_, in);
  std::string first;
  for (const std::string name : {"flat.pcd", "flat.ply", "flat.bin"}) {
    const test::ToolRun r = test::runWithDeadline(
        tool("--cloud " + path(name) + " --resolution 0.1 --out " + path(name + ".grid.pcd")));
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.output;
    ASSERT_NE(r.output.find("terrain_risk: 1600 points"), std::string::npos) << r.output;
    const std::string grid = r.output.substr(r.output.find(" -> "), 40);
    if (first.empty()) first = grid;
    EXPECT_EQ(grid, first) << name;
  }
}

TEST_F(TerrainRiskTool, OneAbsurdOrNanPointIsDroppedNotFatal) {
  std::vector<Vec3f> pts = flat_;
  pts.emplace_back(1e30f, 0.f, 0.f);
  pts.emplace_back(std::nanf(""), 0.f, 0.f);
  test::writeBinaryPcd(path("absurd.pcd"), pts, std::vector<float>(pts.size(), 0.f));
  const test::ToolRun r = test::runWithDeadline(
      tool("--cloud " + path("absurd.pcd") + " --resolution 0.1 --out " + path("absurd.out.pcd")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1600 points (1 non-finite and 1 beyond 1e6 m dropped"),
            std::string::npos)
      << r.output;
}

TEST_F(TerrainRiskTool, EveryBadCloudFileClassExitsOneNamingThePath) {
  for (const test::BadCloudFile& bad : test::writeBadCloudFiles(*dir_)) {
    const test::ToolRun r =
        test::runWithDeadline(tool("--cloud " + bad.path + " --out " + path("o.pcd")));
    EXPECT_EQ(r.exit_code, 1) << bad.kind << " " << bad.path << ": " << r.output;
    EXPECT_NE(r.output.find("cloud '" + bad.path + "'"), std::string::npos) << r.output;
    EXPECT_LT(r.seconds, 5.0) << bad.kind << " " << bad.path;
  }
}

TEST_F(TerrainRiskTool, BadArgumentsExitTwo) {
  EXPECT_EQ(test::runWithDeadline(tool("--cloud x.pcd")).exit_code, 2);  // no --out
  EXPECT_EQ(test::runWithDeadline(tool("--cloud x.pcd --out o.pcd --resolution abc")).exit_code, 2);
  EXPECT_EQ(test::runWithDeadline(tool("--cloud x.pcd --out o.pcd --extent 1,2")).exit_code, 2);
}

}  // namespace
}  // namespace me
