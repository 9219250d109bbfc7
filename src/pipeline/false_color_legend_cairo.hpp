// SPDX-License-Identifier: MIT
#pragma once

// The legend's text through cairo (false_color_legend.cpp): what
// legend_layout, category_legend_layout and LegendBand do when the build has
// cairo. In a shared build they live in the module libwardtone_cairo.

#include <cstdint>
#include <span>
#include <vector>

#include "pipeline/false_color.hpp"

namespace wardtone::cairo_legend {

LegendLayout legend_layout(const LegendRequest& request, const FalseColorMap& map);
LegendLayout category_legend_layout(std::int64_t width, std::span<const LegendCategory> entries);
// The layout's labels rasterised, one coverage bitmap each.
std::vector<LegendCoverage> label_coverage(const LegendLayout& layout);

}  // namespace wardtone::cairo_legend
