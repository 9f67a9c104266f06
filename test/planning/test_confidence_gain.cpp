// Eqs. 5–7 exactly, including the penalty case and unknown values.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/planning/confidence.h"
#include "marsupial_explorer/planning/volumetric_gain.h"

#include <gtest/gtest.h>

#include <cmath>

namespace me {
namespace {

TEST(Confidence, NodeConfidenceIsTheSigmoidOfEq6) {
  ConfidenceConfig c;
  c.w_g = 2.0;
  c.w_s = 1.5;
  c.w_v = 0.5;
  const ConfidenceEvaluator e(c);
  const double x = 2.0 * 0.8 + 1.5 * 0.6 + 0.5 * 1.2;
  EXPECT_DOUBLE_EQ(e.nodeConfidence(0.8, 0.6, 1.2), 1.0 / (1.0 + std::exp(-x)));
  EXPECT_DOUBLE_EQ(e.nodeConfidence(0.0, 0.0, 0.0), 0.5);
  // Unknown traversability takes the configured value, a non-finite gain counts as 0.
  const double xu = 2.0 * c.unknown_geometric + 1.5 * 0.6;
  const double xs = 2.0 * 0.8 + 1.5 * c.unknown_semantic;
  EXPECT_DOUBLE_EQ(e.nodeConfidence(0.8, std::nan(""), 0.0), 1.0 / (1.0 + std::exp(-xs)));
  EXPECT_DOUBLE_EQ(e.nodeConfidence(std::nan(""), 0.6, std::nan("")), 1.0 / (1.0 + std::exp(-xu)));
  EXPECT_GT(e.nodeConfidence(1.0, 1.0, 0.0), e.nodeConfidence(0.9, 1.0, 0.0));
}

TEST(Confidence, PathConfidenceIsEq7WithPenalty) {
  ConfidenceConfig c;
  c.c_crit = 0.7;
  c.lambda = 2.0;
  const ConfidenceEvaluator e(c);
  const auto ok = e.pathConfidence({0.9, 0.8, 0.75});
  EXPECT_FALSE(ok.penalized);
  EXPECT_DOUBLE_EQ(ok.confidence, (0.9 + 0.8 + 0.75) / 3.0);
  EXPECT_EQ(ok.first_critical, PathConfidence::kNone);
  const auto bad = e.pathConfidence({0.9, 0.8, 0.7, 0.2, 0.9});
  EXPECT_TRUE(bad.penalized);
  EXPECT_EQ(bad.first_critical, 2u);  // C <= C_crit: equality is critical
  EXPECT_DOUBLE_EQ(bad.confidence, std::exp(-2.0) * (0.9 + 0.8 + 0.7 + 0.2 + 0.9) / 5.0);
  EXPECT_DOUBLE_EQ(bad.mean, (0.9 + 0.8 + 0.7 + 0.2 + 0.9) / 5.0);  // before the penalty
  EXPECT_DOUBLE_EQ(ok.mean, ok.confidence);
  const auto nan = e.pathConfidence({0.9, std::nan("")});
  EXPECT_TRUE(nan.penalized);
  EXPECT_EQ(nan.first_critical, 1u);
  EXPECT_EQ(e.pathConfidence({}).confidence, 0.0);
}

TEST(Confidence, ConfigIsValidated) {
  ConfidenceConfig c;
  c.c_crit = 1.5;
  EXPECT_THROW(ConfidenceEvaluator{c}, ConfigError);
  c = ConfidenceConfig{};
  c.w_g = -1.0;
  EXPECT_THROW(ConfidenceEvaluator{c}, ConfigError);
}

TEST(VolumetricGain, IsEq5OnNormalisedCounts) {
  VolumetricGainConfig c;
  c.w_unknown = 1.0;
  c.w_free = 0.2;
  c.w_occupied = 0.5;
  const FrustumCounts counts{60, 30, 10};
  const double expected =
      std::log((1.0 * std::exp(0.6) + 0.2 * std::exp(0.3)) / (0.5 * std::exp(0.1)));
  EXPECT_NEAR(volumetricGain(counts, c), expected, 1e-12);
  // More unknown, more gain; more occupied, less gain.
  EXPECT_GT(volumetricGain({90, 5, 5}, c), volumetricGain({5, 90, 5}, c));
  EXPECT_GT(volumetricGain({5, 90, 5}, c), volumetricGain({5, 5, 90}, c));
  EXPECT_NEAR(volumetricGain({0, 0, 0}, c), std::log(1.2 / 0.5), 1e-12);
  c.w_occupied = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace me
