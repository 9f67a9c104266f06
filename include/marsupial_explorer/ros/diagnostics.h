// Small helpers for the nodes' /diagnostics: key-value pairs on a DiagnosticStatus.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>

#include <string>

namespace me {

void addValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key,
              const std::string& value);
/// The number as std::ostream writes it (integers without a decimal point).
void addValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key, double value);

}  // namespace me
