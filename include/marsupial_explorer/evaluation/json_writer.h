// A small JSON document builder for metrics files: nested objects addressed by dotted keys
// ("deployment.time_s"), in insertion order; numbers, booleans, strings, null, arrays. A
// non-finite number is written as null. Values; not thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace me {

class JsonValue {
 public:
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };

  JsonValue() = default;  //!< null
  JsonValue(bool b);      // NOLINT: implicit on purpose, JsonValue v = true
  JsonValue(double x);    // NOLINT
  JsonValue(int x) : JsonValue(static_cast<double>(x)) {}              // NOLINT
  JsonValue(std::int64_t x);                                           // NOLINT
  JsonValue(std::uint64_t x);                                          // NOLINT
  JsonValue(unsigned x) : JsonValue(static_cast<std::uint64_t>(x)) {}  // NOLINT
  JsonValue(const char* s) : JsonValue(std::string(s)) {}              // NOLINT
  JsonValue(std::string s);                                            // NOLINT
  static JsonValue array(std::vector<JsonValue> items = {});
  static JsonValue object();

  Kind kind() const { return kind_; }
  /// Sets `path` ("a.b.c": nested objects, created on the way) in an object.
  JsonValue& set(const std::string& path, JsonValue value);
  /// Appends to an array.
  JsonValue& push(JsonValue value);
  /// Indented text, two spaces, keys in insertion order.
  std::string dump(int indent = 2) const;

 private:
  void write(std::string* out, int indent, int depth) const;
  Kind kind_ = Kind::kNull;
  bool b_ = false;
  double num_ = 0.0;
  std::string text_;  //!< string value, or the exact integer's digits for kNumber
  std::vector<JsonValue> items_;
  std::vector<std::pair<std::string, JsonValue>> members_;
};

}  // namespace me
