// Internal to the cloud file loader (cloud_file.h): the per-format readers and what they share.
// Each reader gets a regular, non-empty file and its size, checks its header against the size
// and the limits before allocating, and throws CloudFileError naming the path.
#pragma once

#include "marsupial_explorer/common/cloud_file.h"

#include <cstdint>
#include <string>

namespace me {
namespace cloud_file_detail {

/// Collects the points of one file, dropping and counting the unusable ones.
class PointSink {
 public:
  PointSink(const CloudFileLimits& limits, bool with_intensity, std::size_t expected,
            CloudFile* out);
  void add(double x, double y, double z, double intensity);

 private:
  double max_abs_;
  bool with_intensity_;
  CloudFile* out_;
};

/// `length` bytes of the file from `offset`; throws when the file ends earlier.
std::string readBytes(const std::string& path, std::uint64_t offset, std::uint64_t length);

/// A scalar of a binary cloud file as a double: kind 'I' (signed), 'U' or 'F', size 1, 2, 4 or
/// 8 bytes, little-endian unless `big_endian`.
double readScalar(const char* p, char kind, int size, bool big_endian = false);

/// `text` as a finite or non-finite number (nan, inf accepted); false when it is not a number.
bool parseNumber(const std::string& text, double* value);

CloudFile readPcd(const std::string& path, std::uint64_t file_bytes, const CloudFileLimits& l);
CloudFile readPly(const std::string& path, std::uint64_t file_bytes, const CloudFileLimits& l);
CloudFile readKittiBin(const std::string& path, std::uint64_t file_bytes, const CloudFileLimits& l);

}  // namespace cloud_file_detail
}  // namespace me
