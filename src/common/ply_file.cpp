// PLY reader of the cloud file loader (cloud_file_formats.h): the vertex element's scalar
// properties x, y, z (float or double) and an optional intensity, in ascii or binary. Elements
// before the vertices are skipped (scalar properties only); those after them (faces) are ignored.
#include "cloud_file_formats.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>
#include <vector>

namespace me {
namespace cloud_file_detail {

namespace {

constexpr std::uint64_t kMaxHeaderBytes = 64 * 1024;

struct PlyProperty {
  std::string name;
  char kind = 0;  //!< 'I', 'U', 'F'
  int size = 0;
  bool list = false;
  std::uint64_t offset = 0;  //!< bytes from the start of a binary record
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0, record_bytes = 0;
  std::vector<PlyProperty> properties;
  bool hasList() const {
    for (const PlyProperty& p : properties) {
      if (p.list) return true;
    }
    return false;
  }
  const PlyProperty* find(const std::string& n) const {
    for (const PlyProperty& p : properties) {
      if (p.name == n && !p.list) return &p;
    }
    return nullptr;
  }
};

struct PlyHeader {
  std::string format;  //!< ascii, binary_little_endian, binary_big_endian
  std::vector<PlyElement> elements;
  std::uint64_t data_begin = 0;
};

bool scalarType(const std::string& t, char* kind, int* size) {
  static const std::map<std::string, std::pair<char, int>> kTypes = {
      {"char", {'I', 1}},  {"int8", {'I', 1}},    {"uchar", {'U', 1}},  {"uint8", {'U', 1}},
      {"short", {'I', 2}}, {"int16", {'I', 2}},   {"ushort", {'U', 2}}, {"uint16", {'U', 2}},
      {"int", {'I', 4}},   {"int32", {'I', 4}},   {"uint", {'U', 4}},   {"uint32", {'U', 4}},
      {"float", {'F', 4}}, {"float32", {'F', 4}}, {"double", {'F', 8}}, {"float64", {'F', 8}}};
  const auto it = kTypes.find(t);
  if (it == kTypes.end()) return false;
  *kind = it->second.first;
  *size = it->second.second;
  return true;
}

std::uint64_t parseCount(const std::string& path, const std::string& v) {
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || v[0] == '-' || end != v.c_str() + v.size() || n > (1ull << 40)) {
    throw CloudFileError(path, "PLY element count '" + v + "' is not a count");
  }
  return n;
}

PlyHeader parseHeader(const std::string& path, const std::string& head) {
  if (head.compare(0, 4, "ply\n") != 0 && head.compare(0, 5, "ply\r\n") != 0) {
    throw CloudFileError(path, "not a PLY file (it does not start with 'ply')");
  }
  PlyHeader h;
  std::size_t pos = head.find('\n') + 1;
  while (true) {
    const std::size_t eol = head.find('\n', pos);
    if (eol == std::string::npos) {
      throw CloudFileError(path, "PLY header has no end_header in its first " +
                                     std::to_string(head.size()) + " bytes");
    }
    std::istringstream is(head.substr(pos, eol - pos));
    pos = eol + 1;
    std::string key;
    if (!(is >> key) || key == "comment" || key == "obj_info") continue;
    std::vector<std::string> v;
    for (std::string t; is >> t;) v.push_back(t);
    if (key == "end_header") {
      h.data_begin = pos;
      break;
    } else if (key == "format" && v.size() == 2) {
      h.format = v[0];
    } else if (key == "element" && v.size() == 2) {
      h.elements.push_back(PlyElement{v[0], parseCount(path, v[1]), 0, {}});
    } else if (key == "property" && !h.elements.empty() && v.size() >= 2) {
      PlyElement& e = h.elements.back();
      PlyProperty p;
      p.list = v[0] == "list";
      p.name = v.back();
      p.offset = e.record_bytes;
      if ((p.list && v.size() != 4) || (!p.list && v.size() != 2) ||
          (!p.list && !scalarType(v[0], &p.kind, &p.size))) {
        throw CloudFileError(path, "PLY property '" + p.name + "' has an unknown type");
      }
      e.record_bytes += static_cast<std::uint64_t>(p.size);
      e.properties.push_back(p);
    } else {
      throw CloudFileError(path, "PLY header line '" + key + "' is not understood");
    }
  }
  if (h.format != "ascii" && h.format != "binary_little_endian" &&
      h.format != "binary_big_endian") {
    throw CloudFileError(path, "PLY format '" + h.format + "' is not ascii or binary");
  }
  return h;
}

}  // namespace

CloudFile readPly(const std::string& path, std::uint64_t file_bytes,
                  const CloudFileLimits& limits) {
  const PlyHeader h = parseHeader(path, readBytes(path, 0, std::min(file_bytes, kMaxHeaderBytes)));
  const bool ascii = h.format == "ascii";
  // Skip what precedes the vertices: whole records in binary, lines in ascii.
  std::uint64_t skip_bytes = 0, skip_lines = 0;
  const PlyElement* vertex = nullptr;
  for (const PlyElement& e : h.elements) {
    if (e.name == "vertex") {
      vertex = &e;
      break;
    }
    if (e.hasList()) {
      throw CloudFileError(path,
                           "PLY element '" + e.name + "' before the vertices has list properties");
    }
    skip_bytes += e.count * e.record_bytes;
    skip_lines += e.count;
  }
  if (!vertex) throw CloudFileError(path, "PLY has no vertex element");
  if (vertex->count > limits.max_points) {
    throw CloudFileError(path, "PLY header claims " + std::to_string(vertex->count) +
                                   " vertices, more than the limit of " +
                                   std::to_string(limits.max_points));
  }
  const PlyProperty *x = vertex->find("x"), *y = vertex->find("y"), *z = vertex->find("z");
  for (const PlyProperty* p : {x, y, z}) {
    if (!p || p->kind != 'F') throw CloudFileError(path, "PLY vertices have no float x, y, z");
  }
  if (vertex->hasList()) throw CloudFileError(path, "PLY vertices with list properties");
  const PlyProperty* in = vertex->find("intensity");
  const std::uint64_t data_bytes = file_bytes - h.data_begin;
  const std::uint64_t n = vertex->count, nprop = vertex->properties.size();
  // ascii: each value takes at least a character and a separator.
  const std::uint64_t need =
      ascii ? 2 * n * nprop + skip_lines : skip_bytes + n * vertex->record_bytes;
  if (n > 0 && data_bytes + (ascii ? 1 : 0) < need) {
    throw CloudFileError(path, "PLY header claims " + std::to_string(n) +
                                   " vertices but the file has only " + std::to_string(data_bytes) +
                                   " bytes of data (truncated)");
  }
  CloudFile out;
  out.cols = static_cast<int>(n);
  PointSink sink(limits, in != nullptr, static_cast<std::size_t>(n), &out);
  if (!ascii) {
    const std::string d = readBytes(path, h.data_begin + skip_bytes, n * vertex->record_bytes);
    const bool be = h.format == "binary_big_endian";
    const auto at = [&](const PlyProperty& p, std::uint64_t i) {
      return readScalar(d.data() + i * vertex->record_bytes + p.offset, p.kind, p.size, be);
    };
    for (std::uint64_t i = 0; i < n; ++i) {
      sink.add(at(*x, i), at(*y, i), at(*z, i), in ? at(*in, i) : 0.0);
    }
    return out;
  }
  std::istringstream lines(readBytes(path, h.data_begin, data_bytes));
  std::string line;
  for (std::uint64_t i = 0; i < skip_lines && std::getline(lines, line); ++i) {
  }
  std::vector<double> v(static_cast<std::size_t>(nprop));
  for (std::uint64_t i = 0; i < n; ++i) {
    if (!std::getline(lines, line)) {
      throw CloudFileError(path, "PLY data ends after " + std::to_string(i) + " of " +
                                     std::to_string(n) + " vertices (truncated)");
    }
    std::istringstream is(line);
    std::string tok;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (!(is >> tok) || !parseNumber(tok, &v[k])) {
        throw CloudFileError(path, "PLY vertex " + std::to_string(i) +
                                       " has a missing or "
                                       "non-numeric value");
      }
    }
    auto value = [&](const PlyProperty* p) {
      return v[static_cast<std::size_t>(p - vertex->properties.data())];
    };
    sink.add(value(x), value(y), value(z), in ? value(in) : 0.0);
  }
  return out;
}

}  // namespace cloud_file_detail
}  // namespace me
