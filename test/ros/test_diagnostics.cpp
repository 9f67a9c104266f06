// Diagnostics values: counts print every digit (no exponent), other numbers 10 significant digits.
#include "marsupial_explorer/ros/diagnostics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace me {
namespace {

TEST(Diagnostics, CountsAboveAMillionPrintAsIntegers) {
  EXPECT_EQ(formatNumber(2160600.0), "2160600");
  EXPECT_EQ(formatNumber(1e6), "1000000");
  EXPECT_EQ(formatNumber(123456789012.0), "123456789012");
  EXPECT_EQ(formatNumber(-3.0), "-3");
  EXPECT_EQ(formatNumber(0.0), "0");
  diagnostic_msgs::DiagnosticStatus s;
  addValue(&s, "points_fused", static_cast<double>(std::size_t{21606000}));
  ASSERT_EQ(s.values.size(), 1u);
  EXPECT_EQ(s.values[0].value, "21606000");
}

TEST(Diagnostics, OtherNumbersKeepTheirFraction) {
  EXPECT_EQ(formatNumber(1.5), "1.5");
  EXPECT_EQ(formatNumber(2160600.25), "2160600.25");
  EXPECT_EQ(formatNumber(0.001234), "0.001234");
  EXPECT_EQ(formatNumber(1e20), "1e+20");  // beyond exact integers
  EXPECT_EQ(formatNumber(std::nan("")), "nan");
  EXPECT_EQ(formatNumber(-INFINITY), "-inf");
}

}  // namespace
}  // namespace me
