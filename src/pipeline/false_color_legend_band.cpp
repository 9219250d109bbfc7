// SPDX-License-Identifier: MIT
// The legend band's geometry and rows, the same whether its coverage (the labels' alpha
// masks) was drawn by cairo (false_color_legend.cpp) or is tick marks alone
// (false_color_legend_plain.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>

#include "pipeline/false_color.hpp"
#include "pipeline/false_color_legend_geometry.hpp"

namespace wardtone {

namespace legend_geometry {

double band_scale(std::int64_t width) { return std::clamp(static_cast<double>(width) / 800.0, 1.0, 4.0); }

std::int64_t scaled(double value, double scale) { return std::lround(value * scale); }

double request_scale(const LegendRequest& request) {
  if (request.placement == LegendPlacement::right) return static_cast<double>(request.width) / 100.0;
  return request.height > 0 ? static_cast<double>(request.height) / 48.0 : band_scale(request.width);
}

void divide_column(LegendLayout& layout, std::int64_t left, std::int64_t right, std::int64_t top,
                   std::int64_t bottom) {
  const auto count = static_cast<std::int64_t>(layout.swatches.size());
  const bool gap = count > 1 && layout.swatches.back().no_data;
  const std::int64_t scale_count = count - (gap ? 1 : 0);
  const std::int64_t slots = count + (gap ? 1 : 0);
  const std::int64_t span = std::max<std::int64_t>(bottom - top, 0);
  for (std::int64_t i = 0; i < count; ++i) {
    auto& swatch = layout.swatches[static_cast<std::size_t>(i)];
    // The highest value at the top; no data at the bottom, after a gap.
    const std::int64_t slot = i < scale_count ? scale_count - 1 - i : slots - 1;
    swatch.x0 = left;
    swatch.x1 = std::max(left, right);
    swatch.y0 = top + span * slot / slots;
    swatch.y1 = top + span * (slot + 1) / slots;
    swatch.labelled = false;
  }
}

LegendLayout frame(const LegendRequest& request, const FalseColorMap& map) {
  if (request.width < 1) throw std::invalid_argument("legend_layout: the width must be at least 1");
  if (map.values.empty()) throw std::invalid_argument("legend_layout: no legend values");
  if (request.placement == LegendPlacement::right && request.height < 1)
    throw std::invalid_argument("legend_layout: a right-hand legend needs the picture's height");
  const double scale = request_scale(request);
  LegendLayout layout;
  layout.width = request.width;
  layout.height = request.height > 0 ? request.height : legend_height(request.width);
  layout.swatch_top = scaled(5.0, scale);
  layout.swatch_bottom = scaled(25.0, scale);
  layout.text_top = scaled(28.0, scale);
  layout.text_bottom = layout.height - scaled(2.0, scale);
  if (request.placement == LegendPlacement::right)  // a column's swatches have rows of their own
    layout.swatch_top = layout.swatch_bottom = layout.text_top = layout.text_bottom = 0;
  for (double value : map.values) layout.swatches.push_back({0, 0, value, map.colour(value), false, false});
  if (request.no_data)
    layout.swatches.push_back({0, 0, std::numeric_limits<double>::quiet_NaN(), no_data_colour, false, true});
  return layout;
}

void divide(LegendLayout& layout, std::int64_t left, std::int64_t right) {
  const auto count = static_cast<std::int64_t>(layout.swatches.size());
  const bool gap = count > 1 && layout.swatches.back().no_data;
  const std::int64_t slots = count + (gap ? 1 : 0);
  const std::int64_t span = std::max<std::int64_t>(right - left, 0);
  for (std::int64_t i = 0; i < count; ++i) {
    auto& swatch = layout.swatches[static_cast<std::size_t>(i)];
    const std::int64_t slot = gap && i == count - 1 ? i + 1 : i;
    swatch.x0 = left + span * slot / slots;
    swatch.x1 = left + span * (slot + 1) / slots;
    swatch.labelled = false;
  }
}

std::int64_t flow(LegendLayout& layout, std::span<const std::int64_t> entry_widths, double scale) {
  const std::int64_t margin = scaled(6.0, scale), gap = scaled(14.0, scale), line = scaled(18.0, scale);
  const std::int64_t swatch = scaled(12.0, scale);
  std::int64_t x = margin, top = margin, lines = 1;
  for (std::size_t i = 0; i < entry_widths.size(); ++i) {
    const std::int64_t width = std::min(entry_widths[i], std::max<std::int64_t>(layout.width - 2 * margin, 1));
    if (x > margin && x + width > layout.width - margin) {
      x = margin;
      top += line;
      ++lines;
    }
    LegendSwatch& entry = layout.swatches[i];
    entry.x0 = std::min(x, layout.width - 1);
    entry.x1 = std::min(x + swatch, layout.width);
    entry.y0 = top + (line - swatch) / 2;
    entry.y1 = entry.y0 + swatch;
    x += width + gap;
  }
  layout.height = top + line + margin;
  return lines;
}

}  // namespace legend_geometry

std::int64_t legend_width(std::int64_t width) {
  return legend_geometry::scaled(100.0, legend_geometry::band_scale(width));
}

std::int64_t legend_height(std::int64_t width) {
  return legend_geometry::scaled(48.0, legend_geometry::band_scale(width));
}

void LegendBand::row(std::int64_t y, std::span<std::uint8_t> rgb) const {
  if (y < 0 || y >= layout_.height || rgb.size() != static_cast<std::size_t>(layout_.width) * 3)
    throw std::invalid_argument("LegendBand::row: row or size outside the band");
  for (std::size_t i = 0; i < rgb.size(); i += 3) std::copy(legend_background.begin(), legend_background.end(), &rgb[i]);
  for (const LegendSwatch& swatch : layout_.swatches) {
    const bool own_rows = swatch.y1 > swatch.y0;
    const std::int64_t top = own_rows ? swatch.y0 : layout_.swatch_top;
    const std::int64_t bottom = own_rows ? swatch.y1 : layout_.swatch_bottom;
    if (y < top || y >= bottom) continue;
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
