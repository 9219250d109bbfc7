// SPDX-License-Identifier: MIT
#include "pipeline/pixel_adjustment.hpp"

#include <cmath>

#include "wardtone/core/ferwerda.hpp"

namespace wardtone::detail {

PixelAdjustment::PixelAdjustment(const Mapping& mapping, bool with_curve) {
  if (with_curve && mapping.curve && mapping.curve->compressed && mapping.m > 0.0) {
    table_.emplace(*mapping.curve);
    inverse_m_ = 1.0 / mapping.m;
  }
  if (mapping.foveal && !mapping.foveal->veil.empty()) {
    veil_ = mapping.foveal.get();
    mask_.emplace(mapping);
  }
  // What the statistics see (with_curve false) is the world and its veil.
  mesopic_ = with_curve && mapping.settings.visibility.mesopic_colour;
  if (mesopic_) to_xyz_ = absolute_xyz_matrix(mapping.info);
  const Vec3 weights = absolute_luminance_weights(mapping.info);
  const double white = weights[0] + weights[1] + weights[2];
  grey_ = {1.0 / white, 1.0 / white, 1.0 / white};
}

void PixelAdjustment::apply(double y, std::span<const float> in, std::span<const double> luminance,
                            std::span<float> out, std::span<double> adjusted_luminance, double x_scale) const {
  // The histogram's own case, the one the speed target is about: the curve
  // alone, one table lookup a pixel.
  if (veil_ == nullptr && !mesopic_) {
    for (std::size_t x = 0; x < luminance.size(); ++x) {
      const double gain = table_->gain(luminance[x]) * inverse_m_;
      out[3 * x] = static_cast<float>(in[3 * x] * gain);
      out[3 * x + 1] = static_cast<float>(in[3 * x + 1] * gain);
      out[3 * x + 2] = static_cast<float>(in[3 * x + 2] * gain);
      adjusted_luminance[x] = luminance[x];
    }
    return;
  }
  const auto row = static_cast<std::int64_t>(std::floor(y + 0.5));
  for (std::size_t x = 0; x < luminance.size(); ++x) {
    double r = in[3 * x], g = in[3 * x + 1], b = in[3 * x + 2];
    double lw = luminance[x];
    if (veil_ != nullptr) {
      const double px = (static_cast<double>(x) + 0.5) * x_scale - 0.5;
      // Black outside the image circle stays black: no eye looks there.
      if (mask_->contains(static_cast<std::int64_t>(std::floor(px + 0.5)), row)) {
        const double veil = veil_->veil_at(px, y);
        constexpr double kept = 1.0 - veil_share;
        r = kept * r + veil * grey_[0];
        g = kept * g + veil * grey_[1];
        b = kept * b + veil * grey_[2];
        lw = kept * lw + veil;
      }
    }
    if (mesopic_ && lw < mesopic_upper_luminance) {
      // The rods see no colour: below the mesopic range the pixel is the
      // grey of its scotopic luminance (over pcond's 2.26, white's ratio),
      // within it a blend by Ferwerda's mesopic weight (METHOD.md §10.4).
      const Mat3& m = to_xyz_;
      const double grey =
          scotopic_luminance(m[0][0] * r + m[0][1] * g + m[0][2] * b, m[1][0] * r + m[1][1] * g + m[1][2] * b,
                             m[2][0] * r + m[2][1] * g + m[2][2] * b) /
          scotopic_white_ratio;
      const double k = mesopic_weight(lw);
      r = (1.0 - k) * r + k * grey * grey_[0];
      g = (1.0 - k) * g + k * grey * grey_[1];
      b = (1.0 - k) * b + k * grey * grey_[2];
      lw = (1.0 - k) * lw + k * grey;
    }
    if (table_) {
      const double gain = table_->gain(lw) * inverse_m_;
      r *= gain;
      g *= gain;
      b *= gain;
    }
    out[3 * x] = static_cast<float>(r);
    out[3 * x + 1] = static_cast<float>(g);
    out[3 * x + 2] = static_cast<float>(b);
    adjusted_luminance[x] = lw;
  }
}

}  // namespace wardtone::detail
