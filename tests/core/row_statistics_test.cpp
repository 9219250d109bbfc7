// SPDX-License-Identifier: MIT
// The AVX2 kernel of the statistic's first pass against RowSums::add, pixel
// by pixel: every sum to the last bit, the sign of a zero minimum, the counts
// and the histogram.
#include "../../src/core/row_statistics.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace wardtone {
namespace {

constexpr std::size_t bins = 0x8000;

struct Counted {
  detail::RowSums sums;
  std::vector<std::uint64_t> counts = std::vector<std::uint64_t>(bins, 0);
  std::vector<std::uint64_t> fraction_sums = std::vector<std::uint64_t>(bins, 0);
  std::int64_t invalid = 0, too_large = 0;

  explicit Counted(double min = std::numeric_limits<double>::infinity()) {
    sums.counts = counts.data();
    sums.fraction_sums = fraction_sums.data();
    sums.min = min;
  }
};

Counted scalar(const std::vector<double>& row, double min) {
  Counted c(min);
  for (double value : row)
    if (detail::counts_in_statistic(value, c.invalid, c.too_large)) c.sums.add(value);
  c.sums.flush_log();
  return c;
}

Counted vector(const std::vector<double>& row, double min) {
  Counted c(min);
  detail::add_whole_row_avx2(c.sums, row.data(), row.size(), c.invalid, c.too_large);
  c.sums.flush_log();
  return c;
}

void expect_same(const Counted& a, const Counted& b) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.sums.sum), std::bit_cast<std::uint64_t>(b.sums.sum));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.sums.log_sum), std::bit_cast<std::uint64_t>(b.sums.log_sum));
  EXPECT_EQ(a.sums.exponent_sum, b.sums.exponent_sum);
  EXPECT_EQ(a.sums.pixels, b.sums.pixels);
  EXPECT_EQ(a.sums.positive, b.sums.positive);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.sums.min), std::bit_cast<std::uint64_t>(b.sums.min));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.sums.max), std::bit_cast<std::uint64_t>(b.sums.max));
  EXPECT_EQ(a.invalid, b.invalid);
  EXPECT_EQ(a.too_large, b.too_large);
  EXPECT_TRUE(a.counts == b.counts);
  EXPECT_TRUE(a.fraction_sums == b.fraction_sums);
}

TEST(RowStatisticsKernel, GivesTheScalarSumsBitForBit) {
  if (!detail::statistics_kernel_available()) GTEST_SKIP() << "no AVX2 on this CPU";
  std::mt19937_64 random(20261224);
  std::lognormal_distribution<double> luminance(2.0, 3.0);
  std::uniform_int_distribution<int> pick(0, 99);
  const double specials[] = {0.0,
                             -0.0,
                             -1.0,
                             std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             1e300,  // above max_statistic_luminance
                             1e200,  // counts, beyond float range
                             3.5e38,  // between FLT_MAX and 2^128
                             1e-9,   // below the log mean's floor
                             1e-320};  // subnormal
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE(trial);
    const std::size_t width = 1 + static_cast<std::size_t>(pick(random)) * 7;
    const int special_share = trial % 4 == 0 ? 0 : trial % 4 == 1 ? 2 : 20;  // percent
    std::vector<double> row(width);
    for (double& value : row)
      value = pick(random) < special_share ? specials[static_cast<std::size_t>(pick(random)) % std::size(specials)]
                                           : luminance(random);
    // Runs of black, whose zeros multiply the product by 1.
    if (trial % 3 == 0)
      for (std::size_t x = 0; x < width / 3; ++x) row[x] = 0.0;
    // A minimum carried from earlier rows: -0.0 must stay ahead of a later +0.0.
    const double carried = trial % 5 == 0 ? -0.0 : std::numeric_limits<double>::infinity();
    expect_same(vector(row, carried), scalar(row, carried));
  }
}

// Two rows at once: each row's sums as the scalar loop gives them alone,
// and one histogram holding both rows' counts.
TEST(RowStatisticsKernel, TwoRowsAtOnceGiveEachRowsScalarSums) {
  if (!detail::statistics_kernel_available()) GTEST_SKIP() << "no AVX2 on this CPU";
  std::mt19937_64 random(20261225);
  std::lognormal_distribution<double> luminance(0.0, 5.0);
  std::uniform_int_distribution<int> pick(0, 99);
  const double specials[] = {0.0, -0.0, -3.0, std::numeric_limits<double>::quiet_NaN(), 1e300, 1e200, 1e-12};
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE(trial);
    const std::size_t width = 1 + static_cast<std::size_t>(pick(random)) * 9;
    const int special_share = trial % 3 == 0 ? 0 : trial % 3 == 1 ? 1 : 15;
    std::vector<double> first(width), second(width);
    for (std::vector<double>* row : {&first, &second})
      for (double& value : *row)
        value = pick(random) < special_share ? specials[static_cast<std::size_t>(pick(random)) % std::size(specials)]
                                             : luminance(random);
    const double carried = trial % 4 == 0 ? -0.0 : std::numeric_limits<double>::infinity();

    Counted both(carried);
    detail::RowSums second_sums = both.sums;
    detail::add_two_whole_rows_avx2(both.sums, first.data(), second_sums, second.data(), width, both.invalid,
                                    both.too_large);
    both.sums.flush_log();
    second_sums.flush_log();

    Counted alone_first = scalar(first, carried), alone_second = scalar(second, carried);
    for (std::size_t bin = 0; bin < bins; ++bin) {
      alone_first.counts[bin] += alone_second.counts[bin];
      alone_first.fraction_sums[bin] += alone_second.fraction_sums[bin];
    }
    alone_first.invalid += alone_second.invalid;
    alone_first.too_large += alone_second.too_large;
    expect_same(both, alone_first);
    const detail::RowSums& expected = alone_second.sums;
    const auto same_bits = [](double a, double b) {
      return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
    };
    EXPECT_TRUE(same_bits(second_sums.sum, expected.sum));
    EXPECT_TRUE(same_bits(second_sums.log_sum, expected.log_sum));
    EXPECT_EQ(second_sums.exponent_sum, expected.exponent_sum);
    EXPECT_EQ(second_sums.pixels, expected.pixels);
    EXPECT_EQ(second_sums.positive, expected.positive);
    EXPECT_TRUE(same_bits(second_sums.min, expected.min));
    EXPECT_TRUE(same_bits(second_sums.max, expected.max));
  }
}

TEST(RowStatisticsKernel, BatchesOfLogarithmsEndWhereTheScalarOnesDo) {
  if (!detail::statistics_kernel_available()) GTEST_SKIP() << "no AVX2 on this CPU";
  // 1000 values near 0.5 to 1 whose mantissa product would leave double
  // range if a batch ran past 64: every batch boundary must match.
  std::vector<double> row;
  for (int x = 0; x < 1000; ++x) row.push_back(x % 7 == 0 ? 0.0 : 0.51 + 0.001 * x);
  const Counted a = vector(row, std::numeric_limits<double>::infinity());
  const Counted b = scalar(row, std::numeric_limits<double>::infinity());
  expect_same(a, b);
  EXPECT_EQ(a.sums.positive, 857);
  double reference = 0.0;
  for (double value : row)
    if (value > 0.0) reference += std::log(value);
  EXPECT_NEAR(a.sums.log_sum + static_cast<double>(a.sums.exponent_sum) * std::log(2.0), reference, 1e-9);
}

}  // namespace
}  // namespace wardtone
