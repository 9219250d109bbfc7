// SPDX-License-Identifier: MIT
#pragma once

// False colour in the manner of Radiance's falsecolor: world luminance on a
// logarithmic or linear colour scale, a legend on round values below or
// beside the picture, pixels without data in a neutral colour, optional
// contour lines on a smoothed luminance. The pure functions hold the rules
// (range, legend values, labels, palette); FalseColorWriter streams the PNG
// from the rendering pass.

#include <array>
#include <cstdint>
#include <functional>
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

// The scale's range from the statistic's pixels: from the smallest positive
// luminance, but no lower than logmean / 1000 (a few near-black pixels, or
// the zeros of a fisheye's corners, would otherwise spend decades of the
// scale on nothing), to the maximum; both rounded outward onto the 1-2-5
// series (a value within 1 ppm of a step counts as on it, so that float
// rounding of a round number adds no step). A range that collapses (a
// uniform picture) widens by one step each way; a black or empty summary
// gives 1 to 10 cd/m².
std::pair<double, double> automatic_range(const LuminanceSummary& summary);

// Throws InvalidSetting("--range") unless min < max, both finite, and min
// above 0 on a logarithmic scale (at or above 0 on a linear one).
void validate_false_color_range(double min, double max, FalseColorScale scale = FalseColorScale::logarithmic);

// The legend's values: the range's ends and, between them, the round values
// of the finest series that gives at most `steps` intervals. Logarithmic
// series, finest first: 1-2-5 in every decade, then every decade, then every
// second, third ... decade (powers of ten whose exponent the step divides).
// Linear: the multiples of 1, 2 or 5 times a power of ten. A value within
// 1 ppm of the range (of an end, on the log scale) is the end itself.
// Throws as validate_false_color_range, and InvalidSetting("--steps") for
// steps outside 1 .. max_legend_steps.
std::vector<double> legend_values(double min, double max, FalseColorScale scale, int steps);

// The most legend intervals the settings ask for: --steps, else
// contours + 1 with contours, else default_legend_steps.
int legend_intervals(const FalseColorSettings& settings);

// The scale a false-colour picture is drawn on: its range, kind and legend
// values (ends included).
struct FalseColorMap {
  double min = 1.0;
  double max = 10.0;
  FalseColorScale scale = FalseColorScale::logarithmic;
  std::vector<double> values;

  // 0 at min, 1 at max, clamped; L <= 0 gives 0 on a logarithmic scale.
  // NaN is the caller's to sort out.
  double position(double luminance) const;
  // The palette entry at position(), to the nearest of 256; NaN and
  // negative luminances give black, which the palette never uses.
  std::array<std::uint8_t, 3> colour(double luminance) const;
};

// The map for a picture. With settings.range: that range, checked, and its
// legend_values. Without: on a log scale automatic_range(summary) with the
// finest series whose values give at most legend_intervals(settings)
// intervals; with a series of decades (or coarser) the range is first
// widened to whole decades, so that its ends are round values too and the
// legend's values are evenly spaced but at the ends; on a linear scale 0 to
// the maximum rounded up
// to a multiple of the finest round step that does (0 to 1 for a black or
// empty picture). Throws InvalidSetting for contours outside
// 0 .. max_contours, as legend_values and validate_false_color_range.
FalseColorMap false_color_map(const FalseColorSettings& settings, const LuminanceSummary& summary);

// The contour levels: the legend's inner values (ends excluded) with
// contours > 0, none with 0.
std::vector<double> contour_levels(const FalseColorMap& map, int contours);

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

// Pixels that carry no data (exactly 0 cd/m², or outside a fisheye's image
// circle): a neutral grey, which viridis never comes near, named in the
// legend.
inline constexpr std::array<std::uint8_t, 3> no_data_colour{128, 128, 128};
inline constexpr const char* no_data_label = "no data";

// Black or white, whichever contrasts more with `colour` (WCAG contrast:
// black when its relative luminance exceeds 0.179).
std::array<std::uint8_t, 3> contrasting_colour(std::array<std::uint8_t, 3> colour);

// Where the legend band puts things, in band coordinates (row 0 is the first
// row below the picture). The band is 48 px tall up to 800 px of width and
// grows with the width up to 4x, so it stays legible on large pictures.
struct LegendSwatch {
  std::int64_t x0 = 0, x1 = 0;  // columns [x0, x1); empty when the band is narrower than the entries
  double value = 0.0;           // cd/m²; NaN for the no-data swatch
  std::array<std::uint8_t, 3> colour{};  // FalseColorMap::colour(value), or no_data_colour
  bool labelled = false;
  bool no_data = false;         // the last swatch, set apart by a gap, labelled no_data_label
  std::int64_t y0 = 0, y1 = 0;  // rows [y0, y1) of a category legend's swatch; empty: the layout's swatch rows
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
  bool unit_shown = false;                         // the unit ("cd/m²" or "relative") at the left
  std::vector<LegendSwatch> swatches;
  std::vector<LegendText> texts;                   // the labels left to right, then the unit
};

inline constexpr std::array<std::uint8_t, 3> legend_background{0, 0, 0};
inline constexpr std::array<std::uint8_t, 3> legend_text_colour{255, 255, 255};
inline constexpr const char* luminance_unit = "cd/m\xc2\xb2";  // UTF-8, whatever the execution character set

inline constexpr const char* relative_unit = "relative";

// The default height of a bottom legend for a picture `width` wide.
std::int64_t legend_height(std::int64_t width);

// What a legend band is to show besides the map's values.
struct LegendRequest {
  std::int64_t width = 0;
  std::int64_t height = 0;  // bottom: 0 for legend_height(width), else its lengths scale with it; right: the picture's
  std::string unit = luminance_unit;
  bool no_data = false;     // a no-data swatch after the scale's
  // right: a column beside the picture, `width` wide (its lengths scale
  // with width / 100), the unit at the top, the swatches stacked with the
  // highest value at the top and the labels beside them.
  LegendPlacement placement = LegendPlacement::bottom;
};

// The default width of a right-hand legend beside a picture `width` wide.
std::int64_t legend_width(std::int64_t width);

// The layout for the map's values (increasing, cd/m²) across the band. Labels
// keep the largest font (13 px at the base scale, down to 7 px) at which
// every label fits without overlap; failing that, fewer labels spread evenly
// from the first entry to the last (the ends stay labelled while two fit);
// failing that, the same without the unit; a band too narrow for any text
// has swatches only. Text is measured with cairo's toy API and a sans
// font. Throws std::invalid_argument for width < 1 or no values,
// std::bad_alloc or std::runtime_error when cairo fails.
LegendLayout legend_layout(const LegendRequest& request, const FalseColorMap& map);

// One entry of a legend of categories (the visibility map's classes).
struct LegendCategory {
  std::array<std::uint8_t, 3> colour{};
  std::string label;  // UTF-8
};

// A band `width` wide that names categories: a swatch and its label each,
// flowing left to right in as many lines as they need (the band is as tall
// as those lines). The font is the largest (12 px at the base scale, down
// to 7 px) at which every entry fits the width; failing that, swatches
// alone. Without cairo, swatches alone. Throws std::invalid_argument for
// width < 1 or no entries.
LegendLayout category_legend_layout(std::int64_t width, std::span<const LegendCategory> entries);

// The legend band's pixels, a row at a time: swatches filled directly (their
// colours exact, whatever cairo does to edges), labels rasterised by cairo
// once into small coverage bitmaps and blended per row. Cairo's image
// surfaces stop at 32767 px a side and PNGs do not, so no surface spans the
// band.
// A label's (or, without cairo, a tick mark's) coverage in the band.
struct LegendCoverage {
  std::int64_t left = 0, top = 0, width = 0, height = 0;
  std::vector<std::uint8_t> alpha;  // width * height, row-major
};

class LegendBand {
 public:
  explicit LegendBand(LegendLayout layout);
  const LegendLayout& layout() const { return layout_; }
  // Band row y (0 .. height - 1) as width * 3 sRGB codes.
  void row(std::int64_t y, std::span<std::uint8_t> rgb) const;

 private:
  using Coverage = LegendCoverage;
  LegendLayout layout_;
  std::vector<Coverage> coverage_;
};

// How a false-colour picture is drawn besides its map.
struct FalseColorStyle {
  int contours = 0;  // > 0: lines at contour_levels(map, contours)
  LegendPlacement legend = LegendPlacement::bottom;
  std::optional<std::int64_t> legend_size;  // the bottom legend's height or the right one's width; unset: default
  std::string unit = luminance_unit;        // relative_unit for a picture without absolute units
  // True where a pixel lies outside the data (a fisheye's image circle);
  // unset: every pixel has data. Zero pixels carry no data either way.
  std::function<bool(std::int64_t x, std::int64_t y)> outside;
  bool no_data_in_legend = false;  // name no_data_colour in the legend
  std::string software;
};

// Contour lines follow a low-pass filtered luminance, so that the noise of a
// photograph does not draw speckles: log10 L convolved with a 5x5 binomial
// kernel ((1 4 6 4 1)/16 each way, sigma = 1 pixel), taken over the pixels
// with data only (the weights of the others left out and the rest
// renormalised). Streams with five rows of the filter's partial sums.
inline constexpr int contour_filter_radius = 2;

// A RowObserver that writes the false-colour picture as an 8-bit sRGB PNG:
// the picture, then the legend band below it (total_height() rows), or
// beside it (total_width() columns). Rows go
// out as they arrive, contour_filter_radius + 1 rows late, because contour
// lines compare a pixel's filtered luminance with the rows above and below
// it; memory is a few rows and the legend's label bitmaps, never the
// picture. A pixel is on a contour when a level c has
// S(neighbour) < c <= S(pixel) for one of its four neighbours, S the filtered
// luminance: lines are one pixel wide, on the brighter side, in the colour
// that contrasts with the pixel's own. Pixels without data are
// no_data_colour, NaN and negative ones black; neither draws a contour nor
// counts as a neighbour.
//
// finish() completes the PNG but does not commit `output`; the caller does
// that after render() returns, as with every writer. The writer throws what
// png::make_writer throws, InvalidSetting as validate_false_color_range and
// for contours outside 0 .. max_contours, and std::logic_error for rows out
// of order, of the wrong width, or after finish().
class FalseColorWriter final : public RowObserver {
 public:
  FalseColorWriter(ByteSink& output, std::int64_t width, std::int64_t height, FalseColorMap map,
                   FalseColorStyle style = {});
  FalseColorWriter(const FalseColorWriter&) = delete;
  FalseColorWriter& operator=(const FalseColorWriter&) = delete;
  ~FalseColorWriter() override;

  void observe(const RenderedRow& row) override;
  bool needs_display_codes() const override { return false; }
  void finish() override;

  std::int64_t width() const { return width_; }
  std::int64_t total_height() const { return height_ + (bottom() ? band_->layout().height : 0); }
  std::int64_t total_width() const { return width_ + (band_ && !bottom() ? band_->layout().width : 0); }
  // The legend band's layout; no swatches without a legend.
  const LegendLayout& legend() const;
  const std::vector<double>& levels() const { return levels_; }
  const FalseColorMap& map() const { return map_; }

 private:
  bool bottom() const { return band_ && style_.legend == LegendPlacement::bottom; }
  void advance();
  void filter_row(std::int64_t y);
  void emit_row(std::int64_t y);
  int contour_band(double filtered_log) const;

  static constexpr std::size_t window = 2 * contour_filter_radius + 1;

  std::int64_t width_;
  std::int64_t height_;
  FalseColorMap map_;
  FalseColorStyle style_;
  std::vector<double> levels_;      // cd/m²
  std::vector<double> log_levels_;  // log10 of them
  std::unique_ptr<LegendBand> band_;
  std::unique_ptr<ImageWriter> writer_;
  std::array<std::vector<double>, window> luminance_;  // ring of rows, slot y % window; NaN: no data
  std::array<std::vector<double>, window> sum_;        // horizontal filter sums of log10 L
  std::array<std::vector<double>, window> weight_;     // and of the weights
  std::array<std::vector<int>, 3> bands_;              // contour band of each filtered pixel, -1 without data
  std::vector<double> logs_;                           // log10 L of the row being filtered
  std::vector<std::uint8_t> out_;
  std::int64_t received_ = 0;
  std::int64_t filtered_ = 0;  // rows whose filtered bands are known
  std::int64_t emitted_ = 0;
  bool finished_ = false;
};

}  // namespace wardtone
