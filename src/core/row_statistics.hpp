// SPDX-License-Identifier: MIT
// Internal to LuminanceStatistics: what its first pass sums over one row,
// pixel by pixel in order, and a kernel that does the same four pixels at a
// time with AVX2, bit for bit.
#pragma once

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>

#include "wardtone/core/adaptation.hpp"

namespace wardtone::detail {

// Luminances beyond float range take the patterns above float's +Inf
// (0x7F800000 .. 0x7FFFFFFF, the last 128 coarse bins): the double's own
// pattern from 2^128 up, shifted right by 39 bits, which keeps 13 mantissa
// bits (8192 keys a binade) and preserves the order. DBL_MAX maps to
// 0x7FEFFFFF, so every finite double has a key.
inline constexpr std::uint32_t beyond_float_key = 0x7F800000;
inline constexpr std::uint32_t beyond_float_bin = beyond_float_key >> 16;
inline constexpr std::uint64_t beyond_float_start = 0x47F0000000000000;  // 2^128 as a double's pattern
inline constexpr int beyond_float_shift = 39;

// Non-negative floats order like their bit patterns: the statistic's
// histogram key of a luminance.
inline std::uint32_t float_key(double luminance) {
  // -0.0 passes `>= 0` but its sign bit would index one past the last bin.
  if (!(luminance > 0.0)) return 0;
  if (luminance <= static_cast<double>(FLT_MAX)) return std::bit_cast<std::uint32_t>(static_cast<float>(luminance));
  const auto bits = std::bit_cast<std::uint64_t>(luminance);
  // (FLT_MAX, 2^128): within one float step of FLT_MAX, counted as FLT_MAX.
  if (bits < beyond_float_start) return std::bit_cast<std::uint32_t>(FLT_MAX);
  return beyond_float_key + static_cast<std::uint32_t>((bits - beyond_float_start) >> beyond_float_shift);
}

// The sums of one row's counted pixels. The natural logarithms are summed
// with one std::log per `log_batch` values: the log of a product is the sum
// of the logs, and the product is kept as a mantissa product and an
// exponent sum, so it cannot leave double range. The logarithm was half the
// cost of the whole statistic; this keeps its precision (about log_batch
// ulps per batch, far below what the mean needs). The double sums depend on
// the order of the pixels, so every path adds them in the row's order.
struct RowSums {
  static constexpr int log_batch = 64;  // the product stays above 2^-64
  static constexpr std::uint64_t mantissa_bits = (std::uint64_t{1} << 52) - 1;
  static constexpr std::uint64_t half_exponent = std::uint64_t{1022} << 52;

  double sum = 0.0;
  double log_sum = 0.0;
  double product = 1.0;  // of the mantissas, in [0.5, 1), since the last log
  int pending = 0;       // values in `product`
  std::int64_t exponent_sum = 0;
  std::int64_t pixels = 0, positive = 0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  std::uint64_t* counts = nullptr;         // the coarse histogram's bins
  std::uint64_t* fraction_sums = nullptr;  // and the low 16 bits of their keys

  // A luminance that counts: finite, 0 to max_statistic_luminance.
  void add(double value) {
    ++pixels;
    sum += value;
    if (value > 0.0) {
      ++positive;
      add_log(std::max(value, logmean_floor));
    }
    min = std::min(min, value);
    max = std::max(max, value);
    const std::uint32_t key = float_key(value);
    ++counts[key >> 16];
    fraction_sums[key >> 16] += key & 0xFFFF;
  }
  // value: positive, finite and normal (the logmean floor ensures it).
  void add_log(double value) {
    const auto bits = std::bit_cast<std::uint64_t>(value);
    exponent_sum += static_cast<std::int64_t>(bits >> 52) - 1022;
    product *= std::bit_cast<double>((bits & mantissa_bits) | half_exponent);
    if (++pending == log_batch) flush_log();
  }
  void flush_log() {
    if (pending == 0) return;
    log_sum += std::log(product);
    product = 1.0;
    pending = 0;
  }
};

// Whether a luminance counts. NaN, negative, +Inf, and finite values too
// large to sum (see max_statistic_luminance) do not, and are counted here,
// in one comparison each way.
inline bool counts_in_statistic(double value, std::int64_t& invalid, std::int64_t& too_large) {
  if (value >= 0.0 && value <= max_statistic_luminance) [[likely]]
    return true;
  ++invalid;
  too_large += value > max_statistic_luminance && value < std::numeric_limits<double>::infinity() ? 1 : 0;
  return false;
}

// True when this CPU can run add_whole_row_avx2.
bool statistics_kernel_available();

// For a row that counts whole (no region, no area, nothing excluded):
// RowSums::add for each of the `count` values that count, in order, and
// `invalid` and `too_large` counted for the others as the statistic counts
// them. Only where statistics_kernel_available().
void add_whole_row_avx2(RowSums& sums, const double* values, std::size_t count, std::int64_t& invalid,
                        std::int64_t& too_large);

// add_whole_row_avx2 for two rows of `count` values at once, their groups
// interleaved, each into its own sums; the two share one histogram (the
// same `counts` and `fraction_sums`) and the invalid counts.
void add_two_whole_rows_avx2(RowSums& first_sums, const double* first, RowSums& second_sums, const double* second,
                             std::size_t count, std::int64_t& invalid, std::int64_t& too_large);

}  // namespace wardtone::detail
