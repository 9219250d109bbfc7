// SPDX-License-Identifier: MIT
#pragma once

// Visibility of detail, world against display. Ward's factor promises that a
// step just visible in the world is just visible on the display; clipping and
// quantisation break that promise locally, and this pass says where and how.
//
// Per pixel p and each of its 4-neighbours q inside the picture (or its data
// window):
//   world step    |Lw(p) - Lw(q)|, visible iff >= blackwell_threshold(Lwa)
//   display step  |Ld(p) - Ld(q)|, visible iff >= blackwell_threshold(Lda)
// with Ld = Ldmax * (sRGB luminance weights . transfer.decode(code / maxcode)),
// what the display emits for the quantised codes. A pixel is visible in the
// world (on the display) when its largest world (display) step is. A pixel
// without a neighbour (a 1x1 picture) has no step: invisible_both.
//
// A pixel visible in the world but not on the display is "lost"; the reason
// comes from its neighbour pair with the largest world step, and names the
// stage of the display pipeline that lost it:
//   lost_clipped_high  clipping alone (before quantisation) already takes the
//                      step below the display threshold, and an end of the
//                      pair was clipped high (clipped_high: a channel above 1,
//                      or under --clip desaturate its luminance);
//   lost_crushed_low   clipping alone loses it with the clipped channels all
//                      below 0 (out-of-gamut colours), or clipping keeps it
//                      but an end of the pair is shown black (every code 0):
//                      the step vanished into the display's black;
//   lost_quantisation  clipping keeps it, rounding to codes loses it (or,
//                      rarely, the colour conversion moved a coloured pixel's
//                      display luminance below the threshold on its own).
// shown_not_in_world is the reverse: with Ward's own n a world step below
// threshold maps to a display step below threshold, so this happens where
// quantisation widens a step to a whole code (banding, when one code spans
// more than dL(Lda)), or when the picture was scaled by another n.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/display_quantiser.hpp"
#include "icc/icc_transform.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/pipeline/data_mask.hpp"
#include "wardtone/pipeline/row_observer.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {

enum class VisibilityClass : std::uint8_t {
  invisible_both,
  visible_both,
  lost_clipped_high,
  lost_crushed_low,
  lost_quantisation,
  shown_not_in_world,
};

struct Rgb8 {
  std::uint8_t red = 0, green = 0, blue = 0;
  friend constexpr bool operator==(const Rgb8&, const Rgb8&) = default;
};

// The map's colours, from Okabe and Ito's palette, which stays distinct
// under the common colour-vision deficiencies. invisible_both is not
// painted: the dimmed picture shows through.
inline constexpr Rgb8 visibility_colour_visible_both{0, 158, 115};        // bluish green
inline constexpr Rgb8 visibility_colour_lost_clipped_high{213, 94, 0};    // vermillion
inline constexpr Rgb8 visibility_colour_lost_crushed_low{0, 114, 178};    // blue
inline constexpr Rgb8 visibility_colour_lost_quantisation{240, 228, 66};  // yellow
inline constexpr Rgb8 visibility_colour_shown_not_in_world{204, 121, 167};  // reddish purple

// Unpainted pixels show the displayed luminance times this, in linear light,
// as grey: dim enough for the colours to stand out, and grey so that no
// colour of the picture passes for a class.
inline constexpr double visibility_map_dimming = 0.15;

struct VisibilityLegendEntry {
  VisibilityClass visibility_class;
  const char* key;    // the report key after "visib_"
  const char* label;  // for a legend
  bool painted;       // false: the dimmed picture shows through
  Rgb8 colour;        // meaningful when painted
};

inline constexpr std::array<VisibilityLegendEntry, 6> visibility_legend{{
    {VisibilityClass::visible_both, "visible_both", "visible in the world and on the display", true,
     visibility_colour_visible_both},
    {VisibilityClass::lost_clipped_high, "lost_clipped_high", "lost on the display: clipped high", true,
     visibility_colour_lost_clipped_high},
    {VisibilityClass::lost_crushed_low, "lost_crushed_low", "lost on the display: crushed into black", true,
     visibility_colour_lost_crushed_low},
    {VisibilityClass::lost_quantisation, "lost_quantisation", "lost on the display: quantisation", true,
     visibility_colour_lost_quantisation},
    {VisibilityClass::shown_not_in_world, "shown_not_in_world", "shown on the display, invisible in the world", true,
     visibility_colour_shown_not_in_world},
    {VisibilityClass::invisible_both, "invisible_both", "invisible in both (dimmed picture)", false, Rgb8{}},
}};

const VisibilityLegendEntry& visibility_legend_entry(VisibilityClass visibility_class);

struct VisibilityFigures {
  std::int64_t pixels = 0;  // classified: the whole picture, or its data window
  std::int64_t visible_both = 0;
  std::int64_t lost_clipped_high = 0;
  std::int64_t lost_crushed_low = 0;
  std::int64_t lost_quantisation = 0;
  std::int64_t shown_not_in_world = 0;
  std::int64_t invisible_both = 0;
  double world_threshold = 0.0;    // blackwell_threshold(Lwa), cd/m²
  double display_threshold = 0.0;  // blackwell_threshold(Lda), cd/m²

  double fraction(std::int64_t count) const;  // of pixels; 0 when there are none
  std::int64_t count(VisibilityClass visibility_class) const;
  std::int64_t lost() const { return lost_clipped_high + lost_crushed_low + lost_quantisation; }
};

// Report fields, in this order: visib_pixels (a count), visib_visible_both,
// visib_lost_clipped_high, visib_lost_crushed_low, visib_lost_quantisation,
// visib_shown_not_in_world, visib_invisible_both (fractions of the pixels,
// adding up to 1), visib_world_threshold and visib_display_threshold (cd/m²).
std::vector<std::pair<std::string, double>> visibility_report_fields(const VisibilityFigures& figures);

// Classifies every pixel as the rows of the rendering pass go by, holding
// three rows; optionally streams the map, an 8-bit sRGB PNG of the picture's
// size, to `map` (one row behind, the last at finish()). `mapping` must be
// the one given to render(). finish() completes the PNG; committing `map`
// is the caller's, after render() returns. Throws std::invalid_argument for
// rows that do not fit the picture, std::logic_error for rows out of order
// or a finish() before the last row; the PNG writer's errors pass through.
class LegendBand;

// With `legend`, the map carries its own colour legend: a band below the
// picture that names each class beside its colour (category_legend_layout),
// so that the PNG reads on its own; the PNG is then that much taller.
class VisibilityAnalyser : public RowObserver {
 public:
  VisibilityAnalyser(const Mapping& mapping, ByteSink* map = nullptr, bool legend = false);
  ~VisibilityAnalyser() override;

  void observe(const RenderedRow& row) override;
  void finish() override;

  // Complete after finish().
  VisibilityFigures figures() const { return figures_; }

 private:
  // What the classification needs of one pixel.
  struct PixelState {
    double world = 0.0;    // Lw, cd/m²
    double shown = 0.0;    // Ld from the codes, cd/m²
    double clipped = 0.0;  // Ld after clipping, before quantisation, cd/m²
    bool over = false;     // clipped high before quantisation (clipped_high)
    bool under = false;    // a channel below 0 (or NaN) before clipping
    bool black = false;    // every code 0
    double world_threshold = 0.0;    // the visible step in the world here, cd/m²
    double display_threshold = 0.0;  // and on the display
  };
  // A row of PixelStates as columns, without the thresholds (they follow
  // from the position): a very wide row (2^22 pixels) costs 25 bytes a
  // pixel rather than a padded struct's 48.
  struct StateRow {
    std::vector<double> world, shown, clipped;
    std::vector<std::uint8_t> flags;  // over_flag | under_flag | black_flag
  };
  static constexpr std::uint8_t over_flag = 1, under_flag = 2, black_flag = 4;

  StateRow& window_row(std::int64_t y) { return window_[static_cast<std::size_t>(y % 3)]; }
  // The stored state alone (a neighbour's), or with the thresholds of its
  // place (the pixel being judged).
  PixelState state(std::int64_t x, std::int64_t y) const;
  PixelState judged_state(std::int64_t x, std::int64_t y) const;
  bool classified(std::int64_t x, std::int64_t y) const;
  void store_row(const RenderedRow& row);
  void classify_row(std::int64_t y);
  VisibilityClass classify_pixel(std::int64_t x, std::int64_t y);
  VisibilityClass loss_reason(const PixelState& p, const PixelState& q) const;

  std::int64_t width_;
  std::int64_t height_;
  DataMask data_;  // the pixels that take part: the data window, the image circle
  double ldmax_;
  ClipMode clip_;
  std::uint32_t max_code_;
  Vec3 display_weights_;          // the display primaries' luminance weights
  std::optional<HlgOotf> hlg_;    // for HLG codes, which hold the scene signal
  std::vector<double> decoded_;   // [code]: linear light the display emits
  // A measured monitor (--icc): its profile says what light the codes make.
  std::unique_ptr<const detail::IccTransform> icc_;
  std::vector<float> icc_emitted_;  // a row of it
  DisplayQuantiser map_quantiser_;  // 8-bit sRGB, for the map's grey
  std::array<StateRow, 3> window_;  // rows y % 3
  std::int64_t next_row_ = 0;
  bool finished_ = false;
  VisibilityFigures figures_;
  // With a tone curve the eye adapts where it looks (METHOD.md §10.5): per
  // foveal cell, the thresholds at its luminance and at what the curve
  // shows of it. Empty for a single factor, whose thresholds are global.
  std::shared_ptr<const FovealImage> foveal_;
  std::vector<double> cell_world_threshold_, cell_display_threshold_;

  std::unique_ptr<ImageWriter> map_writer_;
  std::unique_ptr<LegendBand> legend_;
  std::vector<std::uint8_t> map_row_;
};

}  // namespace wardtone
