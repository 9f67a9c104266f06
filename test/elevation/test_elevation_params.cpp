// The parameter table: the shipped config/ground/elevation.yaml loads and validates, --set style
// overrides parse (with the paper's aliases), and bad names / values are refused by name.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/elevation/elevation_params.h"

#include <gtest/gtest.h>

#include <fstream>

namespace me {
namespace {

const std::string kShipped = std::string(ME_SOURCE_DIR) + "/config/ground/elevation.yaml";

TEST(ElevationParams, ShippedYamlLoadsWithHuskyDefaults) {
  ElevationParams p;
  ASSERT_NO_THROW(loadParametersYaml(kShipped, &p));
  EXPECT_DOUBLE_EQ(p.map.resolution_m, 0.04);
  EXPECT_DOUBLE_EQ(p.map.length_x_m, 10.0);
  EXPECT_DOUBLE_EQ(p.footprint.length_m, 0.99);
  EXPECT_DOUBLE_EQ(p.footprint.width_m, 0.67);
  EXPECT_NEAR(p.risk.w_s + p.risk.w_r + p.risk.w_h, 1.0, 1e-9);
  // Every parameter of the table appears in the shipped file.
  std::ifstream in(kShipped);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  forEachParameter(&p, [&](const char* name, auto*) {
    EXPECT_NE(text.find(std::string("\n") + name + ":"), std::string::npos) << name;
  });
}

TEST(ElevationParams, SetParsesValuesAndAliases) {
  ElevationParams p;
  setParameter(&p, "h_crit", "0.12");
  EXPECT_DOUBLE_EQ(p.risk.h_crit_m, 0.12);
  setParameter(&p, "use_height_band", "false");
  EXPECT_FALSE(p.map.use_height_band);
  setParameter(&p, "resolution_m", "0.03");
  EXPECT_DOUBLE_EQ(p.map.resolution_m, 0.03);
  EXPECT_THROW(setParameter(&p, "no_such_thing", "1"), ConfigError);
  EXPECT_THROW(setParameter(&p, "w_s", "abc"), ConfigError);
  EXPECT_THROW(setParameter(&p, "use_height_band", "maybe"), ConfigError);
}

TEST(ElevationParams, BadYamlIsRefusedNamingTheParameter) {
  const std::string path = ::testing::TempDir() + "/bad_elevation.yaml";
  std::ofstream(path) << "resolution_m: 0.04\nw_s: 0.9\n";  // weights now sum to 1.5
  ElevationParams p;
  try {
    loadParametersYaml(path, &p);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "w_s + w_r + w_h");
  }
  std::ofstream(path, std::ios::trunc) << "resolutoin_m: 0.04\n";
  EXPECT_THROW(loadParametersYaml(path, &p), ConfigError);
  EXPECT_THROW(loadParametersYaml(path + ".missing", &p), ConfigError);
}

}  // namespace
}  // namespace me
