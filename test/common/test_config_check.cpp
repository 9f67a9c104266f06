#include "marsupial_explorer/common/config_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace me {
namespace {

// A Config like the ones of the core classes, validated field by field.
struct ExampleConfig {
  double voxel_size_m = 0.1;
  int voxels_per_side = 8;
  double max_ray_length_m = 20.0;
  double w_s = 0.4, w_r = 0.3, w_h = 0.3;
  std::string mode = "ground";
  void validate() const {
    check(voxel_size_m, GT, 0.0, "voxel_size_m");
    checkPowerOfTwo(voxels_per_side, "voxels_per_side");
    checkInRange(max_ray_length_m, 0.5, 200.0, "max_ray_length_m");
    checkWeightsSum({w_s, w_r, w_h}, 1.0, 1e-6, "risk_weights");
    checkOneOf(mode, {"ground", "aerial"}, "mode");
  }
};

std::string errorOf(const ExampleConfig& c) {
  try {
    c.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigCheck, DefaultsAreValid) { EXPECT_EQ(errorOf(ExampleConfig{}), ""); }

TEST(ConfigCheck, EachOutOfRangeFieldIsNamed) {
  ExampleConfig c;
  c.voxel_size_m = 0.0;
  EXPECT_NE(errorOf(c).find("'voxel_size_m'"), std::string::npos) << errorOf(c);
  c = ExampleConfig{};
  c.voxel_size_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(errorOf(c).find("'voxel_size_m'"), std::string::npos);
  EXPECT_NE(errorOf(c).find("finite"), std::string::npos);
  c = ExampleConfig{};
  c.voxels_per_side = 12;
  EXPECT_NE(errorOf(c).find("'voxels_per_side'"), std::string::npos);
  c = ExampleConfig{};
  c.max_ray_length_m = 500.0;
  EXPECT_NE(errorOf(c).find("'max_ray_length_m'"), std::string::npos);
  EXPECT_NE(errorOf(c).find("[0.5, 200]"), std::string::npos) << errorOf(c);
  c = ExampleConfig{};
  c.w_s = 0.5;
  EXPECT_NE(errorOf(c).find("'risk_weights'"), std::string::npos);
  c = ExampleConfig{};
  c.w_h = -0.1;
  c.w_s = 0.8;
  EXPECT_NE(errorOf(c).find("'risk_weights'"), std::string::npos);
  c = ExampleConfig{};
  c.mode = "boat";
  EXPECT_NE(errorOf(c).find("'mode'"), std::string::npos);
  EXPECT_NE(errorOf(c).find("ground, aerial"), std::string::npos);
}

TEST(ConfigCheck, ComparisonsAreStrictWhereSaid) {
  EXPECT_NO_THROW(check(1.0, GE, 1.0, "a"));
  EXPECT_THROW(check(1.0, GT, 1.0, "a"), ConfigError);
  EXPECT_NO_THROW(check(0.5, LT, 1.0, "a"));
  EXPECT_THROW(check(1.0, LT, 1.0, "a"), ConfigError);
  EXPECT_NO_THROW(check(1.0, LE, 1.0, "a"));
  EXPECT_THROW(check(2, NE, 2, "a"), ConfigError);
  EXPECT_THROW(check(std::numeric_limits<double>::infinity(), GT, 0.0, "a"), ConfigError);
  EXPECT_THROW(checkNotEmpty("", "frame"), ConfigError);
  EXPECT_THROW(checkPowerOfTwo(0, "n"), ConfigError);
  EXPECT_NO_THROW(checkPowerOfTwo(16, "n"));
  try {
    check(-3, GT, 0, "queue_size");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "queue_size");
    EXPECT_STREQ(e.what(), "parameter 'queue_size' = -3 must be > 0");
  }
}

}  // namespace
}  // namespace me
