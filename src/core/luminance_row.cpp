// SPDX-License-Identifier: MIT
#include "core/luminance_row.hpp"

namespace wardtone::detail {

void row_luminance(std::span<const float> rgb, const Vec3& weights, std::span<double> luminance) {
  const std::size_t pixels = luminance.size();
  std::size_t x = 0;
  if (luminance_kernel_available()) {
    x = pixels / 4 * 4;
    row_luminance_avx2(rgb.data(), weights, luminance.data(), x);
  }
  for (; x < pixels; ++x) {
    luminance[x] = weights[0] * static_cast<double>(rgb[3 * x]) + weights[1] * static_cast<double>(rgb[3 * x + 1]) +
                   weights[2] * static_cast<double>(rgb[3 * x + 2]);
  }
}

}  // namespace wardtone::detail
