// terrain_risk's outputs (--out PCD, --png) are written atomically: a failed write (a nearly full
// disk: a file size limit with SIGXFSZ ignored, so writes fail with EFBIG) exits 1 naming the path,
// leaves the old files byte-identical and no temp file; a directory as output is refused.
#include "../common/temp_dir.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace me {
namespace {

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& args, const std::string& prefix = "") {
  const std::string cmd = prefix + std::string(ME_TERRAIN_RISK) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  while (fgets(buf, sizeof(buf), p) != nullptr) r.output += buf;
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// A flat 6 m × 6 m floor, one point every 2 cm (90 000 points; the 0.05 m grid has 14 400 cells).
void writeFloorPcd(const std::string& path) {
  std::ofstream f(path);
  const int n = 300;
  f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH "
    << n * n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n * n << "\nDATA ascii\n";
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) f << 0.02 * i << " " << 0.02 * j << " 0\n";
  }
}

TEST(TerrainRiskOutput, AFailedWriteLeavesTheOldFilesAndNoTempFile) {
  test::TempDir dir;
  const std::string cloud = dir.file("floor.pcd");
  writeFloorPcd(cloud);
  const std::string grid = dir.file("grid.pcd"), png = dir.file("grid.png");
  test::writeText(grid, "the previous grid");
  test::writeText(png, "the previous png");
  const std::string args = "--cloud " + cloud + " --resolution 0.05 --out " + grid;
  // 14 400 cells × 32 bytes ≈ 460 KB of PCD; the limit is 20-40 KiB (sh counts 512 or 1024 B).
  Result r = run(args + " --png " + png, "trap '' XFSZ; ulimit -f 40; exec ");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("PCD not written: writing '" + grid + "' failed"), std::string::npos)
      << r.output;
  EXPECT_EQ(test::readText(grid), "the previous grid");
  EXPECT_EQ(test::readText(png), "the previous png");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"floor.pcd", "grid.pcd", "grid.png"}));

  r = run(args + " --png " + png);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(test::readText(grid).rfind("# .PCD", 0), 0u);
  EXPECT_EQ(test::readText(png).substr(1, 3), "PNG");  // OpenCV chose PNG from the temp's name
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"floor.pcd", "grid.pcd", "grid.png"}));
}

TEST(TerrainRiskOutput, ADirectoryAsOutputIsRefusedNamingIt) {
  test::TempDir dir;
  const std::string cloud = dir.file("floor.pcd");
  writeFloorPcd(cloud);
  Result r = run("--cloud " + cloud + " --resolution 0.05 --out " + dir.path());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("'" + dir.path() + "' is a directory"), std::string::npos) << r.output;
  r = run("--cloud " + cloud + " --resolution 0.05 --out " + dir.file("grid.pcd") + " --png " +
          dir.path());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("PNG not written"), std::string::npos) << r.output;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"floor.pcd", "grid.pcd"}));
}

}  // namespace
}  // namespace me
