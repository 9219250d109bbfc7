// SPDX-License-Identifier: MIT
// The legend band's rows, the same whether its coverage (the labels' alpha
// masks) was drawn by cairo (false_color_legend.cpp) or is tick marks alone
// (false_color_legend_plain.cpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>

#include "pipeline/false_color.hpp"

namespace wardtone {

void LegendBand::row(std::int64_t y, std::span<std::uint8_t> rgb) const {
  if (y < 0 || y >= layout_.height || rgb.size() != static_cast<std::size_t>(layout_.width) * 3)
    throw std::invalid_argument("LegendBand::row: row or size outside the band");
  for (std::size_t i = 0; i < rgb.size(); i += 3) std::copy(legend_background.begin(), legend_background.end(), &rgb[i]);
  if (y >= layout_.swatch_top && y < layout_.swatch_bottom) {
    for (const LegendSwatch& swatch : layout_.swatches)
      for (std::int64_t x = swatch.x0; x < swatch.x1; ++x)
        std::copy(swatch.colour.begin(), swatch.colour.end(), &rgb[static_cast<std::size_t>(x) * 3]);
  }
  for (const Coverage& coverage : coverage_) {
    if (y < coverage.top || y >= coverage.top + coverage.height) continue;
    const std::uint8_t* alpha =
        coverage.alpha.data() + static_cast<std::size_t>(y - coverage.top) * static_cast<std::size_t>(coverage.width);
    for (std::int64_t x = 0; x < coverage.width; ++x) {
      const int a = alpha[x];
      if (a == 0) continue;
      std::uint8_t* pixel = &rgb[static_cast<std::size_t>(coverage.left + x) * 3];
      // Blended in code values, as cairo itself blends.
      for (std::size_t c = 0; c < 3; ++c)
        pixel[c] = static_cast<std::uint8_t>((legend_text_colour[c] * a + pixel[c] * (255 - a) + 127) / 255);
    }
  }
}

}  // namespace wardtone
