// SPDX-License-Identifier: MIT
#include "wardtone/core/acuity.hpp"

#include <algorithm>
#include <cmath>

namespace wardtone {

double visual_acuity(double la) {
  // The fit falls to 0 near 6e-10 cd/m² and below it turns negative; the
  // eye sees nothing under about 1e-6 anyway (the absolute threshold), so
  // darker adaptation keeps that luminance's acuity, 0.76 cycles per degree.
  const double log_la = std::log10(la > minimum_acuity_luminance ? la : minimum_acuity_luminance);  // NaN too
  return 17.25 * std::atan(1.4 * log_la + 0.35) + 25.72;
}

double acuity_blur_level(double la, double pixels_per_degree) {
  const double half_cycle_pixels = pixels_per_degree / (2.0 * visual_acuity(la));
  return half_cycle_pixels > 1.0 ? std::log2(half_cycle_pixels) : 0.0;
}

double pixels_per_degree(const View& view, std::int64_t width, std::int64_t height) {
  return std::sqrt(static_cast<double>(width) / view.horizontal_degrees * static_cast<double>(height) /
                   view.vertical_degrees);
}

}  // namespace wardtone
