// SPDX-License-Identifier: MIT
// Which instruction sets the running CPU has, asked once. The kernels that
// use them are chosen at run time, so that one build runs on any x86-64
// (and elsewhere, where every answer is no).
#pragma once

namespace wardtone::simd {

inline bool has_avx2() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool available = __builtin_cpu_supports("avx2");
  return available;
#else
  return false;
#endif
}

}  // namespace wardtone::simd
