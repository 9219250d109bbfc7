// SPDX-License-Identifier: MIT
#include "pipeline/zero_border.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace wardtone::detail {

void ZeroBorder::add_row(std::int64_t y, std::span<const double> luminance) {
  const double w = static_cast<double>(width_), h = static_cast<double>(height_);
  const double radius = std::min(w, h) / 2.0;
  const double dy = static_cast<double>(y) + 0.5 - h / 2.0;
  // Pixel centres x + 0.5 within `half` of the middle lie in the circle.
  std::int64_t begin = 0, end = 0;
  if (dy * dy <= radius * radius) {
    const double half = std::sqrt(radius * radius - dy * dy);
    begin = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(w / 2.0 - half - 0.5)), 0, width_);
    end = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(w / 2.0 + half - 0.5)) + 1, begin, width_);
  }
  if (y < data_.y || y - data_.y >= data_.height) return;
  const auto size = std::min(static_cast<std::int64_t>(luminance.size()), data_.x + data_.width);
  for (std::int64_t x = std::max<std::int64_t>(data_.x, 0); x < size; ++x) {
    const double value = luminance[static_cast<std::size_t>(x)];
    if (x >= begin && x < end) {
      inside_lit_ += value > 0.0 ? 1 : 0;
    } else {
      ++outside_;
      outside_not_zero_ += value == 0.0 ? 0 : 1;
    }
  }
}

void ZeroBorder::merge(const ZeroBorder& other) {
  outside_ += other.outside_;
  outside_not_zero_ += other.outside_not_zero_;
  inside_lit_ += other.inside_lit_;
}

std::optional<std::string> ZeroBorder::warning() const {
  if (outside_ == 0 || outside_not_zero_ > 0 || inside_lit_ == 0) return std::nullopt;
  return fmt::format(
      "the {} pixels outside the circle inscribed in the {}x{} frame are all exactly 0, as around a fisheye "
      "photograph's image circle, and the statistics count them; if it is one, declare its view, as "
      "--view \"-vta -vh 180 -vv 180\" does for a 180 degree circle that fills the frame",
      outside_, width_, height_);
}

}  // namespace wardtone::detail
