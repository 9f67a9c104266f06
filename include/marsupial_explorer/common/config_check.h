// Validation helpers for Config structs: each failure throws ConfigError naming the parameter.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace me {

/// An invalid configuration value; what() names the parameter, its value and the rule broken.
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(const std::string& parameter, const std::string& message)
      : std::invalid_argument("parameter '" + parameter + "' " + message), parameter_(parameter) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

enum class Cmp { kGT, kGE, kLT, kLE, kNE };
constexpr Cmp GT = Cmp::kGT;
constexpr Cmp GE = Cmp::kGE;
constexpr Cmp LT = Cmp::kLT;
constexpr Cmp LE = Cmp::kLE;
constexpr Cmp NE = Cmp::kNE;

namespace detail {
const char* cmpText(Cmp cmp);
template <typename T>
std::string str(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
template <typename T>
bool isFiniteValue(const T& v) {
  if constexpr (std::is_floating_point<T>::value) {
    return std::isfinite(v);
  } else {
    return true;
  }
}
}  // namespace detail

/// Checks `value <cmp> ref` (and that a floating-point value is finite).
template <typename T, typename U>
void check(const T& value, Cmp cmp, const U& ref, const std::string& name) {
  if (!detail::isFiniteValue(value)) {
    throw ConfigError(name, "= " + detail::str(value) + " must be a finite number");
  }
  bool ok = false;
  switch (cmp) {
    case Cmp::kGT:
      ok = value > ref;
      break;
    case Cmp::kGE:
      ok = value >= ref;
      break;
    case Cmp::kLT:
      ok = value < ref;
      break;
    case Cmp::kLE:
      ok = value <= ref;
      break;
    case Cmp::kNE:
      ok = value != ref;
      break;
  }
  if (!ok) {
    throw ConfigError(name, "= " + detail::str(value) + " must be " + detail::cmpText(cmp) + " " +
                                detail::str(ref));
  }
}

/// Checks lo <= value <= hi.
template <typename T, typename U>
void checkInRange(const T& value, const U& lo, const U& hi, const std::string& name) {
  if (!detail::isFiniteValue(value) || value < lo || value > hi) {
    throw ConfigError(name, "= " + detail::str(value) + " must be in [" + detail::str(lo) + ", " +
                                detail::str(hi) + "]");
  }
}

/// Checks that an integer is a positive power of two.
void checkPowerOfTwo(long long value, const std::string& name);

/// Checks that non-negative weights add up to `total` within `tolerance`.
void checkWeightsSum(const std::vector<double>& weights, double total, double tolerance,
                     const std::string& name);

/// Checks that a string is one of the allowed choices.
void checkOneOf(const std::string& value, const std::vector<std::string>& choices,
                const std::string& name);

/// Checks that a string is not empty.
void checkNotEmpty(const std::string& value, const std::string& name);

}  // namespace me
