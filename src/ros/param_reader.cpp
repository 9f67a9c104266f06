#include "marsupial_explorer/ros/param_reader.h"

#include <ros/console.h>
#include <ros/param.h>

#include <algorithm>
#include <limits>

namespace me {

template <typename T>
void ParamReader::readImpl(const std::string& name, T* value, bool required,
                           const char* type_name) {
  const std::string resolved = nh_.resolveName(name);
  read_.insert(resolved);
  if (!nh_.hasParam(name)) {
    if (required) throw ConfigError(resolved, "is required but not set");
    return;
  }
  T tmp{};
  if (!nh_.getParam(name, tmp)) {
    throw ConfigError(resolved, std::string("has the wrong type (expected ") + type_name + ")");
  }
  *value = tmp;
}

void ParamReader::read(const std::string& name, bool* v, bool r) { readImpl(name, v, r, "bool"); }
void ParamReader::read(const std::string& name, int* v, bool r) { readImpl(name, v, r, "int"); }
void ParamReader::read(const std::string& name, double* v, bool r) {
  readImpl(name, v, r, "double");
}
void ParamReader::read(const std::string& name, float* v, bool r) {
  double d = *v;
  readImpl(name, &d, r, "double");
  if (std::isfinite(d) && std::abs(d) > std::numeric_limits<float>::max()) {
    throw ConfigError(nh_.resolveName(name), "is out of the range of a float");
  }
  *v = static_cast<float>(d);
}
void ParamReader::read(const std::string& name, std::uint32_t* v, bool r) {
  int i = static_cast<int>(*v);
  readImpl(name, &i, r, "int");
  if (i < 0) throw ConfigError(nh_.resolveName(name), "= " + std::to_string(i) + " must be >= 0");
  *v = static_cast<std::uint32_t>(i);
}
void ParamReader::read(const std::string& name, std::string* v, bool r) {
  readImpl(name, v, r, "string");
}
void ParamReader::read(const std::string& name, std::vector<double>* v, bool r) {
  readImpl(name, v, r, "list of numbers");
}
void ParamReader::read(const std::string& name, std::vector<std::string>* v, bool r) {
  readImpl(name, v, r, "list of strings");
}

std::vector<std::string> ParamReader::unknownParameters() const {
  std::vector<std::string> all;
  std::vector<std::string> unknown;
  if (!ros::param::getParamNames(all)) return unknown;
  const std::string prefix = nh_.getNamespace() == "/" ? "/" : nh_.getNamespace() + "/";
  for (const auto& p : all) {
    if (p.compare(0, prefix.size(), prefix) != 0) continue;
    bool known = false;
    for (const auto& r : read_) {
      if (p == r || p.compare(0, r.size() + 1, r + "/") == 0) {
        known = true;
        break;
      }
    }
    if (!known) unknown.push_back(p);
  }
  std::sort(unknown.begin(), unknown.end());
  return unknown;
}

std::size_t ParamReader::warnUnknown() const {
  const auto unknown = unknownParameters();
  for (const auto& p : unknown) {
    ROS_WARN("parameter '%s' is set but not used by this node (misspelled?)", p.c_str());
  }
  return unknown.size();
}

void ParamReader::rejectUnknown() const {
  const auto unknown = unknownParameters();
  if (unknown.empty()) return;
  std::string others;
  for (std::size_t i = 1; i < unknown.size(); ++i) others += ", '" + unknown[i] + "'";
  throw ConfigError(unknown.front(), std::string("is set but not used by this node (misspelled?)") +
                                         (others.empty() ? "" : "; so are" + others));
}

}  // namespace me
