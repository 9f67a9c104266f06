#include "marsupial_explorer/common/config_check.h"

namespace me {
namespace detail {
const char* cmpText(Cmp cmp) {
  switch (cmp) {
    case Cmp::kGT:
      return ">";
    case Cmp::kGE:
      return ">=";
    case Cmp::kLT:
      return "<";
    case Cmp::kLE:
      return "<=";
    case Cmp::kNE:
      return "!=";
  }
  return "?";
}
}  // namespace detail

void checkPowerOfTwo(long long value, const std::string& name) {
  if (value <= 0 || (value & (value - 1)) != 0) {
    throw ConfigError(name, "= " + std::to_string(value) + " must be a positive power of two");
  }
}

void checkWeightsSum(const std::vector<double>& weights, double total, double tolerance,
                     const std::string& name) {
  double sum = 0.0;
  for (double w : weights) {
    if (!std::isfinite(w) || w < 0.0) {
      throw ConfigError(name,
                        "has a weight " + detail::str(w) + "; weights must be finite and >= 0");
    }
    sum += w;
  }
  if (std::abs(sum - total) > tolerance) {
    throw ConfigError(
        name, "weights sum to " + detail::str(sum) + " but must sum to " + detail::str(total));
  }
}

void checkOneOf(const std::string& value, const std::vector<std::string>& choices,
                const std::string& name) {
  for (const auto& c : choices) {
    if (c == value) return;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw ConfigError(name, "= '" + value + "' must be one of: " + list);
}

void checkNotEmpty(const std::string& value, const std::string& name) {
  if (value.empty()) throw ConfigError(name, "must not be empty");
}

}  // namespace me
