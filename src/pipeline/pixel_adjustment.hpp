// SPDX-License-Identifier: MIT
// Internal: what happens to a stored pixel before the display matrix, for
// the mappings that are not a single factor: the veil of --glare (0.92 of
// the pixel plus the veil, grey in the file's white) and the histogram
// operator's tone curve (the pixel scaled by curve(Lw) / (m · Lw), which
// keeps its colour ratios and leaves to_display, clipping and the encodings
// as they are for every other method), after --mesopic-colour's fading of
// colour toward the rods' grey. The rendering pass, the page's
// thumbnails and the statistics under --glare share it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "wardtone/core/histogram.hpp"
#include "wardtone/pipeline/data_mask.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone::detail {

class PixelAdjustment {
 public:
  /// `with_curve` false: the veil alone (what the statistics see).
  PixelAdjustment(const Mapping& mapping, bool with_curve);

  /// Whether any pixel changes: false for a single factor without --glare.
  bool active() const { return table_.has_value() || veil_ != nullptr || mesopic_; }

  /// Row y of the picture: its stored values and their luminance (cd/m²)
  /// in, the adjusted stored values and luminance out (out may be `in`).
  /// `x_scale` maps the row's pixels onto the picture's (thumbnails).
  void apply(double y, std::span<const float> in, std::span<const double> luminance, std::span<float> out,
             std::span<double> adjusted_luminance, double x_scale = 1.0) const;

 private:
  std::optional<ToneCurveTable> table_;
  double inverse_m_ = 1.0;
  const FovealImage* veil_ = nullptr;  // the mapping's, with --glare
  std::optional<DataMask> mask_;
  Vec3 grey_{};           // stored values of 1 cd/m² of the file's white
  bool mesopic_ = false;  // --mesopic-colour
  Mat3 to_xyz_{};         // stored values to absolute CIE XYZ, for the rods
};

}  // namespace wardtone::detail
