// SPDX-License-Identifier: MIT
// row_luminance four pixels at a time with AVX2, chosen at run time: the
// compiler does not vectorise the scalar loop's stride-3 reads, and the
// loop was a twentieth of a run's CPU time (perf). The same products and
// sums in the same order, never contracted (-ffp-contract=off).
#include "core/luminance_row.hpp"
#include "simd/cpu.hpp"
#include "simd/rgb_avx2.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

namespace wardtone::detail {

bool luminance_kernel_available() { return simd::has_avx2(); }

__attribute__((target("avx2"))) void row_luminance_avx2(const float* rgb, const Vec3& weights, double* luminance,
                                                        std::size_t pixels) {
  const __m256d w0 = _mm256_set1_pd(weights[0]), w1 = _mm256_set1_pd(weights[1]), w2 = _mm256_set1_pd(weights[2]);
  for (std::size_t x = 0; x + 4 <= pixels; x += 4) {
    const simd::FourPixels p = simd::load_four_pixels(rgb + 3 * x);
    _mm256_storeu_pd(luminance + x,
                     _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(w0, p.red), _mm256_mul_pd(w1, p.green)),
                                   _mm256_mul_pd(w2, p.blue)));
  }
}

}  // namespace wardtone::detail

#else

namespace wardtone::detail {

bool luminance_kernel_available() { return false; }

void row_luminance_avx2(const float*, const Vec3&, double*, std::size_t) {}

}  // namespace wardtone::detail

#endif
