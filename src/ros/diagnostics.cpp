#include "marsupial_explorer/ros/diagnostics.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace me {

void addValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key,
              const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  status->values.push_back(kv);
}

std::string formatNumber(double value) {
  // Every integer below 2^53 is exact in a double: a count prints all its digits.
  if (std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 9007199254740992.0) {
    return std::to_string(static_cast<long long>(value));
  }
  std::ostringstream os;
  os << std::setprecision(10) << value;
  return os.str();
}

void addValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key, double value) {
  addValue(status, key, formatNumber(value));
}

}  // namespace me
