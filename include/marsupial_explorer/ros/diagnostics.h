// Small helpers for the nodes' /diagnostics: key-value pairs on a DiagnosticStatus.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>

#include <string>

namespace me {

void addValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key,
              const std::string& value);
/// An integer value (|v| < 2^53) with all its digits ("2160600", not "2.1606e+06"); any other
/// number with 10 significant digits; NaN and infinities as "nan", "inf".
std::string formatNumber(double value);
/// The number as formatNumber writes it.
void addValue(diagnostic_msgs::DiagnosticStatus* status, const std::string& key, double value);

}  // namespace me
