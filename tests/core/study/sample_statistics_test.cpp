// SPDX-License-Identifier: Apache-2.0
// Sample statistics against values computed by hand (quantiles: type 7, as
// numpy.quantile's default gives them).
#include "study/sample_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace ldem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SampleStatistics, MatchHandComputedValues) {
  const std::vector<double> values{4, 1, 3, 2};
  const SampleStatistics s = sample_statistics(values);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(5.0 / 3.0));  // sum of squares 5, divisor n - 1
  EXPECT_DOUBLE_EQ(s.cv, std::sqrt(5.0 / 3.0) / 2.5);
  EXPECT_DOUBLE_EQ(s.q05, 1.15);  // h = 3 * 0.05 = 0.15: 1 + 0.15 * (2 - 1)
  EXPECT_DOUBLE_EQ(s.q50, 2.5);
  EXPECT_DOUBLE_EQ(s.q95, 3.85);
}

TEST(SampleStatistics, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> sorted{10, 20, 40};
  EXPECT_DOUBLE_EQ(quantile(sorted, 0.0), 10);
  EXPECT_DOUBLE_EQ(quantile(sorted, 0.25), 15);
  EXPECT_DOUBLE_EQ(quantile(sorted, 0.75), 30);
  EXPECT_DOUBLE_EQ(quantile(sorted, 1.0), 40);
  EXPECT_DOUBLE_EQ(quantile(std::vector<double>{7}, 0.95), 7);
}

TEST(SampleStatistics, UndefinedValuesAreLeftOut) {
  const SampleStatistics s = sample_statistics(std::vector<double>{kNaN, 5, kNaN});
  EXPECT_EQ(s.count, 1u);
  EXPECT_EQ(s.mean, 5);
  EXPECT_TRUE(std::isnan(s.std));  // one value has no sample spread
  EXPECT_TRUE(std::isnan(s.cv));
  EXPECT_EQ(s.q05, 5);
  EXPECT_EQ(s.q95, 5);
  const SampleStatistics none = sample_statistics(std::vector<double>{kNaN});
  EXPECT_EQ(none.count, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.q50));
}

TEST(SampleStatistics, ACoefficientOfVariationNeedsANonZeroMean) {
  const SampleStatistics s = sample_statistics(std::vector<double>{-1, 1});
  EXPECT_EQ(s.mean, 0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.0));
  EXPECT_TRUE(std::isnan(s.cv));
  EXPECT_DOUBLE_EQ(sample_statistics(std::vector<double>{-2, -4}).cv, std::sqrt(2.0) / 3.0);
}

TEST(SampleStatistics, NearlyEqualValuesKeepTheirSmallSpread) {
  const std::vector<double> values{1e9 + 1, 1e9 + 2, 1e9 + 3};
  EXPECT_DOUBLE_EQ(sample_statistics(values).std, 1.0);
}

}  // namespace
}  // namespace ldem
