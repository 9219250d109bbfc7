// SPDX-License-Identifier: MIT
// RGBE to float, eight pixels at a time with AVX2, chosen at run time by
// decode_rgbe. By hand because compilers leave the scalar loop scalar: its
// four-byte pixels become three floats each. Exact like decode_pixel:
// every (m + 0.5) * 2^(e - 136) is a float, whatever computes it.
#include "formats/radiance/radiance_detail.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

namespace wardtone::radiance::detail {
namespace {

// (m + 0.5) * scale for the mantissa bytes that `bytes` picks.
__attribute__((target("avx2"))) inline __m256 decode_floats(__m256i packed, __m256i bytes, __m256 scale) {
  const __m256 mantissa = _mm256_cvtepi32_ps(_mm256_shuffle_epi8(packed, bytes));
  return _mm256_mul_ps(_mm256_add_ps(mantissa, _mm256_set1_ps(0.5f)), scale);
}

}  // namespace

__attribute__((target("avx2"))) void decode_rgbe_avx2(const Rgbe* pixels, float* rgb, std::size_t count) {
  // Per 128-bit lane of four pixels r g b e: the mantissa bytes of output
  // floats 0-3, 4-7 and 8-11 (r0 g0 b0 r1 | g1 b1 r2 g2 | b2 r3 g3 b3), one
  // byte per 32-bit lane, and their pixels' scales.
  const __m256i first = _mm256_setr_epi8(0, -1, -1, -1, 1, -1, -1, -1, 2, -1, -1, -1, 4, -1, -1, -1,  //
                                         0, -1, -1, -1, 1, -1, -1, -1, 2, -1, -1, -1, 4, -1, -1, -1);
  const __m256i second = _mm256_setr_epi8(5, -1, -1, -1, 6, -1, -1, -1, 8, -1, -1, -1, 9, -1, -1, -1,  //
                                          5, -1, -1, -1, 6, -1, -1, -1, 8, -1, -1, -1, 9, -1, -1, -1);
  const __m256i third = _mm256_setr_epi8(10, -1, -1, -1, 12, -1, -1, -1, 13, -1, -1, -1, 14, -1, -1, -1,  //
                                         10, -1, -1, -1, 12, -1, -1, -1, 13, -1, -1, -1, 14, -1, -1, -1);
  const __m256i ten = _mm256_set1_epi32(10);

  std::size_t i = 0;
  for (; i + 8 <= count; i += 8) {
    const __m256i packed = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(pixels + i));
    const __m256i exponent = _mm256_srli_epi32(packed, 24);
    // 2^(e - 136) is a normal float from e = 10 on: its bits are (e - 9) << 23.
    // Below that (denormal scales, and 0 for e = 0) the table decides.
    __m256 scale = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_sub_epi32(exponent, _mm256_set1_epi32(9)), 23));
    if (_mm256_movemask_epi8(_mm256_cmpgt_epi32(ten, exponent)) != 0)
      scale = _mm256_i32gather_ps(exponent_scale.data(), exponent, 4);
    const __m256 a = decode_floats(packed, first, _mm256_shuffle_ps(scale, scale, _MM_SHUFFLE(1, 0, 0, 0)));
    const __m256 b = decode_floats(packed, second, _mm256_shuffle_ps(scale, scale, _MM_SHUFFLE(2, 2, 1, 1)));
    const __m256 c = decode_floats(packed, third, _mm256_shuffle_ps(scale, scale, _MM_SHUFFLE(3, 3, 3, 2)));
    // Lanes hold pixels 0-3 and 4-7: a b c of the first, then of the second.
    float* out = rgb + 3 * i;
    _mm256_storeu_ps(out, _mm256_permute2f128_ps(a, b, 0x20));
    _mm256_storeu_ps(out + 8, _mm256_permute2f128_ps(c, a, 0x30));
    _mm256_storeu_ps(out + 16, _mm256_permute2f128_ps(b, c, 0x31));
  }
  for (; i < count; ++i) decode_pixel(pixels[i], rgb + 3 * i);
}

}  // namespace wardtone::radiance::detail

#else

namespace wardtone::radiance::detail {

void decode_rgbe_avx2(const Rgbe* pixels, float* rgb, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) decode_pixel(pixels[i], rgb + 3 * i);
}

}  // namespace wardtone::radiance::detail

#endif
