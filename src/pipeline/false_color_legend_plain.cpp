// SPDX-License-Identifier: MIT
// The false-colour legend without a drawing library (WARDTONE_WITH_CAIRO
// off): the same functions as false_color_legend.cpp, but no text. The band
// holds the colour swatches and, under each swatch, a tick mark in the text
// colour where the labels would be, so that the entries still read as
// separate values; the values themselves are the report's to give.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "pipeline/false_color.hpp"
#include "pipeline/false_color_legend_geometry.hpp"

namespace wardtone {
namespace {

using legend_geometry::divide;
using legend_geometry::scaled;

}  // namespace

// The geometry of the cairo build's layout when no text fits: swatches inside
// the margins while they leave a pixel per swatch, no labels, no unit.
LegendLayout legend_layout(const LegendRequest& request, const FalseColorMap& map) {
  LegendLayout layout = legend_geometry::frame(request, map);
  const auto count = static_cast<std::int64_t>(layout.swatches.size());
  const std::int64_t margin = scaled(6.0, legend_geometry::request_scale(request));
  if (request.placement == LegendPlacement::right) {
    legend_geometry::divide_column(layout, margin, layout.width - margin, margin, layout.height - margin);
    return layout;
  }
  if (layout.width - 2 * margin >= count)
    divide(layout, margin, layout.width - margin);
  else
    divide(layout, 0, layout.width);
  return layout;
}

LegendLayout category_legend_layout(std::int64_t width, std::span<const LegendCategory> entries) {
  if (width < 1) throw std::invalid_argument("category_legend_layout: the width must be at least 1");
  if (entries.empty()) throw std::invalid_argument("category_legend_layout: no entries");
  const double scale = legend_geometry::band_scale(width);
  LegendLayout layout;
  layout.width = width;
  for (const LegendCategory& entry : entries)
    layout.swatches.push_back({0, 0, 0.0, entry.colour, false, false, 0, 0});
  const std::vector<std::int64_t> widths(entries.size(), scaled(12.0, scale));
  legend_geometry::flow(layout, widths, scale);
  return layout;
}

// The tick marks take the place of the label bitmaps: opaque coverage
// rectangles, blended by row() as the labels would be. A tick runs from the
// swatches' bottom edge into the text rows, centred on its swatch; swatches
// too narrow to leave a pixel on each side of a tick get none, so that ticks
// never merge into a bar.
LegendBand::LegendBand(LegendLayout layout) : layout_(std::move(layout)) {
  const double scale = static_cast<double>(layout_.height) / 48.0;
  const std::int64_t tick_width = std::max<std::int64_t>(scaled(1.0, scale), 1);
  const std::int64_t top = std::clamp<std::int64_t>(layout_.swatch_bottom, 0, layout_.height);
  const std::int64_t bottom = std::clamp<std::int64_t>(layout_.text_top + scaled(6.0, scale), top, layout_.height);
  if (bottom <= top) return;
  for (const LegendSwatch& swatch : layout_.swatches) {
    if (swatch.x1 - swatch.x0 < tick_width + 2 || swatch.y1 > swatch.y0) continue;  // columns and categories: none
    Coverage coverage;
    coverage.left = (swatch.x0 + swatch.x1 - tick_width) / 2;
    coverage.top = top;
    coverage.width = tick_width;
    coverage.height = bottom - top;
    coverage.alpha.assign(static_cast<std::size_t>(coverage.width * coverage.height), 255);
    coverage_.push_back(std::move(coverage));
  }
}

}  // namespace wardtone
