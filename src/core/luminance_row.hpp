// SPDX-License-Identifier: MIT
// Internal: the luminance of each pixel of a row of stored RGB values, as
// every pass computes it.
#pragma once

#include <cstddef>
#include <span>

#include "wardtone/core/color.hpp"

namespace wardtone::detail {

// luminance[x] = (w0 r + w1 g) + w2 b in double, pixel by pixel: file values
// up to 1.7e38 times 179 leave float range. The same bits on every CPU:
// the library is compiled without contracted multiply-adds.
void row_luminance(std::span<const float> rgb, const Vec3& weights, std::span<double> luminance);

// The AVX2 path of row_luminance, for tests: `pixels` pixels.
bool luminance_kernel_available();
void row_luminance_avx2(const float* rgb, const Vec3& weights, double* luminance, std::size_t pixels);

}  // namespace wardtone::detail
