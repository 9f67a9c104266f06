#include "marsupial_explorer/evaluation/json_writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace me {
namespace {

void escape(const std::string& s, std::string* out) {
  out->push_back('"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        *out += "\\\"";
        break;
      case '\\':
        *out += "\\\\";
        break;
      case '\n':
        *out += "\\n";
        break;
      case '\r':
        *out += "\\r";
        break;
      case '\t':
        *out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          *out += buf;
        } else {
          out->push_back(ch);
        }
    }
  }
  out->push_back('"');
}

}  // namespace

JsonValue::JsonValue(bool b) : kind_(Kind::kBool), b_(b) {}
JsonValue::JsonValue(double x) : kind_(std::isfinite(x) ? Kind::kNumber : Kind::kNull), num_(x) {}
JsonValue::JsonValue(std::int64_t x)
    : kind_(Kind::kNumber), num_(static_cast<double>(x)), text_(std::to_string(x)) {}
JsonValue::JsonValue(std::uint64_t x)
    : kind_(Kind::kNumber), num_(static_cast<double>(x)), text_(std::to_string(x)) {}
JsonValue::JsonValue(std::string s) : kind_(Kind::kString), text_(std::move(s)) {}

JsonValue JsonValue::array(std::vector<JsonValue> items) {
  JsonValue v;
  v.kind_ = Kind::kArray;
  v.items_ = std::move(items);
  return v;
}

JsonValue JsonValue::object() {
  JsonValue v;
  v.kind_ = Kind::kObject;
  return v;
}

JsonValue& JsonValue::set(const std::string& path, JsonValue value) {
  if (kind_ != Kind::kObject) throw std::logic_error("JsonValue::set on a non-object");
  const auto dot = path.find('.');
  const std::string key = path.substr(0, dot);
  if (key.empty()) throw std::invalid_argument("JsonValue::set: empty key in '" + path + "'");
  JsonValue* slot = nullptr;
  for (auto& m : members_) {
    if (m.first == key) slot = &m.second;
  }
  if (!slot) {
    members_.emplace_back(key, dot == std::string::npos ? JsonValue() : object());
    slot = &members_.back().second;
  }
  if (dot == std::string::npos) {
    *slot = std::move(value);
    return *slot;
  }
  if (slot->kind_ != Kind::kObject) *slot = object();
  return slot->set(path.substr(dot + 1), std::move(value));
}

JsonValue& JsonValue::push(JsonValue value) {
  if (kind_ != Kind::kArray) throw std::logic_error("JsonValue::push on a non-array");
  items_.push_back(std::move(value));
  return items_.back();
}

std::string JsonValue::dump(int indent) const {
  std::string out;
  write(&out, indent, 0);
  out.push_back('\n');
  return out;
}

void JsonValue::write(std::string* out, int indent, int depth) const {
  const std::string pad(static_cast<std::size_t>(indent) * (depth + 1), ' ');
  const std::string pad_end(static_cast<std::size_t>(indent) * depth, ' ');
  switch (kind_) {
    case Kind::kNull:
      *out += "null";
      return;
    case Kind::kBool:
      *out += b_ ? "true" : "false";
      return;
    case Kind::kNumber: {
      if (!text_.empty()) {
        *out += text_;
      } else {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.10g", num_);
        *out += buf;
      }
      return;
    }
    case Kind::kString:
      escape(text_, out);
      return;
    case Kind::kArray: {
      if (items_.empty()) {
        *out += "[]";
        return;
      }
      *out += "[\n";
      for (std::size_t i = 0; i < items_.size(); ++i) {
        *out += pad;
        items_[i].write(out, indent, depth + 1);
        *out += i + 1 < items_.size() ? ",\n" : "\n";
      }
      *out += pad_end + "]";
      return;
    }
    case Kind::kObject: {
      if (members_.empty()) {
        *out += "{}";
        return;
      }
      *out += "{\n";
      for (std::size_t i = 0; i < members_.size(); ++i) {
        *out += pad;
        escape(members_[i].first, out);
        *out += ": ";
        members_[i].second.write(out, indent, depth + 1);
        *out += i + 1 < members_.size() ? ",\n" : "\n";
      }
      *out += pad_end + "}";
      return;
    }
  }
}

}  // namespace me
