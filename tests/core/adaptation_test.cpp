// SPDX-License-Identifier: MIT
#include "wardtone/core/adaptation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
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

// Rows taken two at a time give what they give one after the other, to the
// last bit, whichever path the pair takes: whole rows through the paired
// kernel, a region or an exclusion row by row. Zeros of both signs in the
// pairs test that the minimum keeps the first of equal values.
TEST(LuminanceStatistics, TwoRowsAtOnceEqualOneAfterTheOther) {
  std::mt19937_64 random(20261225);
  std::lognormal_distribution<double> luminance(1.0, 4.0);
  std::uniform_int_distribution<int> pick(0, 99);
  const double specials[] = {0.0, -0.0, std::numeric_limits<double>::quiet_NaN(), -2.0, 1e200, 1e-12};
  const std::int64_t width = 203, height = 9;
  std::vector<std::vector<double>> rows(height, std::vector<double>(width));
  for (auto& row : rows)
    for (double& value : row)
      value = pick(random) < 8 ? specials[static_cast<std::size_t>(pick(random)) % std::size(specials)]
                               : luminance(random);
  rows[1][0] = -0.0;  // rows 1 and 2's first zero: their minimum must stay -0.0
  rows[2][0] = 0.0;

  AdaptationSettings whole, region, excluding;
  region.region = Region{5, 1, 150, 6};
  excluding.exclude_above = 50.0;
  for (const AdaptationSettings& settings : {whole, region, excluding}) {
    LuminanceStatistics single(settings, width, height), paired(settings, width, height);
    std::vector<RowTotals> single_totals(height), paired_totals(height);
    for (std::int64_t y = 0; y < height; ++y)
      single.add_row(y, rows[static_cast<std::size_t>(y)], single_totals[static_cast<std::size_t>(y)]);
    for (std::int64_t y = 0; y + 1 < height; y += 2) {
      const auto r = static_cast<std::size_t>(y);
      paired.add_two_rows(y, rows[r], rows[r + 1], paired_totals[r], paired_totals[r + 1]);
    }
    paired.add_row(height - 1, rows.back(), paired_totals.back());
    for (std::size_t y = 0; y < rows.size(); ++y) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(paired_totals[y].sum), std::bit_cast<std::uint64_t>(single_totals[y].sum))
          << "row " << y;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(paired_totals[y].log_sum),
                std::bit_cast<std::uint64_t>(single_totals[y].log_sum))
          << "row " << y;
      single.add_totals(single_totals[y]);
      paired.add_totals(paired_totals[y]);
    }
    const LuminanceSummary a = single.summary(), b = paired.summary();
    EXPECT_GT(a.pixels, 0);
    EXPECT_EQ(b.pixels, a.pixels);
    EXPECT_EQ(b.positive_pixels, a.positive_pixels);
    EXPECT_EQ(b.invalid_pixels, a.invalid_pixels);
    EXPECT_EQ(b.too_large_pixels, a.too_large_pixels);
    EXPECT_EQ(b.excluded_pixels, a.excluded_pixels);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(b.min), std::bit_cast<std::uint64_t>(a.min));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(b.max), std::bit_cast<std::uint64_t>(a.max));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(b.mean), std::bit_cast<std::uint64_t>(a.mean));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(b.logmean), std::bit_cast<std::uint64_t>(a.logmean));
    EXPECT_EQ(b.half_sum_pixel_fraction, a.half_sum_pixel_fraction);
  }
  // Rows 1 and 2 taken together keep row 1's -0.0 ahead of row 2's +0.0.
  LuminanceStatistics check(whole, width, height);
  RowTotals first, second;
  check.add_two_rows(1, rows[1], rows[2], first, second);
  EXPECT_TRUE(std::signbit(check.summary().min));
}

// Zeros of both signs: the minimum keeps -0.0 and the maximum +0.0 in
// whatever order the rows and the threads' parts come, so that the
// report's lum_min cannot change with the scheduling.
TEST(LuminanceStatistics, ASignedZeroMinimumDoesNotDependOnTheOrder) {
  const AdaptationSettings settings;
  const std::vector<double> plus{0.0, 0.0, 0.0, 0.0, 0.0}, minus{-0.0, -0.0, -0.0, -0.0, -0.0};
  for (const bool plus_first : {true, false}) {
    SCOPED_TRACE(plus_first ? "+0 first" : "-0 first");
    LuminanceStatistics whole(settings, 5, 2);
    whole.add_row(0, plus_first ? plus : minus);
    whole.add_row(1, plus_first ? minus : plus);
    EXPECT_TRUE(std::signbit(whole.summary().min));
    EXPECT_FALSE(std::signbit(whole.summary().max));

    LuminanceStatistics paired(settings, 5, 2);
    RowTotals first, second;
    paired.add_two_rows(0, plus_first ? plus : minus, plus_first ? minus : plus, first, second);
    EXPECT_TRUE(std::signbit(paired.summary().min));
    EXPECT_FALSE(std::signbit(paired.summary().max));

    LuminanceStatistics part(settings, 5, 2), other(settings, 5, 2);
    part.add_row(0, plus_first ? plus : minus);
    other.add_row(1, plus_first ? minus : plus);
    part.merge(other);
    EXPECT_TRUE(std::signbit(part.summary().min));
    EXPECT_FALSE(std::signbit(part.summary().max));
  }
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
