// SPDX-License-Identifier: MIT
#include "pipeline/gamut_counter.hpp"

#include <cmath>

namespace wardtone {

void GamutCounter::observe(const RenderedRow& row) {
  const std::span<const float> linear = row.display_linear;
  for (std::size_t i = 0; i + 2 < linear.size(); i += 3) {
    // A pixel that is not finite (an invalid stored value) is not a colour.
    const float r = linear[i], g = linear[i + 1], b = linear[i + 2];
    if (!(std::isfinite(r) && std::isfinite(g) && std::isfinite(b))) continue;
    outside_ += r < 0.0f || g < 0.0f || b < 0.0f ? 1 : 0;
  }
  pixels_ += static_cast<std::int64_t>(linear.size() / 3);
}

std::vector<std::pair<std::string, double>> GamutCounter::report_fields() const {
  return {{"out_of_gamut_pixels", static_cast<double>(outside_)},
          {"out_of_gamut_fraction", pixels_ > 0 ? static_cast<double>(outside_) / static_cast<double>(pixels_) : 0.0}};
}

}  // namespace wardtone
