// ParamReader: values, defaults, missing required and wrong-typed parameters, unknown keys.
#include "marsupial_explorer/ros/param_reader.h"

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>

namespace me {
namespace {

TEST(ParamReader, ReadsValuesAndKeepsDefaults) {
  ros::NodeHandle nh("~");
  ParamReader r(nh);
  double voxel = 0.1, from_int = 0.0, absent = 7.5;
  int per_side = 8;
  float fvoxel = 0.0f;
  std::string mode = "ground";
  bool enabled = false;
  std::vector<double> weights;
  r.optional("voxel_size_m", &voxel)
      .optional("voxels_per_side", &per_side)
      .optional("integer_for_double", &from_int)
      .optional("absent_m", &absent)
      .optional("mode", &mode)
      .optional("enabled", &enabled)
      .required("weights", &weights)
      .optional("voxel_size_m", &fvoxel);
  EXPECT_DOUBLE_EQ(voxel, 0.05);
  EXPECT_FLOAT_EQ(fvoxel, 0.05f);
  EXPECT_EQ(per_side, 16);
  EXPECT_DOUBLE_EQ(from_int, 3.0);
  EXPECT_DOUBLE_EQ(absent, 7.5);
  EXPECT_EQ(mode, "aerial");
  EXPECT_TRUE(enabled);
  EXPECT_EQ(weights, (std::vector<double>{0.5, 0.25, 0.25}));
}

TEST(ParamReader, MissingRequiredAndWrongTypeNameTheParameter) {
  ros::NodeHandle nh("~");
  ParamReader r(nh);
  double d = 0.0;
  std::uint32_t count = 0;
  try {
    r.required("max_range_m", &d);
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'/reader/max_range_m' is required"), std::string::npos)
        << e.what();
  }
  try {
    r.optional("wrong_type", &d);
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'/reader/wrong_type' has the wrong type"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(r.optional("negative_count", &count), ConfigError);
}

TEST(ParamReader, ReportsParametersNoOneRead) {
  ros::NodeHandle nh("~");
  ParamReader r(nh);
  double voxel = 0.0, ivd = 0.0;
  int per_side = 0;
  std::string mode;
  bool enabled = false;
  std::vector<double> weights;
  std::string wrong;
  int neg = 0;
  r.optional("voxel_size_m", &voxel)
      .optional("voxels_per_side", &per_side)
      .optional("integer_for_double", &ivd)
      .optional("mode", &mode)
      .optional("enabled", &enabled)
      .optional("weights", &weights)
      .optional("wrong_type", &wrong)
      .optional("negative_count", &neg);
  auto unknown = r.unknownParameters();
  std::sort(unknown.begin(), unknown.end());
  EXPECT_EQ(unknown, (std::vector<std::string>{"/reader/nested/a", "/reader/nested/b",
                                               "/reader/voxel_size_mm"}));
  EXPECT_EQ(r.warnUnknown(), 3u);
  try {
    r.rejectUnknown();
    ADD_FAILURE() << "no ConfigError for the unknown parameters";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "/reader/nested/a");
    const std::string what = e.what();
    EXPECT_NE(what.find("'/reader/voxel_size_mm'"), std::string::npos) << what;
    EXPECT_NE(what.find("misspelled"), std::string::npos) << what;
  }
  int a = 0, b = 0;
  r.optional("voxel_size_mm", &voxel).optional("nested/a", &a).optional("nested/b", &b);
  EXPECT_EQ(a + b, 3);
  EXPECT_NO_THROW(r.rejectUnknown());  // now every one has been read
}

}  // namespace
}  // namespace me

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "reader");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
