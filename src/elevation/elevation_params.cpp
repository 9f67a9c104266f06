#include "marsupial_explorer/elevation/elevation_params.h"

#include "marsupial_explorer/common/config_check.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <type_traits>

namespace me {

void ElevationParams::validate() const {
  map.validate();
  risk.validate();
  footprint.validate();
}

namespace {

std::string canonicalName(const std::string& name) {
  if (name == "s_crit") return "s_crit_rad";
  if (name == "r_crit") return "r_crit_m";
  if (name == "h_crit") return "h_crit_m";
  return name;
}

bool parseValue(const std::string& text, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0') return false;
  *out = v;
  return true;
}

bool parseValue(const std::string& text, bool* out) {
  if (text == "true" || text == "1" || text == "True") {
    *out = true;
  } else if (text == "false" || text == "0" || text == "False") {
    *out = false;
  } else {
    return false;
  }
  return true;
}

}  // namespace

void setParameter(ElevationParams* p, const std::string& raw_name, const std::string& value) {
  const std::string name = canonicalName(raw_name);
  bool found = false;
  forEachParameter(p, [&](const char* n, auto* field) {
    if (found || name != n) return;
    found = true;
    if (!parseValue(value, field)) {
      throw ConfigError(raw_name,
                        "= '" + value + "' is not a valid " +
                            (std::is_same<decltype(*field), bool&>::value ? std::string("boolean")
                                                                          : std::string("number")));
    }
  });
  if (!found) throw ConfigError(raw_name, "is not a parameter of the elevation map");
}

void loadParametersYaml(const std::string& path, ElevationParams* p) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, std::string("cannot be read as YAML: ") + e.what());
  }
  if (!root.IsMap()) throw ConfigError(path, "must be a YAML map of parameter: value");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!kv.second.IsScalar()) throw ConfigError(key, "must be a scalar in " + path);
    setParameter(p, key, kv.second.Scalar());
  }
  p->validate();
}

}  // namespace me
