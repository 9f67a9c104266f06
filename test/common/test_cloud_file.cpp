// The cloud file loader over the file classes: valid PCD (ascii, binary, binary_compressed),
// PLY (ascii, binary) and KITTI .bin read back exactly; every bad class refused with the path
// and a reason, quickly and without a large allocation; bad points dropped and counted.
#include "cloud_file_cases.h"
#include "marsupial_explorer/common/cloud_file.h"

#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <new>

// The largest single allocation of this test binary since the last reset: operator new is
// replaced (for the whole binary; the default new[] calls it too).
static std::atomic<std::size_t> g_largest_allocation{0};
void* operator new(std::size_t n) {
  std::size_t seen = g_largest_allocation.load();
  while (n > seen && !g_largest_allocation.compare_exchange_weak(seen, n)) {
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace me {
namespace {

class CloudFileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = new std::string(test::makeTempDir("cloud_file")); }
  static std::string path(const std::string& name) { return *dir_ + "/" + name; }
  static std::string* dir_;

  const std::vector<Vec3f> pts_ = {{1.5f, -2.25f, 3.125f},   {-100.f, 0.f, 1e-3f},
                                   {12345.678f, -0.5f, 2.f}, {0.f, 0.f, 0.f},
                                   {7.f, 8.f, -9.f},         {1.f, 2.f, 3.f}};
  const std::vector<float> in_ = {0.f, 1.f, 2.5f, 3.f, 4.f, 5.f};
};
std::string* CloudFileTest::dir_ = nullptr;

void expectExact(const CloudFile& c, const std::vector<Vec3f>& pts) {
  ASSERT_EQ(c.points.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(c.points[i], pts[i]) << i;
  EXPECT_EQ(c.dropped(), 0u);
}

TEST_F(CloudFileTest, BinaryPcdRoundTripIsExactAndKeepsTheLayout) {
  test::writeBinaryPcd(path("a.pcd"), pts_, in_, 2);
  const CloudFile c = loadCloudFile(path("a.pcd"));
  expectExact(c, pts_);
  EXPECT_EQ(c.intensity, in_);
  EXPECT_EQ(c.rows, 2);
  EXPECT_EQ(c.cols, 3);
}

TEST_F(CloudFileTest, AsciiPcdWithPaddingFieldsAndDoubles) {
  std::ofstream(path("b.pcd")) << "# comment\nVERSION .7\nFIELDS _ x y z rgb\nSIZE 1 8 8 8 4\n"
                               << "TYPE U F F F U\nCOUNT 3 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                               << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                               << "0 0 0 1.5 -2.25 3.125 7\n\n1 1 1 -100 0 0.001 8\n";
  const CloudFile c = loadCloudFile(path("b.pcd"));
  expectExact(c, {pts_[0], pts_[1]});
  EXPECT_TRUE(c.intensity.empty());
}

TEST_F(CloudFileTest, PcdFilesWrittenByPclAreReadExactly) {
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    pcl::PointXYZI p;
    p.x = pts_[i].x();
    p.y = pts_[i].y();
    p.z = pts_[i].z();
    p.intensity = in_[i];
    cloud.push_back(p);
  }
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path("pcl_c.pcd"), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(path("pcl_b.pcd"), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileASCII(path("pcl_a.pcd"), cloud), 0);
  for (const std::string name : {"pcl_c.pcd", "pcl_b.pcd", "pcl_a.pcd"}) {
    const CloudFile c = loadCloudFile(path(name));
    expectExact(c, pts_);
    EXPECT_EQ(c.intensity, in_) << name;
  }
}

TEST_F(CloudFileTest, TheSharedRecordingIsRead) {
  // Binary, with a 4-byte padding field after x y z.
  const CloudFile c = loadCloudFile(std::string(ME_SHARED_DATA_DIR) + "/flat_ground_noisy.pcd");
  EXPECT_EQ(c.points.size() + c.dropped(), 56423u);
  EXPECT_GT(c.points.size(), 50000u);
}

TEST_F(CloudFileTest, PlyAsciiAndBinaryRoundTripsAreExact) {
  test::writeAsciiPly(path("a.ply"), pts_);
  expectExact(loadCloudFile(path("a.ply")), pts_);
  std::ofstream f(path("b.ply"), std::ios::binary);
  f << "ply\nformat binary_little_endian 1.0\nelement camera 1\nproperty uchar id\n"
    << "element vertex " << pts_.size() << "\nproperty double x\nproperty float y\n"
    << "property float z\nproperty float intensity\nend_header\n";
  f.put(9);  // the camera record, skipped
  for (std::size_t i = 0; i < pts_.size(); ++i) {
    const double x = pts_[i].x();
    const float rest[3] = {pts_[i].y(), pts_[i].z(), in_[i]};
    f.write(reinterpret_cast<const char*>(&x), 8);
    f.write(reinterpret_cast<const char*>(rest), 12);
  }
  f.close();
  const CloudFile c = loadCloudFile(path("b.ply"));
  expectExact(c, pts_);
  EXPECT_EQ(c.intensity, in_);
}

TEST_F(CloudFileTest, KittiBinRoundTripIsExact) {
  test::writeKittiBin(path("a.BIN"), pts_, in_);
  const CloudFile c = loadCloudFile(path("a.BIN"));
  expectExact(c, pts_);
  EXPECT_EQ(c.intensity, in_);
}

TEST_F(CloudFileTest, NonFiniteAndAbsurdPointsAreDroppedAndCounted) {
  std::vector<Vec3f> pts = pts_;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pts.push_back({nan, 0.f, 0.f});
  pts.push_back({0.f, std::numeric_limits<float>::infinity(), 0.f});
  pts.push_back({1e30f, 0.f, 0.f});
  pts.push_back({0.f, 0.f, -2e6f});
  std::vector<float> in = in_;
  in.resize(pts.size(), 9.f);
  for (const std::string name : {"d.pcd", "d.bin"}) {
    if (name == "d.pcd") test::writeBinaryPcd(path(name), pts, in);
    if (name == "d.bin") test::writeKittiBin(path(name), pts, in);
    const CloudFile c = loadCloudFile(path(name));
    expectExact(CloudFile{c.points, {}, 1, 0, 0, 0}, pts_);
    EXPECT_EQ(c.intensity, in_) << name;
    EXPECT_EQ(c.dropped_nonfinite, 2u) << name;
    EXPECT_EQ(c.dropped_out_of_bounds, 2u) << name;
  }
  CloudFileLimits tight;
  tight.max_abs_coordinate_m = 100.0;
  EXPECT_EQ(loadCloudFile(path("d.bin"), tight).dropped_out_of_bounds, 3u);  // and 12345.678
}

TEST_F(CloudFileTest, EveryBadFileClassIsRefusedWithItsPathQuickly) {
  for (const test::BadCloudFile& bad : test::writeBadCloudFiles(*dir_)) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      loadCloudFile(bad.path);
      ADD_FAILURE() << bad.kind << " " << bad.path << " was accepted";
    } catch (const CloudFileError& e) {
      EXPECT_EQ(e.path(), bad.path);
      EXPECT_NE(std::string(e.what()).find("'" + bad.path + "': "), std::string::npos) << e.what();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(s, 1.0) << bad.kind << " " << bad.path;
  }
}

std::string errorOf(const std::string& path, const CloudFileLimits& limits = {}) {
  try {
    loadCloudFile(path, limits);
  } catch (const CloudFileError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST_F(CloudFileTest, TheReasonSaysWhatIsWrong) {
  test::writeBadCloudFiles(*dir_);
  const auto has = [&](const std::string& name, const std::string& text) {
    const std::string e = errorOf(path(name));
    EXPECT_NE(e.find(text), std::string::npos) << name << ": " << e;
  };
  has("missing.pcd", "no such file");
  has("directory.pcd", "is a directory");
  has("empty.ply", "is empty");
  has("garbage.pcd", "not a PCD file");
  has("garbage.ply", "not a PLY file");
  has("garbage.bin", "not a multiple of 16");
  has("lying_huge.pcd", "more than the limit of 50000000");
  has("lying.pcd", "claims 1000 points");
  has("lying.ply", "more than the limit");
  has("truncated.pcd", "(truncated)");
  has("truncated.ply", "(truncated)");
  has("is_ply.pcd", "not a PCD file");
  has("is_pcd.ply", "not a PLY file");
  has("cloud.xyz", "unknown extension");
  has("no_xyz.pcd", "no float x, y, z fields (FIELDS a b c)");
  has("no_xyz.ply", "no float x, y, z");
  EXPECT_NE(errorOf("/dev/null").find("unknown extension"), std::string::npos);
  EXPECT_NE(errorOf(path("missing.xyz")).find("unknown extension"), std::string::npos);
  unlink(path("zero.bin").c_str());
  ASSERT_EQ(symlink("/dev/zero", path("zero.bin").c_str()), 0);  // endless: never read
  EXPECT_NE(errorOf(path("zero.bin")).find("not a regular file"), std::string::npos);
  CloudFileLimits few;
  few.max_points = 3;
  test::writeKittiBin(path("e.bin"), pts_, in_);
  EXPECT_NE(errorOf(path("e.bin"), few).find("6 points is more than the limit of 3"),
            std::string::npos);
}

TEST_F(CloudFileTest, BytesAfterBinaryPcdDataAreIgnoredAndOneMissingByteIsNot) {
  test::writeBinaryPcd(path("f.pcd"), pts_, in_);
  std::ofstream(path("f.pcd"), std::ios::app) << "xyz";
  expectExact(loadCloudFile(path("f.pcd")), pts_);
  test::writeBinaryPcd(path("g.pcd"), pts_, in_);
  std::ifstream f(path("g.pcd"), std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::ofstream(path("g.pcd"), std::ios::trunc | std::ios::binary) << s.substr(0, s.size() - 1);
  EXPECT_NE(errorOf(path("g.pcd")).find("95 bytes after its header (truncated)"), std::string::npos)
      << errorOf(path("g.pcd"));
}

// Found by fuzz_pcd (docs/fuzzing.md): a PCD of a few hundred bytes whose header claims 40
// million points (within the 50 million limit) had its points reserved (~640 MB) before the file's
// size was compared with the claim, and a binary_compressed one had its decompressed size (~640
// MB) allocated and zeroed from a 40-byte compressed block. Both are refused before any large
// allocation now.
TEST_F(CloudFileTest, ALyingHeaderIsRefusedBeforeAnyLargeAllocation) {
  const std::string head =
      "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
      "WIDTH 40000000\nHEIGHT 1\nPOINTS 40000000\n";
  std::ofstream(path("claims_ascii.pcd")) << head << "DATA ascii\n1 2 3 4\n";
  std::ofstream(path("claims_binary.pcd"), std::ios::binary) << head << "DATA binary\n"
                                                             << std::string(64, '\0');
  std::string lzf(40, '\0');
  for (int i = 0; i < 40; i += 4) lzf[i] = 2;  // literal runs of 3 bytes: valid LZF
  const std::uint32_t sizes[2] = {40, 40000000u * 16u};
  std::ofstream(path("claims_compressed.pcd"), std::ios::binary)
      << head << "DATA binary_compressed\n"
      << std::string(reinterpret_cast<const char*>(sizes), 8) << lzf;
  const std::pair<const char*, const char*> cases[] = {
      {"claims_ascii.pcd", "bytes of ascii data"},
      {"claims_binary.pcd", "(truncated)"},
      {"claims_compressed.pcd", "the compressed block says 640000000 bytes from 40"}};
  for (const auto& [name, why] : cases) {
    g_largest_allocation = 0;
    const std::string e = errorOf(path(name));
    EXPECT_NE(e.find(why), std::string::npos) << name << ": " << e;
    EXPECT_LT(g_largest_allocation.load(), std::size_t{1} << 20) << name;
  }
}

// Seeded byte-level mutations of valid files (bytes overwritten, files cut short): each one
// loads or is refused with a CloudFileError, never a crash, a hang or another exception.
TEST_F(CloudFileTest, MutatedFilesLoadOrAreRefused) {
  test::writeBinaryPcd(path("m.pcd"), pts_, in_);
  test::writeAsciiPly(path("m.ply"), pts_);
  std::ofstream(path("ma.pcd")) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                << "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
                                << "1 2 3\n4 5 6\n";
  std::mt19937 rng(2026);
  std::size_t loaded = 0, refused = 0;
  for (const std::string name : {"m.pcd", "m.ply", "ma.pcd"}) {
    std::ifstream f(path(name), std::ios::binary);
    const std::string valid((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    for (int i = 0; i < 300; ++i) {
      std::string bytes = valid;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) {
        const char pool[] = "0123456789 \n-x.#\xff";
        bytes[rng() % bytes.size()] =
            rng() % 2 ? static_cast<char>(rng()) : pool[rng() % (sizeof pool - 1)];
      }
      if (rng() % 4 == 0) bytes.resize(rng() % bytes.size());
      const std::string mutated = path("mut_" + name);
      std::ofstream(mutated, std::ios::binary | std::ios::trunc) << bytes;
      try {
        const CloudFile c = loadCloudFile(mutated);
        EXPECT_LE(c.points.size(), 1000u);
        ++loaded;
      } catch (const CloudFileError&) {
        ++refused;
      }
    }
  }
  EXPECT_GT(loaded, 0u);
  EXPECT_GT(refused, 0u);
}

}  // namespace
}  // namespace me
