// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/data_mask.hpp"

#include <algorithm>
#include <cmath>

#include "wardtone/core/fovea.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone {
namespace {

// The span of row y inside the image circle. The circle's part of a row is
// an interval centred on the view's axis (u = 0 in view_ray), so the pixel
// nearest the axis is inside when any is, and the edges are found by
// bisection: a few view_ray calls a row instead of one a pixel.
std::pair<std::int64_t, std::int64_t> circle_span(const ImageCircle& circle, const View& view, std::int64_t width,
                                                  std::int64_t y) {
  const double axis = (0.5 - view.shift) * static_cast<double>(width) - 0.5;
  const auto centre = static_cast<std::int64_t>(std::clamp(std::round(axis), 0.0, static_cast<double>(width - 1)));
  if (!circle.contains(centre, y)) return {0, 0};
  std::int64_t inside = centre, outside = -1;  // the left edge lies between
  while (inside - outside > 1) {
    const std::int64_t middle = outside + (inside - outside) / 2;
    (circle.contains(middle, y) ? inside : outside) = middle;
  }
  const std::int64_t begin = inside;
  inside = centre;
  outside = width;
  while (outside - inside > 1) {
    const std::int64_t middle = inside + (outside - inside) / 2;
    (circle.contains(middle, y) ? inside : outside) = middle;
  }
  return {begin, inside + 1};
}

}  // namespace

DataMask::DataMask(const ImageInfo& info, const View& view) {
  const Region window = info.data_window.value_or(Region{0, 0, info.width, info.height});
  whole_ = !info.data_window || (window.x <= 0 && window.y <= 0 && window.x + window.width >= info.width &&
                                 window.y + window.height >= info.height);
  const bool circle = has_image_circle(view);
  whole_ = whole_ && !circle;
  const ImageCircle image_circle(view, info.width, info.height);
  rows_.resize(static_cast<std::size_t>(std::max<std::int64_t>(info.height, 0)));
  for (std::int64_t y = 0; y < info.height; ++y) {
    std::pair<std::int64_t, std::int64_t> span{0, info.width};
    if (y < window.y || y >= window.y + window.height) {
      span = {0, 0};
    } else {
      span = {std::max<std::int64_t>(window.x, 0), std::min(window.x + window.width, info.width)};
      if (circle) {
        const auto [begin, end] = circle_span(image_circle, view, info.width, y);
        span = {std::max(span.first, begin), std::min(span.second, end)};
      }
    }
    if (span.second <= span.first) span = {0, 0};
    rows_[static_cast<std::size_t>(y)] = span;
  }
}

DataMask::DataMask(const Mapping& mapping) : DataMask(mapping.info, mapping.view) {}

std::int64_t DataMask::pixel_count() const {
  std::int64_t count = 0;
  for (const auto& [begin, end] : rows_) count += end - begin;
  return count;
}

}  // namespace wardtone
