// SPDX-License-Identifier: MIT
// Internal to the AVX2 kernels: four RGB pixels of 32-bit floats split into
// their channels and widened to doubles, as the kernels' double arithmetic
// takes them. Only for functions compiled with target("avx2").
#pragma once

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

namespace wardtone::simd {

struct FourPixels {
  __m256d red, green, blue;
};

// a = r0 g0 b0 r1, b = g1 b1 r2 g2, c = b2 r3 g3 b3, widened to doubles.
__attribute__((target("avx2"))) inline FourPixels load_four_pixels(const float* in) {
  const __m128 a = _mm_loadu_ps(in), b = _mm_loadu_ps(in + 4), c = _mm_loadu_ps(in + 8);
  const __m128 red = _mm_shuffle_ps(a, _mm_blend_ps(b, c, 0b0010), _MM_SHUFFLE(1, 2, 3, 0));
  const __m128 green = _mm_shuffle_ps(_mm_blend_ps(a, b, 0b0001), _mm_blend_ps(b, c, 0b0100), _MM_SHUFFLE(2, 3, 0, 1));
  const __m128 blue = _mm_shuffle_ps(_mm_blend_ps(a, b, 0b0010), c, _MM_SHUFFLE(3, 0, 1, 2));
  return {_mm256_cvtps_pd(red), _mm256_cvtps_pd(green), _mm256_cvtps_pd(blue)};
}

}  // namespace wardtone::simd

#endif
