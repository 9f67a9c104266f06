#include "marsupial_explorer/common/cloud_file.h"

#include "cloud_file_formats.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

namespace me {

CloudFileError::CloudFileError(const std::string& path, const std::string& reason)
    : std::runtime_error("cloud '" + path + "': " + reason), path_(path) {}

namespace cloud_file_detail {

PointSink::PointSink(const CloudFileLimits& limits, bool with_intensity, std::size_t expected,
                     CloudFile* out)
    : max_abs_(limits.max_abs_coordinate_m), with_intensity_(with_intensity), out_(out) {
  out_->points.reserve(expected);
  if (with_intensity_) out_->intensity.reserve(expected);
}

void PointSink::add(double x, double y, double z, double intensity) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    ++out_->dropped_nonfinite;
    return;
  }
  if (std::abs(x) > max_abs_ || std::abs(y) > max_abs_ || std::abs(z) > max_abs_) {
    ++out_->dropped_out_of_bounds;
    return;
  }
  out_->points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  if (with_intensity_) out_->intensity.push_back(static_cast<float>(intensity));
}

std::string readBytes(const std::string& path, std::uint64_t offset, std::uint64_t length) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CloudFileError(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes(static_cast<std::size_t>(length), '\0');
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(&bytes[0], static_cast<std::streamsize>(length));
  if (static_cast<std::uint64_t>(in.gcount()) != length) {
    throw CloudFileError(path, "read failed at byte " + std::to_string(offset + in.gcount()));
  }
  return bytes;
}

double readScalar(const char* p, char kind, int size, bool big_endian) {
  char b[8];
  std::memcpy(b, p, static_cast<std::size_t>(size));
  if (big_endian) std::reverse(b, b + size);
  auto as = [&](auto v) {
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  };
  switch (kind) {
    case 'F':
      return size == 4 ? as(float{}) : as(double{});
    case 'I':
      return size == 1   ? as(std::int8_t{})
             : size == 2 ? as(std::int16_t{})
             : size == 4 ? as(std::int32_t{})
                         : as(std::int64_t{});
    default:
      return size == 1   ? as(std::uint8_t{})
             : size == 2 ? as(std::uint16_t{})
             : size == 4 ? as(std::uint32_t{})
                         : as(std::uint64_t{});
  }
}

bool parseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

CloudFile readKittiBin(const std::string& path, std::uint64_t file_bytes,
                       const CloudFileLimits& limits) {
  if (file_bytes % 16 != 0) {
    throw CloudFileError(path, std::to_string(file_bytes) +
                                   " bytes is not a multiple of 16 (KITTI .bin: float32 x, y, "
                                   "z, intensity per point)");
  }
  const std::uint64_t n = file_bytes / 16;
  if (n > limits.max_points) {
    throw CloudFileError(path, std::to_string(n) + " points is more than the limit of " +
                                   std::to_string(limits.max_points));
  }
  const std::string bytes = readBytes(path, 0, file_bytes);
  CloudFile out;
  out.cols = static_cast<int>(n);
  PointSink sink(limits, true, static_cast<std::size_t>(n), &out);
  for (std::uint64_t i = 0; i < n; ++i) {
    float v[4];
    std::memcpy(v, bytes.data() + 16 * i, sizeof v);
    sink.add(v[0], v[1], v[2], v[3]);
  }
  return out;
}

}  // namespace cloud_file_detail

namespace {

bool endsWithNoCase(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(suffix.begin(), suffix.end(), s.end() - suffix.size(), [](char a, char b) {
    return a == std::tolower(static_cast<unsigned char>(b));
  });
}

}  // namespace

CloudFile loadCloudFile(const std::string& path, const CloudFileLimits& limits) {
  if (!(limits.max_points > 0) || !(limits.max_abs_coordinate_m > 0.0)) {
    throw std::invalid_argument("CloudFileLimits: max_points and max_abs_coordinate_m must be > 0");
  }
  using Reader = CloudFile (*)(const std::string&, std::uint64_t, const CloudFileLimits&);
  Reader read = nullptr;
  if (endsWithNoCase(path, ".pcd")) read = cloud_file_detail::readPcd;
  if (endsWithNoCase(path, ".ply")) read = cloud_file_detail::readPly;
  if (endsWithNoCase(path, ".bin")) read = cloud_file_detail::readKittiBin;
  if (!read) throw CloudFileError(path, "unknown extension (expected .pcd, .ply or KITTI .bin)");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw CloudFileError(path, errno == ENOENT
                                   ? std::string("no such file")
                                   : std::string("cannot stat: ") + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) throw CloudFileError(path, "is a directory, not a cloud file");
  if (!S_ISREG(st.st_mode)) throw CloudFileError(path, "is not a regular file");
  if (st.st_size == 0) throw CloudFileError(path, "is empty (0 bytes)");
  return read(path, static_cast<std::uint64_t>(st.st_size), limits);
}

}  // namespace me
