// SPDX-License-Identifier: MIT
#pragma once

// The share of pixels whose colour lies outside the display's gamut: a
// linear display channel below 0 before clipping (channels above 1 are too
// bright, not out of gamut: clipped_pixels counts those). Under --clip
// desaturate also the pixels whose colour the clip desaturated, luminance
// kept: a channel outside 0..1 with the luminance in (0, 1], counted on the
// pixels as the display is asked to show them (through the tone curve, the
// veil and the colour loss; a pixel's sign pattern, and so the first count,
// does not depend on the curve's gain). Rides along the rendering pass for
// the report.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/pixel_adjustment.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/pipeline/mapping.hpp"
#include "wardtone/pipeline/row_observer.hpp"

namespace wardtone {

class GamutCounter final : public RowObserver {
 public:
  // The mapping's own matrix and rods, applied to the stored values: the
  // count needs no rendered rows, so a run with a report alone keeps the
  // rendering pass's fast path.
  explicit GamutCounter(const Mapping& mapping);
  void observe(const RenderedRow& row) override;
  void finish() override {}
  bool needs_display_rows() const override { return false; }

  std::int64_t outside() const { return outside_; }
  std::int64_t desaturated() const { return desaturated_; }
  std::int64_t pixels() const { return pixels_; }
  // "out_of_gamut_pixels" and "out_of_gamut_fraction"; under --clip
  // desaturate "desaturated_pixels" and "desaturated_fraction" after them.
  std::vector<std::pair<std::string, double>> report_fields() const;

 private:
  Mat3 matrix_;
  std::optional<ScotopicTerm> rods_;
  std::optional<Vec3> weights_;  // the display's luminance weights, under --clip desaturate
  // Under --clip desaturate with a curve, a veil or colour loss: what the
  // rendering pass does to a row before the display matrix.
  std::optional<detail::PixelAdjustment> adjustment_;
  Vec3 file_weights_{};  // stored values to cd/m²
  std::vector<double> luminance_, adjusted_luminance_;
  std::vector<float> adjusted_;
  std::int64_t outside_ = 0;
  std::int64_t desaturated_ = 0;
  std::int64_t pixels_ = 0;
};

}  // namespace wardtone
