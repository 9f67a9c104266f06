#include "marsupial_explorer/ros/diagnostics.h"

#include <sstream>

namespace me {

void addValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key,
              const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  status->values.push_back(kv);
}

void addValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key, double value) {
  std::ostringstream os;
  os << value;
  addValue(status, key, os.str());
}

}  // namespace me
