// Maps ROS parameters onto core Config structs. A missing required parameter or a wrong type throws
// ConfigError naming it; parameters in the node's namespace that no one read are refused
// (rejectUnknown, what the nodes do) or warned about.
// Not thread-safe; use it while constructing a node.
#pragma once

#include "marsupial_explorer/common/config_check.h"

#include <ros/node_handle.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace me {

class ParamReader {
 public:
  /// Reads relative to `nh`, usually the private handle ("~").
  explicit ParamReader(const ros::NodeHandle& nh) : nh_(nh) {}

  /// Overwrites *value when the parameter exists; keeps the default otherwise.
  template <typename T>
  ParamReader& optional(const std::string& name, T* value) {
    read(name, value, false);
    return *this;
  }
  /// Overwrites *value; throws ConfigError when the parameter is missing.
  template <typename T>
  ParamReader& required(const std::string& name, T* value) {
    read(name, value, true);
    return *this;
  }

  /// Fully resolved names of parameters in the namespace that were never read.
  std::vector<std::string> unknownParameters() const;
  /// Logs one warning per unknown parameter; returns their number.
  std::size_t warnUnknown() const;
  /// Throws ConfigError naming every unknown parameter (a misspelled key would otherwise leave
  /// its default silently in force). Call once every parameter has been read.
  void rejectUnknown() const;
  const ros::NodeHandle& nodeHandle() const { return nh_; }

 private:
  void read(const std::string& name, bool* value, bool required);
  void read(const std::string& name, int* value, bool required);
  void read(const std::string& name, std::uint32_t* value, bool required);
  void read(const std::string& name, double* value, bool required);
  void read(const std::string& name, float* value, bool required);
  void read(const std::string& name, std::string* value, bool required);
  void read(const std::string& name, std::vector<double>* value, bool required);
  void read(const std::string& name, std::vector<std::string>* value, bool required);
  template <typename T>
  void readImpl(const std::string& name, T* value, bool required, const char* type_name);

  ros::NodeHandle nh_;
  std::set<std::string> read_;  //!< resolved names asked for, present or not
};

}  // namespace me
