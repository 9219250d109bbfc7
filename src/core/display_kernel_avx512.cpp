// SPDX-License-Identifier: MIT
// The mapping of eight pixels at a time with AVX-512, chosen at run time
// where the CPU has it. The AVX2 kernel's operations, the same double
// arithmetic in the same order, on vectors twice as wide: on a CPU with
// full-width AVX-512 units the mapping is a sixth of a run's CPU time, and
// the AVX2 kernel is bound by its instruction count, not by memory.
//
// Only the channel and hue clips take this path; desaturation's divisions
// and blends stay in the AVX2 kernel. Eight pixels holding a NaN result
// (and, under hue, an infinite one) and the row's last pixels go through
// the AVX2 kernel, which hands them on to the scalar mapping in turn. The
// library is compiled with -ffp-contract=off: AVX-512 CPUs have FMA, and a
// fused multiply-add would change the last bits of a channel, and with
// them a code.
#include "core/display_kernel.hpp"

#if defined(__x86_64__) || defined(__i386__)
// GCC 12's own AVX-512 intrinsics trip its -Wmaybe-uninitialized where they
// are inlined (their _mm512_undefined_* operands; GCC bug 105593).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include <bit>
#include <cstring>

namespace wardtone::detail {

bool avx512_kernel_available() {
  static const bool available = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2");
  return available;
}

namespace {

#define WARDTONE_AVX512 __attribute__((target("avx512f,avx2")))

struct Channels {
  __m512d red, green, blue;
};

// One channel of eight pixels, from the 24 floats in `first` and `rest`.
WARDTONE_AVX512 inline __m512d channel(__m512 first, __m512 rest, __m512i index) {
  return _mm512_cvtps_pd(_mm512_castps512_ps256(_mm512_permutex2var_ps(first, index, rest)));
}

// 24 floats r0 g0 b0 ... b7, split into channels by two-source permutes and
// widened to doubles.
WARDTONE_AVX512 inline Channels load_eight_pixels(const float* in) {
  const __m512 first = _mm512_loadu_ps(in);
  const __m512 rest = _mm512_castps256_ps512(_mm256_loadu_ps(in + 16));
  return {channel(first, rest, _mm512_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21, 0, 0, 0, 0, 0, 0, 0, 0)),
          channel(first, rest, _mm512_setr_epi32(1, 4, 7, 10, 13, 16, 19, 22, 0, 0, 0, 0, 0, 0, 0, 0)),
          channel(first, rest, _mm512_setr_epi32(2, 5, 8, 11, 14, 17, 20, 23, 0, 0, 0, 0, 0, 0, 0, 0))};
}

// display_channel's first sum: ((row0 r + row1 g) + row2 b).
struct MatrixRow {
  __m512d x, y, z;
  WARDTONE_AVX512 __m512d apply(const Channels& p) const {
    return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(x, p.red), _mm512_mul_pd(y, p.green)), _mm512_mul_pd(z, p.blue));
  }
};

WARDTONE_AVX512 inline MatrixRow broadcast(const Vec3& row) {
  return {_mm512_set1_pd(row[0]), _mm512_set1_pd(row[1]), _mm512_set1_pd(row[2])};
}

// The AVX2 kernel's single-boundary lookup, eight values at once.
struct SingleBoundaryQuantiser {
  const std::uint64_t* buckets;
  __m128i shift;
  __m512i base;
  __m512i low_mask;

  WARDTONE_AVX512 __m512i codes(__m512d linear) const {
    const __m512i bits = _mm512_castpd_si512(linear);
    const __m512i bucket = _mm512_sub_epi64(_mm512_srl_epi64(bits, shift), base);
    const __mmask8 below_first_bucket = _mm512_cmpgt_epi64_mask(_mm512_setzero_si512(), bucket);
    const __m512i entry = _mm512_i64gather_epi64(_mm512_maskz_mov_epi64(static_cast<__mmask8>(~below_first_bucket), bucket),
                                                 buckets, 8);
    // Values under bucket 0's edge: -1, below its boundary, as in AVX2.
    const __m512i low_bits =
        _mm512_mask_mov_epi64(_mm512_and_si512(bits, low_mask), below_first_bucket, _mm512_set1_epi64(-1));
    const __m512i threshold = _mm512_and_si512(entry, _mm512_set1_epi64((std::int64_t{1} << 48) - 1));
    const __mmask8 not_reached = _mm512_cmpgt_epi64_mask(threshold, low_bits);
    const __m512i code_after = _mm512_add_epi64(_mm512_srli_epi64(entry, 48), _mm512_set1_epi64(1));
    return _mm512_mask_sub_epi64(code_after, not_reached, code_after, _mm512_set1_epi64(1));
  }
};

WARDTONE_AVX512 inline SingleBoundaryQuantiser single_boundary_quantiser(const DisplayQuantiser::Table& table) {
  return {table.single_boundary_buckets, _mm_cvtsi32_si128(table.bucket_shift),
          _mm512_set1_epi64(static_cast<long long>(table.bucket_base)),
          _mm512_set1_epi64(static_cast<long long>((std::uint64_t{1} << table.bucket_shift) - 1))};
}

// Codes below 256 in 64-bit lanes to 24 bytes r g b r g b ...
WARDTONE_AVX512 inline void store_codes(__m512i red, __m512i green, __m512i blue, std::uint8_t* out) {
  const __m512i packed =
      _mm512_or_si512(red, _mm512_or_si512(_mm512_slli_epi64(green, 8), _mm512_slli_epi64(blue, 16)));
  const __m256i pixels = _mm512_cvtepi64_epi32(packed);  // 3 bytes of each 32-bit lane
  const __m256i bytes = _mm256_shuffle_epi8(
      pixels, _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12,
                               13, 14, -1, -1, -1, -1));
  const __m128i low = _mm256_castsi256_si128(bytes), high = _mm256_extracti128_si256(bytes, 1);
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out), low);
  const auto low_last = static_cast<std::uint32_t>(_mm_extract_epi32(low, 2));
  std::memcpy(out + 8, &low_last, sizeof low_last);
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 12), high);
  const auto high_last = static_cast<std::uint32_t>(_mm_extract_epi32(high, 2));
  std::memcpy(out + 20, &high_last, sizeof high_last);
}

}  // namespace

WARDTONE_AVX512 std::int64_t map_pixels_avx512(const MappingSettings& settings, const float* in, std::uint8_t* out,
                                               std::size_t pixels) {
  if (settings.clip == ClipMode::desaturate) return map_pixels_avx2(settings, in, out, pixels);
  const MatrixRow row0 = broadcast(settings.matrix[0]), row1 = broadcast(settings.matrix[1]),
                  row2 = broadcast(settings.matrix[2]);
  const SingleBoundaryQuantiser quantiser = single_boundary_quantiser(settings.quantiser);
  const bool hue = settings.clip == ClipMode::hue;
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __m512d infinity = _mm512_set1_pd(std::bit_cast<double>(std::uint64_t{0x7ff0000000000000}));

  std::int64_t clipped = 0;
  std::size_t pixel = 0;
  for (; pixel + 8 <= pixels; pixel += 8) {
    const float* source = in + 3 * pixel;
    std::uint8_t* target = out + 3 * pixel;
    const Channels stored = load_eight_pixels(source);
    __m512d red = row0.apply(stored), green = row1.apply(stored), blue = row2.apply(stored);

    __mmask8 unusual = static_cast<__mmask8>(_mm512_cmp_pd_mask(red, red, _CMP_UNORD_Q) |
                                             _mm512_cmp_pd_mask(green, green, _CMP_UNORD_Q) |
                                             _mm512_cmp_pd_mask(blue, blue, _CMP_UNORD_Q));
    if (hue)
      unusual = static_cast<__mmask8>(unusual | _mm512_cmp_pd_mask(red, infinity, _CMP_EQ_OQ) |
                                      _mm512_cmp_pd_mask(green, infinity, _CMP_EQ_OQ) |
                                      _mm512_cmp_pd_mask(blue, infinity, _CMP_EQ_OQ));
    if (unusual != 0) {
      clipped += map_pixels_avx2(settings, source, target, 8);
      continue;
    }
    const auto over = static_cast<unsigned>(_mm512_cmp_pd_mask(red, one, _CMP_GT_OQ) |
                                            _mm512_cmp_pd_mask(green, one, _CMP_GT_OQ) |
                                            _mm512_cmp_pd_mask(blue, one, _CMP_GT_OQ));
    clipped += std::popcount(over);

    // max(v, 0) as in AVX2: v > 0 ? v : +0.
    red = _mm512_max_pd(red, zero);
    green = _mm512_max_pd(green, zero);
    blue = _mm512_max_pd(blue, zero);
    if (hue) {
      const __m512d largest = _mm512_max_pd(_mm512_max_pd(red, green), blue);
      const __mmask8 divide = _mm512_cmp_pd_mask(largest, one, _CMP_GT_OQ);
      if (divide != 0) {
        red = _mm512_mask_div_pd(red, divide, red, largest);
        green = _mm512_mask_div_pd(green, divide, green, largest);
        blue = _mm512_mask_div_pd(blue, divide, blue, largest);
      }
    } else {
      red = _mm512_min_pd(red, one);
      green = _mm512_min_pd(green, one);
      blue = _mm512_min_pd(blue, one);
    }
    store_codes(quantiser.codes(red), quantiser.codes(green), quantiser.codes(blue), target);
  }
  return clipped + map_pixels_avx2(settings, in + 3 * pixel, out + 3 * pixel, pixels - pixel);
}

}  // namespace wardtone::detail

#else

namespace wardtone::detail {

bool avx512_kernel_available() { return false; }

std::int64_t map_pixels_avx512(const MappingSettings& settings, const float* in, std::uint8_t* out,
                               std::size_t pixels) {
  return map_pixels_avx2(settings, in, out, pixels);
}

}  // namespace wardtone::detail

#endif
