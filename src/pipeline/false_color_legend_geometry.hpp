// SPDX-License-Identifier: MIT
#pragma once

// The legend band's geometry, shared by the cairo legend and the plain one
// (false_color_legend.cpp, false_color_legend_plain.cpp), so that both lay
// out their swatches alike.

#include <cstdint>
#include <span>

#include "pipeline/false_color.hpp"

namespace wardtone::legend_geometry {

// The band grows with the picture: 1 at 800 pixels wide and below, up to 4.
double band_scale(std::int64_t width);
// A length of the 800-pixel design at that scale, in whole pixels.
std::int64_t scaled(double value, double scale);
// The scale of a band's lengths: band_scale(width), or height / 48 for a
// band whose height is asked for.
double request_scale(const LegendRequest& request);
// The band's size, rows and swatches (one per map value, then the no-data
// swatch when asked for), with no columns or text yet.
LegendLayout frame(const LegendRequest& request, const FalseColorMap& map);
// Splits [left, right) into one swatch per value; integer boundaries so that
// swatches tile the area exactly. A no-data swatch takes the last of one
// more slots, the one before it left empty, so that it stands apart from
// the scale.
void divide(LegendLayout& layout, std::int64_t left, std::int64_t right);
// The same for a right-hand legend: one swatch per value stacked in rows
// [top, bottom), the highest value at the top, each in columns [left, right).
void divide_column(LegendLayout& layout, std::int64_t left, std::int64_t right, std::int64_t top,
                   std::int64_t bottom);
// A category legend's entries in lines: each `entry_widths[i]` wide (its
// swatch, gap and label), a 12 px swatch in an 18 px line at the base scale;
// sets the swatches' boxes and the band's height, returns the lines.
std::int64_t flow(LegendLayout& layout, std::span<const std::int64_t> entry_widths, double scale);

}  // namespace wardtone::legend_geometry
