// Stage 6, the roughness threshold ϖ: Otsu on log10 e, clamped to
// [minimum, maximum] (defaults 0.02, 0.2), on log-normal samples.
#include "sherd/rough_threshold.h"

#include "sherd/errors.h"
#include "sherd/face_types.h"

#include "grids.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace sherd {
namespace {

/// `count` values 10^(log10(centre) + 0.1·N(0,1)), the normal cut at ±3σ:
/// a spread of 0.1 decade, all within a factor 10^0.3 ≈ 2 of the centre.
std::vector<float> log_normal(float centre, std::size_t count, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0, 0.1);
  std::vector<float> e(count);
  for (float& x : e) x = float(centre * std::pow(10.0, std::clamp(normal(random), -0.3, 0.3)));
  return e;
}

TEST(RoughThreshold, UnimodalSampleGivesAWeakSplit) {
  // One log-normal population around 1e-3 (within the clamp [1e-4, 1e-2]):
  // Otsu cuts it near its middle, and the between-class share of a normal
  // cut at its mean is 2/π ≈ 0.64 — under the weak mark. Two modes two
  // decades apart are far above it (see below), and a sample whose split
  // is clamped is never called weak: it is the no-fracture case.
  const auto e = log_normal(1e-3f, 1000, 3);
  const RoughThresholdParams clamp{.fixed = {}, .log_floor = 1e-6, .minimum = 1e-4, .maximum = 1e-2};
  const RoughThreshold t = choose_rough_threshold(e, clamp);
  EXPECT_NEAR(t.separability, 2 / std::numbers::pi, 0.05);
  EXPECT_TRUE(t.weak);
  EXPECT_FALSE(choose_rough_threshold(e, {.fixed = {}, .log_floor = 1e-6, .minimum = 5e-3, .maximum = 1e-2}).weak);
  auto two = e;
  const auto rough = log_normal(1e-1f, 1000, 4);
  two.insert(two.end(), rough.begin(), rough.end());
  EXPECT_FALSE(choose_rough_threshold(two, {.fixed = {}, .log_floor = 1e-6, .minimum = 1e-4, .maximum = 1}).weak);
}

TEST(RoughThreshold, BimodalSampleIsSplitBetweenTheModes) {
  // Half around 1e-3 (all below 2e-3), half around 1e-1 (all above 5e-2).
  // Otsu's threshold falls in the gap between them (every cut in the gap
  // separates the classes equally well); clamped to [0.02, 0.2] it stays in
  // the gap, so exactly the rough half is rough. log e is almost all
  // between-class variance: modes 2 decades apart (variance 1), spread 0.1
  // (variance 0.01): 1/1.01 ≈ 0.99.
  auto e = log_normal(1e-3f, 500, 1);
  const auto rough_half = log_normal(1e-1f, 500, 2);
  e.insert(e.end(), rough_half.begin(), rough_half.end());
  const float smooth_max = *std::max_element(e.begin(), e.begin() + 500);
  const float rough_min = *std::min_element(e.begin() + 500, e.end());
  ASSERT_LT(smooth_max, 2e-3f);
  ASSERT_GT(rough_min, 5e-2f);
  const RoughThreshold t = choose_rough_threshold(e);
  EXPECT_TRUE(t.automatic);
  EXPECT_GE(t.otsu, smooth_max);
  EXPECT_LT(t.otsu, rough_min);
  EXPECT_GE(t.value, smooth_max);
  EXPECT_LT(t.value, rough_min);
  EXPECT_GT(t.separability, 0.95);
  const auto rough = rough_points(e, t.value);
  for (std::size_t i = 0; i < e.size(); ++i) EXPECT_EQ(rough[i], i >= 500) << "sample " << i;
}

TEST(RoughThreshold, UnimodalSmoothSampleIsClampedToMinimum) {
  // All around 1e-3 (below 2e-3): Otsu cuts the one mode in two, far below
  // minimum = 0.02; clamped to it, no point is rough.
  const auto e = log_normal(1e-3f, 1000, 3);
  RoughThresholdParams params;
  params.minimum = 0.02;
  const RoughThreshold t = choose_rough_threshold(e, params);
  EXPECT_TRUE(t.automatic);
  EXPECT_LT(t.otsu, 2e-3);
  EXPECT_EQ(t.value, params.minimum);
  EXPECT_EQ(test::count_nonzero(rough_points(e, t.value)), 0u);
}

TEST(RoughThreshold, AllRoughSampleIsClampedToMaximum) {
  // All around 0.5 (above 0.25): Otsu cuts the one mode in two, above
  // maximum = 0.2; clamped to it, every point is rough.
  const auto e = log_normal(0.5f, 1000, 4);
  const RoughThresholdParams params;
  const RoughThreshold t = choose_rough_threshold(e, params);
  EXPECT_TRUE(t.automatic);
  EXPECT_GT(t.otsu, 0.25);
  EXPECT_EQ(t.value, params.maximum);
  EXPECT_EQ(test::count_nonzero(rough_points(e, t.value)), e.size());
}

TEST(RoughThreshold, FixedThresholdIsReturnedAsGiven) {
  const auto e = log_normal(1e-1f, 100, 5);
  const RoughThreshold t = choose_rough_threshold(e, {.fixed = 0.07});
  EXPECT_FALSE(t.automatic);
  EXPECT_EQ(t.value, 0.07);
}

TEST(RoughThreshold, NonPositiveFixedThresholdThrows) {
  const auto e = log_normal(1e-1f, 100, 6);
  EXPECT_THROW((void)choose_rough_threshold(e, {.fixed = 0.0}), InvalidParams);
  EXPECT_THROW((void)choose_rough_threshold(e, {.fixed = -0.1}), InvalidParams);
  EXPECT_THROW((void)choose_rough_threshold(e, {.fixed = std::nan("")}), InvalidParams);
}

}  // namespace
}  // namespace sherd
