// SPDX-License-Identifier: MIT
#include "wardtone/core/fovea.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace wardtone {
namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

FovealArea::FovealArea(const View& view, std::int64_t width, std::int64_t height,
                       const std::vector<FixationPoint>& points, double fovea_degrees) {
  if (!(fovea_degrees > 0.0 && fovea_degrees <= max_fovea_degrees))
    throw std::invalid_argument("the fovea's diameter must lie in (0, 180] degrees");
  const double cos_half_angle = std::cos(fovea_degrees / 2.0 * std::numbers::pi / 180.0);
  std::int64_t x0 = width, y0 = height, x1 = 0, y1 = 0;
  for (const FixationPoint& point : points) {
    if (!fixation_inside(point, width, height)) throw std::invalid_argument("fixation point outside the picture");
    auto centre = view_ray(view, width, height, point.x, point.y);
    if (!centre) throw std::invalid_argument("fixation point outside the fisheye's image circle");
    auto inside = [&](std::int64_t x, std::int64_t y) {
      if (x < 0 || x >= width) return false;
      auto ray = view_ray(view, width, height, static_cast<double>(x), static_cast<double>(y));
      return ray && dot(*ray, *centre) >= cos_half_angle;
    };
    // Rows above and below the point; in each, the disc's pixels are one
    // span (the disc is convex on the picture), found from a seed near the
    // span of the row before.
    // The pixel the point lies in (lround would take -0.5 to pixel -1).
    const std::int64_t start_row = fixation_pixel(point.y);
    const std::int64_t start_column = fixation_pixel(point.x);
    for (int direction : {-1, +1}) {
      std::int64_t seed = start_column;
      std::int64_t previous_begin = start_column, previous_end = start_column + 1;
      for (std::int64_t y = direction < 0 ? start_row : start_row + 1; y >= 0 && y < height; y += direction) {
        std::int64_t found = -1;
        if (inside(seed, y)) {
          found = seed;
        } else {
          for (std::int64_t x = previous_begin; x < previous_end && found < 0; ++x)
            if (inside(x, y)) found = x;
        }
        if (found < 0) break;
        std::int64_t begin = found, end = found + 1;
        while (inside(begin - 1, y)) --begin;
        while (inside(end, y)) ++end;
        auto& row = spans_[y];
        row.emplace_back(begin, end);
        x0 = std::min(x0, begin);
        x1 = std::max(x1, end);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y + 1);
        previous_begin = begin;
        previous_end = end;
        seed = (begin + end) / 2;
      }
    }
    // A fovea narrower than a pixel still looks at the pixel it is in.
    if (!spans_.contains(start_row) && start_row >= 0 && start_row < height && start_column >= 0 &&
        start_column < width) {
      spans_[start_row].emplace_back(start_column, start_column + 1);
      x0 = std::min(x0, start_column);
      x1 = std::max(x1, start_column + 1);
      y0 = std::min(y0, start_row);
      y1 = std::max(y1, start_row + 1);
    }
  }
  for (auto& [row, spans] : spans_) {
    std::sort(spans.begin(), spans.end());
    std::vector<std::pair<std::int64_t, std::int64_t>> merged;
    for (const auto& span : spans) {
      if (!merged.empty() && span.first <= merged.back().second)
        merged.back().second = std::max(merged.back().second, span.second);
      else
        merged.push_back(span);
    }
    spans = std::move(merged);
  }
  bounds_ = x1 > x0 ? Region{x0, y0, x1 - x0, y1 - y0} : Region{0, 0, 0, 0};
}

bool FovealArea::contains(std::int64_t x, std::int64_t y) const {
  auto row = spans_.find(y);
  if (row == spans_.end()) return false;
  for (const auto& [begin, end] : row->second)
    if (x >= begin && x < end) return true;
  return false;
}

std::int64_t FovealArea::pixel_count() const {
  std::int64_t count = 0;
  for (const auto& [row, spans] : spans_)
    for (const auto& [begin, end] : spans) count += end - begin;
  return count;
}

bool ImageCircle::contains(std::int64_t x, std::int64_t y) const {
  return view_ray(view_, width_, height_, static_cast<double>(x), static_cast<double>(y)).has_value();
}

bool has_image_circle(const View& view) {
  return view.type == View::Type::angular_fisheye || view.type == View::Type::hemispherical_fisheye;
}

}  // namespace wardtone
