// Cloud files for the loader's and the tools' tests: writers of valid PCD / PLY / KITTI .bin
// files, one bad file of each class (empty, garbage, directory, lying header, truncated, wrong
// format, no x/y/z), and a runner of a tool with a deadline.
#pragma once

#include "marsupial_explorer/common/types.h"

#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace me {
namespace test {

/// A temporary directory of its own (removed by the caller if wanted).
inline std::string makeTempDir(const std::string& name) {
  std::string templ = "/tmp/me_" + name + "_XXXXXX";
  if (!mkdtemp(&templ[0])) return "/tmp";
  return templ;
}

/// Binary PCD with fields x y z intensity (float32), organised as rows x (n / rows).
inline void writeBinaryPcd(const std::string& path, const std::vector<Vec3f>& pts,
                           const std::vector<float>& intensity, int rows = 1) {
  std::ofstream f(path, std::ios::binary);
  f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
    << "COUNT 1 1 1 1\nWIDTH " << pts.size() / rows << "\nHEIGHT " << rows
    << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.size() << "\nDATA binary\n";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float v[4] = {pts[i].x(), pts[i].y(), pts[i].z(), intensity[i]};
    f.write(reinterpret_cast<const char*>(v), sizeof v);
  }
}

/// ascii PLY with x y z (float) and a face element after the vertices.
inline void writeAsciiPly(const std::string& path, const std::vector<Vec3f>& pts) {
  std::ofstream f(path);
  f.precision(9);
  f << "ply\nformat ascii 1.0\ncomment test\nelement vertex " << pts.size()
    << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : pts) f << p.x() << " " << p.y() << " " << p.z() << "\n";
  f << "3 0 1 2\n";
}

/// KITTI .bin: float32 x y z intensity per point.
inline void writeKittiBin(const std::string& path, const std::vector<Vec3f>& pts,
                          const std::vector<float>& intensity) {
  std::ofstream f(path, std::ios::binary);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float v[4] = {pts[i].x(), pts[i].y(), pts[i].z(), intensity[i]};
    f.write(reinterpret_cast<const char*>(v), sizeof v);
  }
}

struct BadCloudFile {
  std::string kind;  //!< the file class
  std::string path;
};

/// One file of each bad class in `dir`, for .pcd, .ply and .bin where the class applies.
inline std::vector<BadCloudFile> writeBadCloudFiles(const std::string& dir) {
  std::vector<BadCloudFile> out;
  const auto add = [&](const std::string& kind, const std::string& name) {
    out.push_back({kind, dir + "/" + name});
    return dir + "/" + name;
  };
  for (const char* ext : {".pcd", ".ply", ".bin"}) {
    std::ofstream(add("empty", std::string("empty") + ext));
    std::mt19937 rng(7);
    std::ofstream g(add("garbage", std::string("garbage") + ext), std::ios::binary);
    for (int i = 0; i < 1001; ++i) g.put(static_cast<char>(rng() & 0xff));
    mkdir(add("directory", std::string("directory") + ext).c_str(), 0755);
  }
  const std::vector<Vec3f> pts = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {1, 1, 1}};
  const std::vector<float> in = {0, 0, 0, 0};
  // A 260-byte PCD claiming 2e9 points, and one claiming 1000 points within the limit.
  std::ofstream(add("lying header", "lying_huge.pcd"))
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2000000000\n"
      << "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2000000000\nDATA binary\n"
      << std::string(120, '\0');
  std::ofstream(add("lying header", "lying.pcd"))
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000\n"
      << "HEIGHT 1\nPOINTS 1000\nDATA ascii\n1 2 3\n";
  std::ofstream(add("lying header", "lying.ply"))
      << "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
      << "property float x\nproperty float y\nproperty float z\nend_header\n"
      << std::string(48, '\0');
  // Truncated: a valid file cut in the middle of its data.
  const auto truncate = [&](const std::string& path, std::size_t cut) {
    std::ifstream f(path, std::ios::binary);
    std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::ofstream(path, std::ios::binary | std::ios::trunc) << s.substr(0, s.size() - cut);
  };
  writeBinaryPcd(add("truncated", "truncated.pcd"), pts, in);
  truncate(dir + "/truncated.pcd", 20);
  writeAsciiPly(add("truncated", "truncated.ply"), pts);
  truncate(dir + "/truncated.ply", 20);
  writeKittiBin(add("truncated", "truncated.bin"), pts, in);
  truncate(dir + "/truncated.bin", 3);
  // Wrong format: a PLY named .pcd, a PCD named .ply, an unknown extension.
  writeAsciiPly(add("wrong format", "is_ply.pcd"), pts);
  writeBinaryPcd(add("wrong format", "is_pcd.ply"), pts, in);
  writeKittiBin(add("wrong format", "cloud.xyz"), pts, in);
  // Valid files without x, y, z.
  std::ofstream(add("no x/y/z", "no_xyz.pcd"))
      << "VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      << "POINTS 1\nDATA ascii\n1 2 3\n";
  std::ofstream(add("no x/y/z", "no_xyz.ply"))
      << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nproperty float b\n"
      << "end_header\n1 2\n";
  return out;
}

struct ToolRun {
  int exit_code = -1;  //!< -1: killed by a signal (or the deadline)
  std::string output;  //!< stdout and stderr
  double seconds = 0.0;
};

/// Runs `command` (stderr into the output), killed after `kill_after_s`.
inline ToolRun runWithDeadline(const std::string& command, double kill_after_s = 10.0) {
  ToolRun r;
  const std::string cmd =
      "timeout -s KILL " + std::to_string(kill_after_s) + " " + command + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) r.output += buf;
  const int status = pclose(pipe);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (r.exit_code == 137) r.exit_code = -1;  // timeout's KILL
  return r;
}

}  // namespace test
}  // namespace me
