// SPDX-License-Identifier: MIT
#include "wardtone/core/adaptation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace wardtone {
namespace {

// Feeds a width x height picture given row by row and returns the summary,
// running the second pass when the settings need one.
LuminanceSummary summarise(const AdaptationSettings& settings, const std::vector<std::vector<double>>& rows) {
  const auto width = static_cast<std::int64_t>(rows.front().size());
  const auto height = static_cast<std::int64_t>(rows.size());
  LuminanceStatistics statistics(settings, width, height);
  for (std::int64_t y = 0; y < height; ++y) statistics.add_row(y, rows[static_cast<std::size_t>(y)]);
  if (statistics.needs_second_pass()) {
    statistics.begin_second_pass();
    for (std::int64_t y = 0; y < height; ++y) statistics.add_row_second_pass(y, rows[static_cast<std::size_t>(y)]);
  }
  return statistics.summary();
}

TEST(LuminanceStatistics, MeanLogMeanMinMax) {
  AdaptationSettings settings;
  auto s = summarise(settings, {{1.0, 10.0, 100.0}, {1000.0, 0.0, 0.5}});
  EXPECT_EQ(s.pixels, 6);
  EXPECT_EQ(s.positive_pixels, 5);
  EXPECT_DOUBLE_EQ(s.mean, 1111.5 / 6.0);
  EXPECT_DOUBLE_EQ(s.min, 0.0);
  EXPECT_DOUBLE_EQ(s.max, 1000.0);
  // Zero carries no data: the log-mean runs over the five positive pixels.
  EXPECT_NEAR(s.logmean, std::exp((std::log(1.0) + std::log(10.0) + std::log(100.0) + std::log(1000.0) +
                                   std::log(0.5)) / 5.0),
              1e-12);
  EXPECT_FALSE(s.median.has_value());
}

TEST(LuminanceStatistics, LogMeanFloorsTinyValues) {
  AdaptationSettings settings;
  auto s = summarise(settings, {{1e-9, 1.0}});
  EXPECT_NEAR(s.logmean, std::exp((std::log(1e-6) + 0.0) / 2.0), 1e-15);
}

TEST(LuminanceStatistics, NonFiniteAndNegativePixelsAreCountedAndLeftOut) {
  AdaptationSettings settings;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto s = summarise(settings, {{2.0, nan, -1.0}, {inf, 4.0, -inf}});
  EXPECT_EQ(s.invalid_pixels, 4);
  EXPECT_EQ(s.pixels, 2);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
}

TEST(LuminanceStatistics, DoublePrecisionHoldsValuesBeyondFloatRange) {
  AdaptationSettings settings;
  auto s = summarise(settings, {{1e40, 1e40, 0.0, 0.0}});
  EXPECT_DOUBLE_EQ(s.mean, 5e39);
  EXPECT_DOUBLE_EQ(s.max, 1e40);
}

TEST(LuminanceStatistics, LogMeanMatchesOneLogPerPixelOverEveryDecade) {
  // The logs are taken per batch of products; 1000 values (not a multiple
  // of the batch) from the floor to beyond float range.
  std::vector<double> row;
  double reference = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double value = std::pow(10.0, -6.0 + 46.5 * i / 999.0) * (1.0 + 0.37 * std::sin(i));
    row.push_back(value);
    reference += std::log(value);
  }
  const auto summary = summarise({}, {row});
  EXPECT_NEAR(std::log(summary.logmean), reference / 1000.0, 1e-12);
}

TEST(LuminanceStatistics, HalfSumFractionCountsLuminancesBeyondFloatRange) {
  // One pixel beyond FLT_MAX carries nearly all of the sum: half of it is
  // half of that pixel (the bin's pixels count as equal), 0.5 of 100.
  std::vector<double> row(100, 1.0);
  row[42] = 3e40;
  const auto summary = summarise({}, {row});
  EXPECT_NEAR(summary.half_sum_pixel_fraction, 0.005, 1e-9);
}

TEST(LuminanceStatistics, RegionRestrictsTheStatistic) {
  AdaptationSettings settings;
  settings.region = Region{1, 1, 2, 1};
  auto s = summarise(settings, {{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0}, {7.0, 8.0, 9.0}});
  EXPECT_EQ(s.pixels, 2);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.min, 5.0);
}

TEST(LuminanceStatistics, ExclusionLeavesOutPixelsAtOrAboveTheThreshold) {
  AdaptationSettings settings;
  settings.exclude_above = 100.0;
  auto s = summarise(settings, {{10.0, 100.0, 1e9, 30.0}});
  EXPECT_EQ(s.excluded_pixels, 2);
  EXPECT_EQ(s.pixels, 2);
  EXPECT_DOUBLE_EQ(s.mean, 20.0);
  EXPECT_DOUBLE_EQ(s.max, 30.0);
}

TEST(LuminanceStatistics, MedianOfOddAndEvenCounts) {
  AdaptationSettings settings;
  settings.kind = AdaptationKind::median;
  EXPECT_DOUBLE_EQ(*summarise(settings, {{5.0, 1.0, 3.0}}).median, 3.0);
  EXPECT_DOUBLE_EQ(*summarise(settings, {{5.0, 1.0}, {3.0, 100.0}}).median, 4.0);
  EXPECT_DOUBLE_EQ(*summarise(settings, {{0.0, 0.0, 7.0}}).median, 0.0);
}

TEST(LuminanceStatistics, MedianIsExactForFloatValuesOverManyDecades) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> exponent(-4.0, 7.0);
  std::vector<std::vector<double>> rows(37, std::vector<double>(53));
  std::vector<double> all;
  for (auto& row : rows)
    for (double& value : row) {
      value = static_cast<double>(static_cast<float>(std::pow(10.0, exponent(random))));
      all.push_back(value);
    }
  std::sort(all.begin(), all.end());
  const double expected = 0.5 * (all[(all.size() - 1) / 2] + all[all.size() / 2]);
  AdaptationSettings settings;
  settings.kind = AdaptationKind::median;
  EXPECT_DOUBLE_EQ(*summarise(settings, rows).median, expected);
}

TEST(LuminanceStatistics, MergedPartsEqualTheWhole) {
  AdaptationSettings settings;
  std::vector<std::vector<double>> rows{{1.0, 2.0}, {3.0, 400.0}, {0.25, 6.0}};
  LuminanceStatistics top(settings, 2, 3), bottom(settings, 2, 3);
  top.add_row(0, rows[0]);
  bottom.add_row(1, rows[1]);
  bottom.add_row(2, rows[2]);
  top.merge(bottom);
  auto merged = top.summary();
  auto whole = summarise(settings, rows);
  EXPECT_EQ(merged.pixels, whole.pixels);
  EXPECT_DOUBLE_EQ(merged.mean, whole.mean);
  EXPECT_DOUBLE_EQ(merged.logmean, whole.logmean);
  EXPECT_DOUBLE_EQ(merged.min, whole.min);
  EXPECT_DOUBLE_EQ(merged.max, whole.max);
}

TEST(LuminanceStatistics, HalfSumFractionFindsTheLightSources) {
  // 9,996 pixels at 10 cd/m² and 4 at 1e6: the four carry 97.6% of the sum.
  AdaptationSettings settings;
  std::vector<std::vector<double>> rows(100, std::vector<double>(100, 10.0));
  rows[0][0] = rows[0][1] = rows[50][50] = rows[99][99] = 1e6;
  auto s = summarise(settings, rows);
  // Half of the sum is 2,049,980: two sun pixels and 5% of a third.
  EXPECT_NEAR(s.half_sum_pixel_fraction, 2.04998 / 1e4, 1e-12);

  std::vector<std::vector<double>> even(10, std::vector<double>(10, 3.0));
  EXPECT_NEAR(summarise(settings, even).half_sum_pixel_fraction, 0.5, 1e-12);
}

TEST(WorldAdaptation, FollowsTheChosenStatistic) {
  LuminanceSummary summary;
  summary.mean = 10.0;
  summary.logmean = 4.0;
  summary.median = 5.0;
  AdaptationSettings settings;
  EXPECT_DOUBLE_EQ(world_adaptation(settings, summary), 10.0);
  settings.kind = AdaptationKind::logmean;
  EXPECT_DOUBLE_EQ(world_adaptation(settings, summary), 4.0);
  settings.kind = AdaptationKind::median;
  EXPECT_DOUBLE_EQ(world_adaptation(settings, summary), 5.0);
  settings.kind = AdaptationKind::fixed;
  settings.fixed_luminance = 123.0;
  EXPECT_DOUBLE_EQ(world_adaptation(settings, summary), 123.0);
  EXPECT_EQ(to_string(AdaptationKind::logmean), "logmean");
}

}  // namespace
}  // namespace wardtone
