// SPDX-License-Identifier: MIT
#include "pipeline/zero_border.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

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
  const std::int64_t first = std::max<std::int64_t>(data_.x, 0);
  const std::int64_t last = std::min(static_cast<std::int64_t>(luminance.size()), data_.x + data_.width);
  if (first >= last) return;
  const auto at = [&](std::int64_t x) { return luminance[static_cast<std::size_t>(x)]; };
  // The outside first: one pixel there that is not 0 rules the warning out
  // for good, and then nothing else is counted. Most pictures stop at the
  // first row, so the check costs the statistics pass nothing.
  const std::int64_t inside_begin = std::clamp(begin, first, last), inside_end = std::clamp(end, inside_begin, last);
  for (const auto& [from, to] : {std::pair{first, inside_begin}, std::pair{inside_end, last}}) {
    outside_ += to - from;
    for (std::int64_t x = from; x < to; ++x)
      if (at(x) != 0.0) {
        ++outside_not_zero_;
        return;
      }
  }
  for (std::int64_t x = inside_begin; x < inside_end; ++x) {
    if (!(at(x) > 0.0)) continue;
    ++inside_lit_;
    lit_.x0 = std::min(lit_.x0, x);
    lit_.x1 = std::max(lit_.x1, x + 1);
    lit_.y0 = std::min(lit_.y0, y);
    lit_.y1 = std::max(lit_.y1, y + 1);
  }
}

void ZeroBorder::merge(const ZeroBorder& other) {
  outside_ += other.outside_;
  outside_not_zero_ += other.outside_not_zero_;
  inside_lit_ += other.inside_lit_;
  lit_.x0 = std::min(lit_.x0, other.lit_.x0);
  lit_.x1 = std::max(lit_.x1, other.lit_.x1);
  lit_.y0 = std::min(lit_.y0, other.lit_.y0);
  lit_.y1 = std::max(lit_.y1, other.lit_.y1);
}

std::optional<std::string> ZeroBorder::warning() const {
  if (outside_ == 0 || outside_not_zero_ > 0 || inside_lit_ == 0) return std::nullopt;
  // A circle smaller than the frame is cropped to its square first (the
  // view's circle is the frame's inscribed one): the square around the lit
  // pixels, when it fits.
  const std::int64_t side = std::max(lit_.x1 - lit_.x0, lit_.y1 - lit_.y0);
  std::string crop;
  if (side < std::min(width_, height_) || (side <= std::min(width_, height_) && width_ != height_)) {
    const std::int64_t x = std::clamp<std::int64_t>((lit_.x0 + lit_.x1 - side) / 2, 0, width_ - side);
    const std::int64_t y = std::clamp<std::int64_t>((lit_.y0 + lit_.y1 - side) / 2, 0, height_ - side);
    crop = fmt::format("--crop {},{},{},{} ", x, y, side, side);
  }
  return fmt::format(
      "the {} pixels outside the circle inscribed in the {}x{} frame are all exactly 0, as around a fisheye "
      "photograph's image circle, and the statistics count them; if it is one, declare its view: for a 180 "
      "degree lens {}--view \"-vta -vh 180 -vv 180\"",
      outside_, width_, height_, crop);
}

}  // namespace wardtone::detail
