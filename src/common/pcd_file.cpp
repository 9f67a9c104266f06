// PCD v0.7 reader of the cloud file loader (cloud_file_formats.h): the header is parsed and
// checked here, never handed to PCL (whose reader crashes on empty or garbage files and
// allocates whatever a header claims); PCL only decompresses binary_compressed data. Nothing is
// allocated for the points before the file's size has been found to hold what the header claims
// (for compressed data: at most 88 times the compressed bytes, LZF's largest expansion).
#include "cloud_file_formats.h"

#include <pcl/io/lzf.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

namespace me {
namespace cloud_file_detail {

namespace {

constexpr std::uint64_t kMaxHeaderBytes = 64 * 1024;
constexpr std::uint64_t kMaxPointBytes = 1 << 20;
/// LZF expands at most 88 times: a 3-byte back reference copies at most 264 bytes.
constexpr std::uint64_t kMaxLzfExpansion = 88;

struct PcdField {
  std::string name;
  int size = 0;
  char type = 0;
  std::uint64_t count = 1;
  std::uint64_t offset = 0;  //!< bytes from the start of the point (binary)
  std::uint64_t first = 0;   //!< index of its first value in an ascii line
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0, height = 1, points = 0, point_bytes = 0, values = 0;
  std::string data;              //!< ascii, binary or binary_compressed
  std::uint64_t data_begin = 0;  //!< byte offset of the data
};

std::uint64_t parseCount(const std::string& path, const std::string& key, const std::string& v) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v[0] == '-' || end != v.c_str() + v.size() || errno == ERANGE) {
    throw CloudFileError(path, "PCD header " + key + " '" + v + "' is not a count");
  }
  return n;
}

/// The FIELDS with their SIZE, TYPE and COUNT (equal lengths), laid out in h's point record.
void addFields(const std::string& path, const std::vector<std::string>& names,
               const std::vector<std::string>& sizes, const std::vector<std::string>& types,
               const std::vector<std::string>& counts, PcdHeader* hp) {
  PcdHeader& h = *hp;
  for (std::size_t i = 0; i < names.size(); ++i) {
    PcdField f;
    f.name = names[i];
    const std::uint64_t size = parseCount(path, "SIZE", sizes[i]);
    f.type = types[i].size() == 1 ? types[i][0] : '?';
    f.count = parseCount(path, "COUNT", counts[i]);
    const bool size_ok = size == 1 || size == 2 || size == 4 || size == 8;
    if (!size_ok || (f.type != 'I' && f.type != 'U' && f.type != 'F') ||
        (f.type == 'F' && size < 4) || f.count < 1 || f.count > kMaxPointBytes) {
      throw CloudFileError(path, "PCD field '" + f.name + "' has SIZE " + sizes[i] + " TYPE " +
                                     types[i] + " COUNT " + counts[i] +
                                     " (expected SIZE 1/2/4/8, TYPE I/U/F, COUNT >= 1)");
    }
    f.size = static_cast<int>(size);
    f.offset = h.point_bytes;
    f.first = h.values;
    h.point_bytes += size * f.count;
    h.values += f.count;
    if (h.point_bytes > kMaxPointBytes) {
      throw CloudFileError(path,
                           "PCD point size exceeds " + std::to_string(kMaxPointBytes) + " bytes");
    }
    h.fields.push_back(f);
  }
}

/// The header lines up to and including DATA; throws on anything that is not a PCD header.
PcdHeader parseHeader(const std::string& path, const std::string& head) {
  PcdHeader h;
  std::vector<std::string> names, sizes, types, counts;
  bool have_width = false, have_points = false;
  std::size_t pos = 0;
  for (int line_no = 1; pos < head.size(); ++line_no) {
    std::size_t eol = head.find('\n', pos);
    if (eol == std::string::npos) break;  // an unterminated last line: no DATA line seen
    std::string line = head.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream is(line);
    std::string key;
    if (!(is >> key) || key[0] == '#') continue;
    std::vector<std::string> v;
    for (std::string t; is >> t;) v.push_back(t);
    const auto one = [&]() -> const std::string& {
      if (v.size() != 1) throw CloudFileError(path, "PCD header " + key + " needs one value");
      return v[0];
    };
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      names = v;
    } else if (key == "SIZE") {
      sizes = v;
    } else if (key == "TYPE") {
      types = v;
    } else if (key == "COUNT") {
      counts = v;
    } else if (key == "WIDTH") {
      h.width = parseCount(path, key, one());
      have_width = true;
    } else if (key == "HEIGHT") {
      h.height = parseCount(path, key, one());
    } else if (key == "POINTS") {
      h.points = parseCount(path, key, one());
      have_points = true;
    } else if (key == "DATA") {
      h.data = one();
      h.data_begin = pos;
      break;
    } else {
      throw CloudFileError(path, "not a PCD file: header line " + std::to_string(line_no) +
                                     " does not start with a PCD keyword");
    }
  }
  if (h.data.empty()) {
    throw CloudFileError(
        path, "not a PCD file: no DATA line in its first " +
                  std::to_string(std::min<std::uint64_t>(head.size(), kMaxHeaderBytes)) + " bytes");
  }
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
    throw CloudFileError(path,
                         "PCD DATA '" + h.data + "' is not ascii, binary or binary_compressed");
  }
  if (names.empty()) throw CloudFileError(path, "PCD header has no FIELDS");
  if (counts.empty()) counts.assign(names.size(), "1");
  if (sizes.size() != names.size() || types.size() != names.size() ||
      counts.size() != names.size()) {
    throw CloudFileError(path, "PCD header FIELDS, SIZE, TYPE and COUNT differ in length");
  }
  if (!have_width) throw CloudFileError(path, "PCD header has no WIDTH");
  addFields(path, names, sizes, types, counts, &h);
  if (h.width > 0x7fffffff || h.height > 0x7fffffff) {
    throw CloudFileError(path, "PCD WIDTH or HEIGHT is larger than 2^31 - 1");
  }
  if (!have_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height) {
    throw CloudFileError(path, "PCD POINTS " + std::to_string(h.points) + " != WIDTH " +
                                   std::to_string(h.width) + " x HEIGHT " +
                                   std::to_string(h.height));
  }
  return h;
}

const PcdField* findField(const PcdHeader& h, const std::string& name) {
  for (const PcdField& f : h.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string fieldList(const PcdHeader& h) {
  std::string s;
  for (const PcdField& f : h.fields) s += (s.empty() ? "" : " ") + f.name;
  return s;
}

/// The raw point records of binary data (one point every point_bytes). Bytes after them are
/// ignored: PCL's writer may leave some.
std::string binaryRecords(const std::string& path, const PcdHeader& h, std::uint64_t data_bytes) {
  const std::uint64_t need = h.points * h.point_bytes;
  if (data_bytes < need) {
    throw CloudFileError(path, "PCD header claims " + std::to_string(h.points) + " points of " +
                                   std::to_string(h.point_bytes) + " bytes (" +
                                   std::to_string(need) + " bytes of data) but the file has " +
                                   std::to_string(data_bytes) +
                                   " bytes after its header (truncated)");
  }
  return readBytes(path, h.data_begin, need);
}

/// binary_compressed: LZF of the fields one after another (all x, then all y, ...).
std::string decompressed(const std::string& path, const PcdHeader& h, std::uint64_t data_bytes) {
  if (data_bytes < 8) throw CloudFileError(path, "PCD binary_compressed data is truncated");
  const std::string sizes = readBytes(path, h.data_begin, 8);
  std::uint32_t compressed = 0, raw = 0;
  std::memcpy(&compressed, sizes.data(), 4);
  std::memcpy(&raw, sizes.data() + 4, 4);
  const std::uint64_t need = h.points * h.point_bytes;
  if (raw != need || compressed > data_bytes - 8 || raw > kMaxLzfExpansion * compressed) {
    throw CloudFileError(path, "PCD header claims " + std::to_string(h.points) + " points (" +
                                   std::to_string(need) + " bytes) but the compressed block says " +
                                   std::to_string(raw) + " bytes from " +
                                   std::to_string(compressed) + " of the " +
                                   std::to_string(data_bytes - 8) + " in the file");
  }
  std::string out(static_cast<std::size_t>(need), '\0');
  if (need == 0) return out;
  const std::string in = readBytes(path, h.data_begin + 8, compressed);
  if (pcl::lzfDecompress(in.data(), compressed, &out[0], raw) != raw) {
    throw CloudFileError(path, "PCD binary_compressed data does not decompress");
  }
  return out;
}

/// Each ascii value takes a character and a separator: a header claiming more cannot be true.
void checkAsciiSize(const std::string& path, const PcdHeader& h, std::uint64_t data_bytes) {
  if (h.points > 0 && data_bytes + 1 < 2 * h.points * h.values) {
    throw CloudFileError(path, "PCD header claims " + std::to_string(h.points) + " points of " +
                                   std::to_string(h.values) + " values but the file has only " +
                                   std::to_string(data_bytes) + " bytes of ascii data");
  }
}

void readAscii(const std::string& path, const PcdHeader& h, std::uint64_t data_bytes,
               const PcdField* x, const PcdField* y, const PcdField* z, const PcdField* in,
               PointSink* sink) {
  const std::string text = readBytes(path, h.data_begin, data_bytes);
  std::istringstream lines(text);
  std::string line;
  std::vector<double> v(static_cast<std::size_t>(h.values));
  for (std::uint64_t i = 0; i < h.points;) {
    if (!std::getline(lines, line)) {
      throw CloudFileError(path, "PCD data ends after " + std::to_string(i) + " of " +
                                     std::to_string(h.points) + " points (truncated)");
    }
    std::istringstream is(line);
    std::string tok;
    std::size_t k = 0;
    while (k < v.size() && is >> tok) {
      if (!parseNumber(tok, &v[k])) {
        throw CloudFileError(path, "PCD point " + std::to_string(i) + ": '" + tok.substr(0, 20) +
                                       "' is not a number");
      }
      ++k;
    }
    if (k == 0) continue;  // a blank line
    if (k < v.size()) {
      throw CloudFileError(path, "PCD point " + std::to_string(i) + " has " + std::to_string(k) +
                                     " of " + std::to_string(v.size()) + " values");
    }
    sink->add(v[x->first], v[y->first], v[z->first], in ? v[in->first] : 0.0);
    ++i;
  }
}

}  // namespace

CloudFile readPcd(const std::string& path, std::uint64_t file_bytes,
                  const CloudFileLimits& limits) {
  const PcdHeader h = parseHeader(path, readBytes(path, 0, std::min(file_bytes, kMaxHeaderBytes)));
  if (h.points > limits.max_points) {
    throw CloudFileError(path, "PCD header claims " + std::to_string(h.points) +
                                   " points, more than the limit of " +
                                   std::to_string(limits.max_points));
  }
  const PcdField *x = findField(h, "x"), *y = findField(h, "y"), *z = findField(h, "z");
  for (const PcdField* f : {x, y, z}) {
    if (!f || f->type != 'F' || f->count != 1) {
      throw CloudFileError(path, "PCD has no float x, y, z fields (FIELDS " + fieldList(h) + ")");
    }
  }
  const PcdField* in = findField(h, "intensity");
  CloudFile out;
  out.rows = static_cast<int>(h.height);
  out.cols = static_cast<int>(h.width);
  const std::uint64_t data_bytes = file_bytes - h.data_begin;
  // The points are reserved only once the file's size has been found to hold them.
  if (h.data == "ascii") {
    checkAsciiSize(path, h, data_bytes);
    PointSink sink(limits, in != nullptr, static_cast<std::size_t>(h.points), &out);
    readAscii(path, h, data_bytes, x, y, z, in, &sink);
    return out;
  }
  const bool soa = h.data == "binary_compressed";
  const std::string data =
      soa ? decompressed(path, h, data_bytes) : binaryRecords(path, h, data_bytes);
  PointSink sink(limits, in != nullptr, static_cast<std::size_t>(h.points), &out);
  // Where value 0 of field f of point i is: AoS offset + i * point_bytes, or SoA block + i * size.
  const auto at = [&](const PcdField& f, std::uint64_t i) {
    const std::uint64_t stride = f.size * f.count;
    const std::uint64_t byte =
        soa ? h.points * f.offset + i * stride : i * h.point_bytes + f.offset;
    return readScalar(data.data() + byte, f.type, f.size);
  };
  for (std::uint64_t i = 0; i < h.points; ++i) {
    sink.add(at(*x, i), at(*y, i), at(*z, i), in ? at(*in, i) : 0.0);
  }
  return out;
}

}  // namespace cloud_file_detail
}  // namespace me
