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
// in registers (a pixel of 0 multiplies the product by 1, exactly). Four
// pixels take the vector path when every one counts, is at most FLT_MAX
// and has no sign bit (no -0.0, whose place in the minimum depends on the
// order); any other group, the group in which a batch of logarithms ends
// and the row's last pixels go through RowSums::add. Nothing here can be
// contracted into a fused multiply-add: the target has no FMA.
#include "core/row_statistics.hpp"
#include "simd/cpu.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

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

}  // namespace

__attribute__((target("avx2"))) void add_whole_row_avx2(RowSums& sums, const double* values, std::size_t count,
                                                        std::int64_t& invalid, std::int64_t& too_large) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d float_max = _mm256_set1_pd(static_cast<double>(FLT_MAX));
  const __m256d floor = _mm256_set1_pd(logmean_floor);
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256i mantissa = _mm256_set1_epi64x(static_cast<long long>(RowSums::mantissa_bits));
  const __m256i half = _mm256_set1_epi64x(static_cast<long long>(RowSums::half_exponent));
  const __m256i bias = _mm256_set1_epi64x(1022);
  std::uint64_t* const counts = sums.counts;
  std::uint64_t* const fraction_sums = sums.fraction_sums;
  LaneSums lanes;
  lanes.load(sums);

  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    const __m256d v = _mm256_loadu_pd(values + i);
    const __m256d fits = _mm256_and_pd(_mm256_cmp_pd(v, zero, _CMP_GE_OQ), _mm256_cmp_pd(v, float_max, _CMP_LE_OQ));
    const __m256d is_positive = _mm256_cmp_pd(v, zero, _CMP_GT_OQ);
    const int positives = std::popcount(static_cast<unsigned>(_mm256_movemask_pd(is_positive)));
    if (_mm256_movemask_pd(fits) != 0xF || _mm256_movemask_pd(v) != 0 ||
        lanes.pending + positives >= RowSums::log_batch) {
      one_by_one(lanes, sums, values, i, i + 4, invalid, too_large);
      continue;
    }
    lanes.pixels += 4;
    lanes.positive += positives;
    lanes.low = _mm256_min_pd(v, lanes.low);
    lanes.high = _mm256_max_pd(v, lanes.high);

    // The logarithm's mantissas and exponents, of the floored positive values.
    const __m256i bits = _mm256_castpd_si256(_mm256_max_pd(v, floor));
    const __m256i exponent = _mm256_sub_epi64(_mm256_srli_epi64(bits, 52), bias);
    lanes.exponents = _mm256_add_epi64(lanes.exponents, _mm256_and_si256(exponent, _mm256_castpd_si256(is_positive)));
    const __m256d mantissas = _mm256_blendv_pd(
        one, _mm256_castsi256_pd(_mm256_or_si256(_mm256_and_si256(bits, mantissa), half)), is_positive);

    // In order, lane after lane.
    const __m128d first = _mm256_castpd256_pd128(v), second = _mm256_extractf128_pd(v, 1);
    lanes.sum += _mm_cvtsd_f64(first);
    lanes.sum += _mm_cvtsd_f64(_mm_unpackhi_pd(first, first));
    lanes.sum += _mm_cvtsd_f64(second);
    lanes.sum += _mm_cvtsd_f64(_mm_unpackhi_pd(second, second));
    const __m128d m_first = _mm256_castpd256_pd128(mantissas), m_second = _mm256_extractf128_pd(mantissas, 1);
    lanes.product *= _mm_cvtsd_f64(m_first);
    lanes.product *= _mm_cvtsd_f64(_mm_unpackhi_pd(m_first, m_first));
    lanes.product *= _mm_cvtsd_f64(m_second);
    lanes.product *= _mm_cvtsd_f64(_mm_unpackhi_pd(m_second, m_second));
    lanes.pending += positives;

    // The histogram: a pixel of 0 has key 0, as float_key gives it.
    alignas(16) std::uint32_t keys[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(keys), _mm_castps_si128(_mm256_cvtpd_ps(v)));
    for (std::uint32_t key : keys) {
      ++counts[key >> 16];
      fraction_sums[key >> 16] += key & 0xFFFF;
    }
  }
  one_by_one(lanes, sums, values, i, count, invalid, too_large);
  lanes.store(sums);
}

}  // namespace wardtone::detail

#else

namespace wardtone::detail {

bool statistics_kernel_available() { return false; }

void add_whole_row_avx2(RowSums&, const double*, std::size_t, std::int64_t&, std::int64_t&) {}

}  // namespace wardtone::detail

#endif
