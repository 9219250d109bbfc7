// SPDX-License-Identifier: MIT
// The mapping of four pixels at a time with AVX2, chosen at run time so that
// the library still runs on any x86-64 (and elsewhere). Written with
// intrinsics because no compiler vectorises the scalar loop: its stride-3
// pixels, its rare-NaN recomputation and its table search defeat them. The
// scalar loop spends about 90 instructions per pixel; this one about 25.
//
// Bit-exact with map_pixel<false>: the same double operations in the same
// order (the library is compiled with -ffp-contract=off), the same clamps
// (max/min with the scalar comparisons' NaN and -0 outcomes),
// the same bucket index and the same count of code starts at or below the
// value. Whatever the vector path cannot do exactly it leaves to map_pixel.
#include "core/display_kernel.hpp"
#include "simd/cpu.hpp"
#include "simd/rgb_avx2.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

#include <bit>
#include <cstring>

namespace wardtone::detail {

bool avx2_kernel_available() { return simd::has_avx2(); }

namespace {

using Channels = simd::FourPixels;
using simd::load_four_pixels;

// row . (r, g, b) as display_channel's first sum: ((row0 r + row1 g) + row2 b).
struct MatrixRow {
  __m256d x, y, z;
  __attribute__((target("avx2"))) __m256d apply(const Channels& p) const {
    return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(x, p.red), _mm256_mul_pd(y, p.green)), _mm256_mul_pd(z, p.blue));
  }
};

__attribute__((target("avx2"))) inline MatrixRow broadcast(const Vec3& row) {
  return {_mm256_set1_pd(row[0]), _mm256_set1_pd(row[1]), _mm256_set1_pd(row[2])};
}

// DisplayQuantiser::Table::clipped_code for four values in 0..1, through
// its single-boundary buckets: one gather per value.
struct SingleBoundaryQuantiser {
  const std::uint64_t* buckets;
  __m128i shift;
  __m256i base;
  __m256i low_mask;

  __attribute__((target("avx2"))) __m256i codes(__m256d linear) const {
    const __m256i bits = _mm256_castpd_si256(linear);
    const __m256i index = _mm256_srl_epi64(bits, shift);
    __m256i bucket = _mm256_sub_epi64(index, base);
    const __m256i below_first_bucket = _mm256_cmpgt_epi64(_mm256_setzero_si256(), bucket);
    bucket = _mm256_andnot_si256(below_first_bucket, bucket);
    const __m256i entry = _mm256_i64gather_epi64(reinterpret_cast<const long long*>(buckets), bucket, 8);
    // Values under bucket 0's edge have other high bits: -1 puts them below
    // its boundary, where every value of theirs lies.
    const __m256i low_bits = _mm256_or_si256(_mm256_and_si256(bits, low_mask), below_first_bucket);
    const __m256i threshold = _mm256_and_si256(entry, _mm256_set1_epi64x((std::int64_t{1} << 48) - 1));
    // The edge's code + 1, less 1 (all ones) where the boundary lies above.
    const __m256i not_reached = _mm256_cmpgt_epi64(threshold, low_bits);
    return _mm256_add_epi64(_mm256_add_epi64(_mm256_srli_epi64(entry, 48), _mm256_set1_epi64x(1)), not_reached);
  }
};

__attribute__((target("avx2"))) inline SingleBoundaryQuantiser single_boundary_quantiser(
    const DisplayQuantiser::Table& table) {
  return {table.single_boundary_buckets, _mm_cvtsi32_si128(table.bucket_shift),
          _mm256_set1_epi64x(static_cast<long long>(table.bucket_base)),
          _mm256_set1_epi64x(static_cast<long long>((std::uint64_t{1} << table.bucket_shift) - 1))};
}

// Codes below 256 in 64-bit lanes to r g b r g b ... bytes.
__attribute__((target("avx2"))) inline void store_codes(__m256i red, __m256i green, __m256i blue, std::uint8_t* out) {
  const __m256i packed =
      _mm256_or_si256(red, _mm256_or_si256(_mm256_slli_epi64(green, 8), _mm256_slli_epi64(blue, 16)));
  const __m128i lanes = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(packed, _mm256_setr_epi32(0, 2, 4, 6, 0, 0, 0, 0)));
  const __m128i bytes = _mm_shuffle_epi8(lanes, _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out), bytes);
  const auto last_four = static_cast<std::uint32_t>(_mm_extract_epi32(bytes, 2));
  std::memcpy(out + 8, &last_four, sizeof last_four);
}

}  // namespace

__attribute__((target("avx2"))) std::int64_t map_pixels_avx2(const MappingSettings& settings, const float* in,
                                                             std::uint8_t* out, std::size_t pixels) {
  const MatrixRow row0 = broadcast(settings.matrix[0]), row1 = broadcast(settings.matrix[1]),
                  row2 = broadcast(settings.matrix[2]);
  const SingleBoundaryQuantiser quantiser = single_boundary_quantiser(settings.quantiser);
  const bool hue = settings.clip == ClipMode::hue;
  const bool desaturate = settings.clip == ClipMode::desaturate;
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d infinity = _mm256_set1_pd(std::bit_cast<double>(std::uint64_t{0x7ff0000000000000}));
  const __m256d minus_infinity = _mm256_set1_pd(std::bit_cast<double>(std::uint64_t{0xfff0000000000000}));
  const MatrixRow luminance = broadcast(settings.weights);

  std::int64_t clipped = 0;
  std::size_t pixel = 0;
  for (; pixel + 4 <= pixels; pixel += 4) {
    const float* source = in + 3 * pixel;
    std::uint8_t* target = out + 3 * pixel;
    const Channels stored = load_four_pixels(source);
    __m256d red = row0.apply(stored), green = row1.apply(stored), blue = row2.apply(stored);

    __m256d unusual = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(red, red, _CMP_UNORD_Q), _mm256_cmp_pd(green, green, _CMP_UNORD_Q)),
                                   _mm256_cmp_pd(blue, blue, _CMP_UNORD_Q));
    if (hue || desaturate) {
      unusual = _mm256_or_pd(unusual, _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(red, infinity, _CMP_EQ_OQ),
                                                                _mm256_cmp_pd(green, infinity, _CMP_EQ_OQ)),
                                                  _mm256_cmp_pd(blue, infinity, _CMP_EQ_OQ)));
    }
    if (desaturate) {
      unusual = _mm256_or_pd(unusual, _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(red, minus_infinity, _CMP_EQ_OQ),
                                                                _mm256_cmp_pd(green, minus_infinity, _CMP_EQ_OQ)),
                                                  _mm256_cmp_pd(blue, minus_infinity, _CMP_EQ_OQ)));
    }
    if (_mm256_movemask_pd(unusual) != 0) {
      for (int k = 0; k < 4; ++k) clipped += map_pixel<false>(settings, nullptr, source + 3 * k, target + 3 * k);
      continue;
    }

    if (desaturate) {
      // desaturate_to_display, operation for operation: the luminance (and,
      // with the lanes outside 0..1, clipped_high's count), then for those lanes the largest
      // t that fits, each min as std::min(t, candidate) takes it.
      const __m256d y = luminance.apply({red, green, blue});
      const __m256d above[3] = {_mm256_cmp_pd(red, one, _CMP_GT_OQ), _mm256_cmp_pd(green, one, _CMP_GT_OQ),
                                _mm256_cmp_pd(blue, one, _CMP_GT_OQ)};
      const __m256d below[3] = {_mm256_cmp_pd(red, zero, _CMP_LT_OQ), _mm256_cmp_pd(green, zero, _CMP_LT_OQ),
                                _mm256_cmp_pd(blue, zero, _CMP_LT_OQ)};
      const __m256d outside = _mm256_or_pd(_mm256_or_pd(_mm256_or_pd(above[0], below[0]), _mm256_or_pd(above[1], below[1])),
                                           _mm256_or_pd(above[2], below[2]));
      clipped += std::popcount(
          static_cast<unsigned>(_mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(y, one, _CMP_GT_OQ), outside))));
      if (_mm256_movemask_pd(outside) != 0) {
        __m256d* channels[3] = {&red, &green, &blue};
        const __m256d headroom = _mm256_sub_pd(one, y);
        __m256d t = one;
        for (int c = 0; c < 3; ++c) {
          const __m256d v = *channels[c];
          t = _mm256_blendv_pd(t, _mm256_min_pd(_mm256_div_pd(headroom, _mm256_sub_pd(v, y)), t), above[c]);
          t = _mm256_blendv_pd(t, _mm256_min_pd(_mm256_div_pd(y, _mm256_sub_pd(y, v)), t), below[c]);
        }
        const __m256d white = _mm256_andnot_pd(_mm256_cmp_pd(y, one, _CMP_LT_OQ), outside);
        const __m256d black = _mm256_andnot_pd(white, _mm256_andnot_pd(_mm256_cmp_pd(y, zero, _CMP_GT_OQ), outside));
        for (__m256d* channel : channels) {
          __m256d v = _mm256_blendv_pd(*channel, _mm256_add_pd(y, _mm256_mul_pd(t, _mm256_sub_pd(*channel, y))), outside);
          v = _mm256_blendv_pd(v, one, white);
          *channel = _mm256_blendv_pd(v, zero, black);
        }
      }
    } else {
      const __m256d over = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(red, one, _CMP_GT_OQ), _mm256_cmp_pd(green, one, _CMP_GT_OQ)),
                                        _mm256_cmp_pd(blue, one, _CMP_GT_OQ));
      clipped += std::popcount(static_cast<unsigned>(_mm256_movemask_pd(over)));
    }

    // max(v, 0) returns its second operand unless v > 0: v > 0 ? v : 0,
    // with -0 going to +0 as in clip_to_display.
    red = _mm256_max_pd(red, zero);
    green = _mm256_max_pd(green, zero);
    blue = _mm256_max_pd(blue, zero);
    if (hue) {
      const __m256d largest = _mm256_max_pd(_mm256_max_pd(red, green), blue);
      const __m256d divide = _mm256_cmp_pd(largest, one, _CMP_GT_OQ);
      if (_mm256_movemask_pd(divide) != 0) {
        red = _mm256_blendv_pd(red, _mm256_div_pd(red, largest), divide);
        green = _mm256_blendv_pd(green, _mm256_div_pd(green, largest), divide);
        blue = _mm256_blendv_pd(blue, _mm256_div_pd(blue, largest), divide);
      }
    } else {
      red = _mm256_min_pd(red, one);
      green = _mm256_min_pd(green, one);
      blue = _mm256_min_pd(blue, one);
    }
    store_codes(quantiser.codes(red), quantiser.codes(green), quantiser.codes(blue), target);
  }
  for (; pixel < pixels; ++pixel) clipped += map_pixel<false>(settings, nullptr, in + 3 * pixel, out + 3 * pixel);
  return clipped;
}

__attribute__((target("avx2"))) void clipped_codes_avx2(const DisplayQuantiser::Table& table, const double* linear,
                                                         std::uint32_t* codes, std::size_t count) {
  const SingleBoundaryQuantiser quantiser = single_boundary_quantiser(table);
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    alignas(32) std::uint64_t lanes[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), quantiser.codes(_mm256_loadu_pd(linear + i)));
    for (int k = 0; k < 4; ++k) codes[i + k] = static_cast<std::uint32_t>(lanes[k]);
  }
  for (; i < count; ++i) codes[i] = table.clipped_code(linear[i]);
}

}  // namespace wardtone::detail

#else

namespace wardtone::detail {

bool avx2_kernel_available() { return false; }

std::int64_t map_pixels_avx2(const MappingSettings& settings, const float* in, std::uint8_t* out, std::size_t pixels) {
  std::int64_t clipped = 0;
  for (std::size_t pixel = 0; pixel < pixels; ++pixel)
    clipped += map_pixel<false>(settings, nullptr, in + 3 * pixel, out + 3 * pixel);
  return clipped;
}

void clipped_codes_avx2(const DisplayQuantiser::Table& table, const double* linear, std::uint32_t* codes,
                        std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) codes[i] = table.clipped_code(linear[i]);
}

}  // namespace wardtone::detail

#endif
