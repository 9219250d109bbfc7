// SPDX-License-Identifier: MIT
#include "formats/openexr/exr_half.hpp"

#include <Imath/half.h>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#include <immintrin.h>
#endif

namespace wardtone::openexr {
namespace {

float half_bits_to_float(std::uint16_t bits) {
  Imath::half h;
  h.setBits(bits);
  return static_cast<float>(h);
}

#if defined(__x86_64__) || defined(__i386__)
bool has_f16c() {
  // Clang 14's __builtin_cpu_supports knows no "f16c": CPUID leaf 1's
  // ECX bit 29, with "avx" for the operating system's YMM state.
  static const bool available = [] {
    unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
    return __builtin_cpu_supports("avx") && __get_cpuid(1, &eax, &ebx, &ecx, &edx) != 0 && (ecx & (1u << 29)) != 0;
  }();
  return available;
}

__attribute__((target("avx,f16c"))) void halves_to_floats_f16c(const std::uint16_t* in, float* out, std::size_t count) {
  std::size_t i = 0;
  for (; i + 8 <= count; i += 8)
    _mm256_storeu_ps(out + i, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(in + i))));
  for (; i < count; ++i) out[i] = _cvtsh_ss(in[i]);
}
#endif

}  // namespace

void halves_to_floats(const std::uint16_t* in, float* out, std::size_t count) {
#if defined(__x86_64__) || defined(__i386__)
  if (has_f16c()) return halves_to_floats_f16c(in, out, count);
#endif
  for (std::size_t i = 0; i < count; ++i) out[i] = half_bits_to_float(in[i]);
}

}  // namespace wardtone::openexr
