// SPDX-License-Identifier: MIT
// The statistic's first pass over a whole row, four pixels at a time with
// AVX2, chosen at run time. Written with intrinsics because no compiler
// vectorises RowSums::add: its sum and its log product must be formed in
// the row's order (vectorised sums would change the last bits of the mean,
// and so of n and of every output), its batches of logarithms end wherever
// the 64th positive pixel falls, and its histogram is a scatter.
//
// What this does in vectors is what the order cannot change: the tests,
// the minimum and maximum, the counts, the exponents and the histogram
// keys. The sum and the mantissa product stay sequential, lane after lane,
// in registers (a pixel of 0 multiplies the product by 1, exactly), and
// the group in which a batch of logarithms ends takes add_log's steps lane
// by lane. Four pixels take the vector path when every one counts, is at
// most FLT_MAX and has no sign bit (no -0.0, whose place in the minimum
// depends on the order); any other group and the row's last pixels go
// through RowSums::add. Nothing is contracted into a fused multiply-add
// (the library is compiled with -ffp-contract=off).
//
// Those two sequential chains bound the loop (a dependent addition and a
// multiplication a pixel), so two rows, each with chains of its own, are
// taken together where the caller has them: a row's sums are still formed
// in its own order, bit for bit as alone.
#include "core/row_statistics.hpp"
#include "simd/cpu.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

#include <stdexcept>

namespace wardtone::detail {

bool statistics_kernel_available() { return simd::has_avx2(); }

namespace {

// RowSums as the vector loop keeps it: the order-free parts in lanes.
struct LaneSums {
  double sum = 0.0, product = 1.0;
  int pending = 0;
  __m256d low, high;  // minimum and maximum, lane by lane
  __m256i exponents;
  std::int64_t pixels = 0, positive = 0;

  __attribute__((target("avx2"))) void load(const RowSums& sums) {
    sum = sums.sum;
    product = sums.product;
    pending = sums.pending;
    low = _mm256_set1_pd(sums.min);
    high = _mm256_set1_pd(sums.max);
    exponents = _mm256_setzero_si256();
    pixels = positive = 0;
  }
  __attribute__((target("avx2"))) void store(RowSums& sums) const {
    sums.sum = sum;
    sums.product = product;
    sums.pending = pending;
    alignas(32) double lanes[4];
    _mm256_store_pd(lanes, low);
    for (double lane : lanes) sums.min = std::min(sums.min, lane);
    _mm256_store_pd(lanes, high);
    for (double lane : lanes) sums.max = std::max(sums.max, lane);
    alignas(32) std::int64_t exponent_lanes[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(exponent_lanes), exponents);
    for (std::int64_t lane : exponent_lanes) sums.exponent_sum += lane;
    sums.pixels += pixels;
    sums.positive += positive;
  }
};

// RowSums::add for the values that count of [begin, end), from the lanes'
// state and back to it.
__attribute__((target("avx2"))) void one_by_one(LaneSums& lanes, RowSums& sums, const double* values,
                                                std::size_t begin, std::size_t end, std::int64_t& invalid,
                                                std::int64_t& too_large) {
  lanes.store(sums);
  for (std::size_t i = begin; i < end; ++i)
    if (counts_in_statistic(values[i], invalid, too_large)) sums.add(values[i]);
  lanes.load(sums);
}

// What every group of four reads: the constants and the shared tables.
struct GroupConstants {
  __m256d zero, float_max, floor, one;
  __m256i mantissa, half, bias;
  std::uint64_t* counts;
  std::uint64_t* fraction_sums;

  __attribute__((target("avx2"))) explicit GroupConstants(const RowSums& sums)
      : zero(_mm256_setzero_pd()),
        float_max(_mm256_set1_pd(static_cast<double>(FLT_MAX))),
        floor(_mm256_set1_pd(logmean_floor)),
        one(_mm256_set1_pd(1.0)),
        mantissa(_mm256_set1_epi64x(static_cast<long long>(RowSums::mantissa_bits))),
        half(_mm256_set1_epi64x(static_cast<long long>(RowSums::half_exponent))),
        bias(_mm256_set1_epi64x(1022)),
        counts(sums.counts),
        fraction_sums(sums.fraction_sums) {}
};

// RowSums::add for values[i .. i + 4), from the lanes' state. Inlined, so
// that the two-row loop holds both rows' groups in one body and their
// chains of additions and products overlap.
__attribute__((target("avx2"), always_inline)) inline void add_group(const GroupConstants& k, LaneSums& lanes,
                                                                     RowSums& sums, const double* values,
                                                                     std::size_t i, std::int64_t& invalid,
                                                                     std::int64_t& too_large) {
  const __m256d v = _mm256_loadu_pd(values + i);
  const __m256d fits = _mm256_and_pd(_mm256_cmp_pd(v, k.zero, _CMP_GE_OQ), _mm256_cmp_pd(v, k.float_max, _CMP_LE_OQ));
  const __m256d is_positive = _mm256_cmp_pd(v, k.zero, _CMP_GT_OQ);
  if (_mm256_movemask_pd(fits) != 0xF || _mm256_movemask_pd(v) != 0) [[unlikely]] {
    one_by_one(lanes, sums, values, i, i + 4, invalid, too_large);
    return;
  }
  const auto positive_lanes = static_cast<unsigned>(_mm256_movemask_pd(is_positive));
  const int positives = std::popcount(positive_lanes);
  lanes.pixels += 4;
  lanes.positive += positives;
  lanes.low = _mm256_min_pd(v, lanes.low);
  lanes.high = _mm256_max_pd(v, lanes.high);

  // The logarithm's mantissas and exponents, of the floored positive values.
  const __m256i bits = _mm256_castpd_si256(_mm256_max_pd(v, k.floor));
  const __m256i exponent = _mm256_sub_epi64(_mm256_srli_epi64(bits, 52), k.bias);
  lanes.exponents = _mm256_add_epi64(lanes.exponents, _mm256_and_si256(exponent, _mm256_castpd_si256(is_positive)));
  const __m256d mantissas = _mm256_blendv_pd(
      k.one, _mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(bits, k.mantissa), k.half)), is_positive);

  // In order, lane after lane.
  const __m128d first = _mm256_castpd256_pd128(v), second = _mm256_extractf128_pd(v, 1);
  lanes.sum += _mm_cvtsd_f64(first);
  lanes.sum += _mm_cvtsd_f64(_mm_unpackhi_pd(first, first));
  lanes.sum += _mm_cvtsd_f64(second);
  lanes.sum += _mm_cvtsd_f64(_mm_unpackhi_pd(second, second));
  alignas(32) double m[4];
  _mm256_store_pd(m, mantissas);
  if (lanes.pending + positives < RowSums::log_batch) [[likely]] {
    // A lane of 0 multiplies by 1, exactly.
    lanes.product *= m[0];
    lanes.product *= m[1];
    lanes.product *= m[2];
    lanes.product *= m[3];
    lanes.pending += positives;
  } else {
    // The batch ends in this group: RowSums::add_log's own steps, lane by lane.
    for (unsigned lane = 0; lane < 4; ++lane) {
      if ((positive_lanes >> lane & 1) == 0) continue;
      lanes.product *= m[lane];
      if (++lanes.pending == RowSums::log_batch) {
        sums.log_sum += std::log(lanes.product);
        lanes.product = 1.0;
        lanes.pending = 0;
      }
    }
  }

  // The histogram: a pixel of 0 has key 0, as float_key gives it.
  alignas(16) std::uint32_t keys[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(keys), _mm_castps_si128(_mm256_cvtpd_ps(v)));
  for (std::uint32_t key : keys) {
    ++k.counts[key >> 16];
    k.fraction_sums[key >> 16] += key & 0xFFFF;
  }
}

}  // namespace

__attribute__((target("avx2"))) void add_whole_row_avx2(RowSums& sums, const double* values, std::size_t count,
                                                        std::int64_t& invalid, std::int64_t& too_large) {
  const GroupConstants constants(sums);
  LaneSums lanes;
  lanes.load(sums);
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) add_group(constants, lanes, sums, values, i, invalid, too_large);
  one_by_one(lanes, sums, values, i, count, invalid, too_large);
  lanes.store(sums);
}

__attribute__((target("avx2"))) void add_two_whole_rows_avx2(RowSums& first_sums, const double* first,
                                                             RowSums& second_sums, const double* second,
                                                             std::size_t count, std::int64_t& invalid,
                                                             std::int64_t& too_large) {
  if (first_sums.counts != second_sums.counts || first_sums.fraction_sums != second_sums.fraction_sums)
    throw std::invalid_argument("add_two_whole_rows_avx2: the rows must share one histogram");
  const GroupConstants constants(first_sums);
  LaneSums first_lanes, second_lanes;
  first_lanes.load(first_sums);
  second_lanes.load(second_sums);
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    add_group(constants, first_lanes, first_sums, first, i, invalid, too_large);
    add_group(constants, second_lanes, second_sums, second, i, invalid, too_large);
  }
  one_by_one(first_lanes, first_sums, first, i, count, invalid, too_large);
  one_by_one(second_lanes, second_sums, second, i, count, invalid, too_large);
  first_lanes.store(first_sums);
  second_lanes.store(second_sums);
}

}  // namespace wardtone::detail

#else

namespace wardtone::detail {

bool statistics_kernel_available() { return false; }

void add_whole_row_avx2(RowSums&, const double*, std::size_t, std::int64_t&, std::int64_t&) {}

void add_two_whole_rows_avx2(RowSums&, const double*, RowSums&, const double*, std::size_t, std::int64_t&,
                             std::int64_t&) {}

}  // namespace wardtone::detail

#endif
