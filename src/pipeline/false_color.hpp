// SPDX-License-Identifier: MIT
#pragma once

// False colour in the manner of Radiance's falsecolor: world luminance on a
// logarithmic colour scale, a legend labelled in cd/m² below the picture,
// optional iso-luminance contour lines. The pure functions hold the rules
// (range, labels, palette); FalseColorWriter streams the PNG from the
// rendering pass.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/pipeline/false_color_settings.hpp"
#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone {

inline constexpr int default_legend_steps = 8;  // Radiance falsecolor's -n default

// The scale's range from the statistic's pixels: from the smallest positive
// luminance, but no lower than logmean / 1000 (a few near-black pixels, or
// the zeros of a fisheye's corners, would otherwise spend decades of the
// scale on nothing), to the maximum; both rounded outward onto the 1-2-5
// series (a value within 1 ppm of a step counts as on it, so that float
// rounding of a round number adds no step). A range that collapses (a
// uniform picture) widens by one step each way; a black or empty summary
// gives 1 to 10 cd/m².
std::pair<double, double> automatic_range(const LuminanceSummary& summary);

// settings.range, checked, or automatic_range(summary).
// Throws InvalidSetting("--range") unless 0 < min < max, both finite, and
// InvalidSetting("--contours") for a count outside 0 .. max_contours.
std::pair<double, double> false_color_range(const FalseColorSettings& settings, const LuminanceSummary& summary);
void validate_false_color_range(double min, double max);

// `steps` legend values, log-spaced: min * (max / min)^(i / (steps - 1)).
// The ends are min and max exactly; the interior values are rounded to the
// fewest significant digits (at least 2) that keep all of them strictly
// increasing. steps >= 2; throws std::invalid_argument otherwise or for a
// range that validate_false_color_range refuses.
std::vector<double> legend_values(double min, double max, int steps);

// The legend's entry count for `contours` lines: every contour level is a
// legend value, so each line can be read off the legend. With N lines the
// N + 1 bands each span k legend intervals, k the smallest giving at least
// default_legend_steps entries: steps = k (N + 1) + 1. Without contours,
// default_legend_steps.
int legend_steps(int contours);

// The contour levels: legend_values(min, max, legend_steps(contours)) at the
// indices k, 2k, .. N k (strictly inside the range). Empty for 0.
std::vector<double> contour_levels(double min, double max, int contours);

// A legend value as printed: the shortest digits that read back as the
// value (legend values carry few; a --range end prints as it was given), as
// a plain decimal from 0.0001 to below 1e6 ("0.05", "3700", "10000"),
// otherwise with a compact exponent ("1e6", "2.5e-5").
std::string legend_label(double value);

// The palette: matplotlib's viridis (van der Walt, Smith and Firing; CC0),
// 256 entries as 8-bit sRGB codes. It is perceptually uniform, so equal
// ratios of luminance look like equal steps; its lightness rises
// monotonically, so it still reads in grey and for colour-blind viewers.
// log10(L) maps linearly from min (entry 0) to max (entry 255), to the
// nearest entry. L <= min, +0 included, gives entry 0, L >= max (+Inf too)
// entry 255; NaN and negative values give black, which the palette never
// uses.
std::array<std::uint8_t, 3> false_color(double luminance, double min, double max);

// Black or white, whichever contrasts more with `colour` (WCAG contrast:
// black when its relative luminance exceeds 0.179).
std::array<std::uint8_t, 3> contrasting_colour(std::array<std::uint8_t, 3> colour);

// Where the legend band puts things, in band coordinates (row 0 is the first
// row below the picture). The band is 48 px tall up to 800 px of width and
// grows with the width up to 4x, so it stays legible on large pictures.
struct LegendSwatch {
  std::int64_t x0 = 0, x1 = 0;  // columns [x0, x1); empty when the band is narrower than the entries
  double value = 0.0;           // cd/m²
  std::array<std::uint8_t, 3> colour{};  // false_color(value, min, max)
  bool labelled = false;
};

struct LegendText {
  std::string text;               // UTF-8
  double x = 0.0, baseline = 0.0; // cairo's text origin
  // The pixels the text may touch (its ink box and a pixel around it),
  // [left, right) x [top, bottom), inside the band.
  std::int64_t left = 0, top = 0, right = 0, bottom = 0;
};

struct LegendLayout {
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::int64_t swatch_top = 0, swatch_bottom = 0;  // rows [top, bottom) of the colour swatches
  std::int64_t text_top = 0, text_bottom = 0;      // rows [top, bottom) of the labels under them
  double font_size = 0.0;                          // pixels; 0 when no text fits
  bool unit_shown = false;                         // "cd/m²" at the left
  std::vector<LegendSwatch> swatches;
  std::vector<LegendText> texts;                   // the labels left to right, then the unit
};

inline constexpr std::array<std::uint8_t, 3> legend_background{0, 0, 0};
inline constexpr std::array<std::uint8_t, 3> legend_text_colour{255, 255, 255};
inline constexpr const char* luminance_unit = "cd/m\xc2\xb2";  // UTF-8, whatever the execution character set

std::int64_t legend_height(std::int64_t width);

// The layout for `values` (increasing, cd/m²) across `width` columns. Labels
// keep the largest font (13 px at the base scale, down to 7 px) at which
// every label fits without overlap; failing that, fewer labels spread evenly
// from the first entry to the last (the ends stay labelled while two fit);
// failing that, the same without the unit; a band too narrow for any text
// has swatches only. Text is measured with cairo's toy API and a sans
// font. Throws std::invalid_argument for width < 1 or no values,
// std::bad_alloc or std::runtime_error when cairo fails.
LegendLayout legend_layout(std::int64_t width, std::span<const double> values, double min, double max);

// The legend band's pixels, a row at a time: swatches filled directly (their
// colours exact, whatever cairo does to edges), labels rasterised by cairo
// once into small coverage bitmaps and blended per row. Cairo's image
// surfaces stop at 32767 px a side and PNGs do not, so no surface spans the
// band.
class LegendBand {
 public:
  explicit LegendBand(LegendLayout layout);
  const LegendLayout& layout() const { return layout_; }
  // Band row y (0 .. height - 1) as width * 3 sRGB codes.
  void row(std::int64_t y, std::span<std::uint8_t> rgb) const;

 private:
  struct Coverage {
    std::int64_t left = 0, top = 0, width = 0, height = 0;
    std::vector<std::uint8_t> alpha;  // width * height, row-major
  };
  LegendLayout layout_;
  std::vector<Coverage> coverage_;
};

// A RowObserver that writes the false-colour picture as an 8-bit sRGB PNG:
// the picture, then the legend band below it (total_height() rows). Rows go
// out as they arrive, one row late, because contour lines compare a pixel
// with the rows above and below it; memory is three rows and the legend's
// label bitmaps, never the picture. A pixel is on a contour when a level c
// has L(neighbour) < c <= L(pixel) for one of its four neighbours: lines
// are one pixel wide, on the brighter side, in the colour that contrasts
// with the pixel's own. Invalid (NaN, negative) pixels draw no contour.
//
// finish() completes the PNG but does not commit `output`; the caller does
// that after render() returns, as with every writer. The writer throws what
// png::make_writer throws, InvalidSetting as validate_false_color_range and
// for contours outside 0 .. max_contours, and std::logic_error for rows out
// of order, of the wrong width, or after finish().
class FalseColorWriter final : public RowObserver {
 public:
  FalseColorWriter(ByteSink& output, std::int64_t width, std::int64_t height, std::pair<double, double> range,
                   int contours = 0, std::string software = {});
  FalseColorWriter(const FalseColorWriter&) = delete;
  FalseColorWriter& operator=(const FalseColorWriter&) = delete;
  ~FalseColorWriter() override;

  void observe(const RenderedRow& row) override;
  void finish() override;

  std::int64_t width() const { return width_; }
  std::int64_t total_height() const { return height_ + band_.layout().height; }
  const LegendLayout& legend() const { return band_.layout(); }
  const std::vector<double>& levels() const { return levels_; }

 private:
  void emit_row(std::int64_t y);
  int contour_band(double luminance) const;

  std::int64_t width_;
  std::int64_t height_;
  double min_;
  double max_;
  std::vector<double> levels_;
  LegendBand band_;
  std::unique_ptr<ImageWriter> writer_;
  std::array<std::vector<double>, 3> luminance_;  // ring of rows, slot y % 3
  std::array<std::vector<int>, 3> bands_;         // contour band of each pixel, -1 when invalid
  std::vector<std::uint8_t> out_;
  std::int64_t received_ = 0;
  bool finished_ = false;
};

}  // namespace wardtone
