// Paper eq. 2: T^s(α, θ) = α·exp(−θ/α): values, monotonicity per class, α = 0.
#include "marsupial_explorer/common/config_check.h"
#include "marsupial_explorer/common/types.h"
#include "marsupial_explorer/semantics/traversability_decay.h"

#include <gtest/gtest.h>

#include <cmath>

namespace me {
namespace {

TEST(SemanticTraversability, MatchesEquationTwo) {
  EXPECT_FLOAT_EQ(semanticTraversability(1.0f, 0.0f), 1.0f);
  EXPECT_FLOAT_EQ(semanticTraversability(0.6f, 0.0f), 0.6f);
  EXPECT_NEAR(semanticTraversability(1.0f, 0.5f), std::exp(-0.5), 1e-6);
  EXPECT_NEAR(semanticTraversability(0.5f, 0.25f), 0.5 * std::exp(-0.5), 1e-6);
  EXPECT_NEAR(semanticTraversability(0.2f, 0.1f), 0.2 * std::exp(-0.5), 1e-6);
}

TEST(SemanticTraversability, AlphaZeroIsZeroWithoutDivisionByZero) {
  EXPECT_EQ(semanticTraversability(0.0f, 0.0f), 0.0f);
  EXPECT_EQ(semanticTraversability(0.0f, 1.0f), 0.0f);
  EXPECT_TRUE(std::isnan(semanticTraversability(0.5f, kUnknownF)));
}

TEST(TraversabilityDecay, DecreasesWithSlopeAndKeepsClassOrder) {
  const TraversabilityDecay decay{TraversabilityDecay::Config{}};
  for (int c = 1; c < kNumTerrainClasses; ++c) {
    float previous = decay.compute(c, 0.0f);
    EXPECT_FLOAT_EQ(previous, decay.alpha(static_cast<TerrainClass>(c)));
    for (float theta = 0.05f; theta < 1.6f; theta += 0.05f) {
      const float t = decay.compute(c, theta);
      EXPECT_LT(t, previous) << "class " << c << " theta " << theta;
      EXPECT_GE(t, 0.0f);
      previous = t;
    }
  }
  for (float theta = 0.0f; theta < 1.6f; theta += 0.1f) {
    EXPECT_EQ(decay.compute(0, theta), 0.0f);
    EXPECT_LT(decay.compute(1, theta), decay.compute(2, theta));
    EXPECT_LT(decay.compute(2, theta), decay.compute(3, theta));
  }
  EXPECT_TRUE(std::isnan(decay.compute(kNoTerrainClass, 0.0f)));
}

TEST(TraversabilityDecay, ImageMatchesScalar) {
  const TraversabilityDecay decay{TraversabilityDecay::Config{}};
  cv::Mat labels(2, 3, CV_8UC1), slope(2, 3, CV_32FC1), t;
  const std::uint8_t l[6] = {0, 1, 2, 3, 255, 3};
  const float s[6] = {0.1f, 0.2f, 0.3f, 0.4f, 0.1f, kUnknownF};
  for (int i = 0; i < 6; ++i) {
    labels.at<std::uint8_t>(i / 3, i % 3) = l[i];
    slope.at<float>(i / 3, i % 3) = s[i];
  }
  decay.computeImage(labels, slope, &t);
  for (int i = 0; i < 6; ++i) {
    const float expected = decay.compute(l[i], s[i]);
    const float got = t.at<float>(i / 3, i % 3);
    if (std::isnan(expected)) {
      EXPECT_TRUE(std::isnan(got)) << i;
    } else {
      EXPECT_NEAR(got, expected, 1e-6) << i;
    }
  }
  EXPECT_THROW(decay.computeImage(labels, cv::Mat(3, 3, CV_32FC1), &t), std::invalid_argument);
}

TEST(TraversabilityDecay, RejectsAlphaOutsideUnitInterval) {
  TraversabilityDecay::Config c;
  c.alpha_rough = 1.5;
  try {
    TraversabilityDecay d(c);
    FAIL() << "accepted alpha 1.5";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.parameter(), "alpha_rough");
  }
}

}  // namespace
}  // namespace me
