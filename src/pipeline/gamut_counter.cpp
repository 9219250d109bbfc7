// SPDX-License-Identifier: MIT
#include "pipeline/gamut_counter.hpp"

#include <cmath>

#include "core/luminance_row.hpp"

namespace wardtone {

GamutCounter::GamutCounter(const Mapping& mapping) : matrix_(mapping.to_display), rods_(mapping.scotopic) {
  if (mapping.encoding.clip != ClipMode::desaturate) return;
  weights_ = luminance_weights(mapping.encoding.primaries);
  detail::PixelAdjustment adjustment(mapping, true);
  if (adjustment.active()) {
    adjustment_.emplace(std::move(adjustment));
    file_weights_ = absolute_luminance_weights(mapping.info);
  }
}

void GamutCounter::observe(const RenderedRow& row) {
  const std::span<const float> stored = row.stored;
  auto display = [this](std::span<const float> values, std::size_t i) {
    const double r = values[i], g = values[i + 1], b = values[i + 2];
    Vec3 d{display_channel(matrix_[0], r, g, b), display_channel(matrix_[1], r, g, b),
           display_channel(matrix_[2], r, g, b)};
    if (rods_) {
      const double rods = rods_->display_value(r, g, b);
      for (double& v : d) v += rods;
    }
    return d;
  };
  // A pixel that is not finite (an invalid stored value) is not a colour.
  auto finite = [](const Vec3& d) { return std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]); };
  for (std::size_t i = 0; i + 2 < stored.size(); i += 3) {
    const Vec3 d = display(stored, i);
    if (finite(d)) outside_ += d[0] < 0.0 || d[1] < 0.0 || d[2] < 0.0 ? 1 : 0;
  }
  pixels_ += static_cast<std::int64_t>(stored.size() / 3);
  if (!weights_) return;
  std::span<const float> shown = stored;
  if (adjustment_) {
    const std::size_t width = stored.size() / 3;
    luminance_.resize(width);
    adjusted_luminance_.resize(width);
    adjusted_.resize(stored.size());
    detail::row_luminance(stored, file_weights_, luminance_);
    adjustment_->apply(static_cast<double>(row.y), stored, luminance_, adjusted_, adjusted_luminance_);
    shown = adjusted_;
  }
  const Vec3& w = *weights_;
  for (std::size_t i = 0; i + 2 < shown.size(); i += 3) {
    const Vec3 d = display(shown, i);
    if (!finite(d) || inside_display(d))
      continue;
    const double y = w[0] * d[0] + w[1] * d[1] + w[2] * d[2];
    desaturated_ += y > 0.0 && y <= 1.0 ? 1 : 0;
  }
}

std::vector<std::pair<std::string, double>> GamutCounter::report_fields() const {
  auto fraction = [this](std::int64_t count) {
    return pixels_ > 0 ? static_cast<double>(count) / static_cast<double>(pixels_) : 0.0;
  };
  std::vector<std::pair<std::string, double>> fields{{"out_of_gamut_pixels", static_cast<double>(outside_)},
                                                     {"out_of_gamut_fraction", fraction(outside_)}};
  if (weights_) {
    fields.emplace_back("desaturated_pixels", static_cast<double>(desaturated_));
    fields.emplace_back("desaturated_fraction", fraction(desaturated_));
  }
  return fields;
}

}  // namespace wardtone
