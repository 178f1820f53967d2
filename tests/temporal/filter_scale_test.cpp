// The denoiser's step-back on accumulated inputs (temporal/filter_scale.h): the delta-method
// standard error of a ratio of means against the spread of many independent ratios, and the
// schedule's properties.

#include "penumbra/temporal/filter_scale.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace penumbra {
namespace {

// Correlated (s, u) per frame: u a noisy estimate, s = u times a Bernoulli visibility: the
// standard error the formula gives from one history matches the spread of r over histories.
TEST(FilterScale, RatioStandardErrorMatchesTheSpreadOfRatios) {
  std::mt19937 rng(7);
  std::gamma_distribution<float> estimate(4.0f, 0.25f);  // mean 1, heavy-ish right tail
  std::bernoulli_distribution visible(0.3);
  const int frames = 200, histories = 2000;
  double sumR = 0, sumR2 = 0, sumSe = 0;
  for (int h = 0; h < histories; ++h) {
    double s = 0, u = 0, ss = 0, uu = 0, su = 0;
    for (int f = 0; f < frames; ++f) {
      const float uf = estimate(rng), sf = visible(rng) ? uf : 0.0f;
      s += sf, u += uf, ss += sf * sf, uu += uf * uf, su += sf * uf;
    }
    const float n = float(frames);
    const float se = RatioStandardError(n, float(s / n), float(u / n), float(ss / n), float(uu / n), float(su / n));
    const double r = s / u;
    sumR += r, sumR2 += r * r, sumSe += se;
  }
  const double mean = sumR / histories, spread = std::sqrt(sumR2 / histories - mean * mean);
  EXPECT_NEAR(sumSe / histories, spread, 0.05 * spread) << spread;
}

TEST(FilterScale, UndefinedBelowTwoFramesOrWithoutEstimate) {
  EXPECT_TRUE(std::isinf(RatioStandardError(1, 0.5f, 1, 0.5f, 1, 0.5f)));
  EXPECT_TRUE(std::isinf(RatioStandardError(8, 0, 0, 0, 0, 0)));
  EXPECT_EQ(RatioStandardError(8, 0.5f, 1, 0.25f, 1, 0.5f), 0.0f);  // every frame the same
}

TEST(FilterScale, FollowsTheScheduleThenTheStandardError) {
  EXPECT_EQ(FilterScale(1, INFINITY), 1.0f);
  EXPECT_NEAR(FilterScale(4, 0), std::pow(4.0f, -0.25f), 1e-6f);  // early: the schedule, whatever the error
  EXPECT_NEAR(FilterScale(ScheduledFrames, 1), 0.5f, 1e-6f);
  EXPECT_NEAR(FilterScale(ScheduledFrames, 0), 0.5f, 1e-6f);  // continuous at the switch
  EXPECT_NEAR(FilterScale(1024, 1), 0.5f, 1e-6f);             // still noisy: keeps its filter
  EXPECT_NEAR(FilterScale(1024, 0), 2 / 32.0f, 1e-6f);        // converged: 2/sqrt(n)
  EXPECT_NEAR(FilterScale(1024, ConvergedRatioError / 2), 0.25f, 1e-6f);
  for (float n = 1; n < 5000; n *= 1.3f)
    for (float se : {0.0f, 0.01f, 0.1f, 1.0f}) {
      EXPECT_LE(FilterScale(n, se), 1.0f);
      EXPECT_GE(FilterScale(n, se), std::min(std::pow(n, -0.25f), 2 / std::sqrt(n)) - 1e-6f);  // the old schedule
    }
}

}  // namespace
}  // namespace penumbra
