// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wardtone/core/color.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/pipeline/mapping.hpp"
#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone {

// A box-downsampled copy of the picture's file values, small enough to keep
// (at most max_side pixels on the long side), so that the report can show
// the picture under several scale factors after one rendering pass. It is
// the only picture the report holds in memory.
//
// The box is an integer factor f = ceil(long side / max_side) in both
// directions; the last column and row of boxes may be cut short by the
// picture's edge and average the pixels they have. File values are linear,
// so averaging them and mapping afterwards equals averaging the unclipped
// display values. A pixel with a non-finite stored value or luminance is
// left out of its box (one NaN would blank a whole box); a box with no valid
// pixel is black.
class ThumbnailCollector : public RowObserver {
 public:
  // Throws std::invalid_argument for a size <= 0 or max_side < 1.
  ThumbnailCollector(std::int64_t width, std::int64_t height, int max_side = 320);

  // Rows must come in order, each of the picture's width; throws
  // std::invalid_argument for a wrong size and std::logic_error for a row
  // out of order or after finish().
  void observe(const RenderedRow& row) override;
  bool needs_display_codes() const override { return false; }
  // Throws std::logic_error unless every row was observed.
  void finish() override;

  std::int64_t factor() const { return factor_; }
  std::int64_t width() const { return thumb_width_; }
  std::int64_t height() const { return thumb_height_; }
  bool finished() const { return finished_; }
  // width * height * 3 box-averaged file values, rows top to bottom.
  std::span<const float> stored() const { return stored_; }
  // width * height box-averaged world luminances, cd/m².
  std::span<const double> luminance() const { return luminance_; }

  // The thumbnail as a PNG: each pixel mapped as the main output's pixels
  // are by `mapping` (its matrix, scotopic term and encoding; pass
  // Mapping::with_adaptation for another choice), at its encoding's bits.
  // Throws std::logic_error before finish(), and what DisplayMapper and
  // encode_png_rgb throw.
  std::string render_png(const Mapping& mapping) const;

 private:
  void flush_band();

  std::int64_t width_, height_, factor_, thumb_width_, thumb_height_;
  std::int64_t next_row_ = 0;
  bool finished_ = false;
  // Sums over the band of rows being collected: 3 channels + luminance.
  std::vector<double> band_stored_, band_luminance_;
  std::vector<std::int64_t> band_valid_;
  std::vector<float> stored_;
  std::vector<double> luminance_;
};

// An 8- or 16-bit RGB PNG in memory (bytes), with the colour chunks of the
// file writer (sRGB, or gAMA and cHRM for a gamma or linear transfer). For
// pictures that are embedded, not written: the report's thumbnails.
// samples: width * height * 3 codes, rows top to bottom, each below 2^bits.
// Throws std::invalid_argument for sizes that do not fit (or > 16384 a side:
// an embedded picture is small), bits other than 8 or 16, or a code out of
// range; std::runtime_error when libpng fails. Codes for a display beyond
// sRGB (`primaries`, PQ, HLG) say so with cICP and iCCP.
std::string encode_png_rgb(std::int64_t width, std::int64_t height, int bits, const TransferFunction& transfer,
                           std::span<const std::uint16_t> samples, const Primaries& primaries = srgb_primaries);

}  // namespace wardtone
