// SPDX-License-Identifier: MIT
#include "pipeline/gamut_counter.hpp"

#include <cmath>

namespace wardtone {

void GamutCounter::observe(const RenderedRow& row) {
  const std::span<const float> stored = row.stored;
  for (std::size_t i = 0; i + 2 < stored.size(); i += 3) {
    const double r = stored[i], g = stored[i + 1], b = stored[i + 2];
    Vec3 d{display_channel(matrix_[0], r, g, b), display_channel(matrix_[1], r, g, b),
           display_channel(matrix_[2], r, g, b)};
    if (rods_) {
      const double rods = rods_->display_value(r, g, b);
      for (double& v : d) v += rods;
    }
    // A pixel that is not finite (an invalid stored value) is not a colour.
    if (!(std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]))) continue;
    outside_ += d[0] < 0.0 || d[1] < 0.0 || d[2] < 0.0 ? 1 : 0;
  }
  pixels_ += static_cast<std::int64_t>(stored.size() / 3);
}

std::vector<std::pair<std::string, double>> GamutCounter::report_fields() const {
  return {{"out_of_gamut_pixels", static_cast<double>(outside_)},
          {"out_of_gamut_fraction", pixels_ > 0 ? static_cast<double>(outside_) / static_cast<double>(pixels_) : 0.0}};
}

}  // namespace wardtone
