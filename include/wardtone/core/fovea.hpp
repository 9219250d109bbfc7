// SPDX-License-Identifier: MIT
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/view.hpp"

namespace wardtone {

struct FixationPoint {
  /// Display pixel coordinates, origin top-left; whole numbers are pixel
  /// centres, so (0, 0) is the top-left pixel. Pixel (i, j) covers
  /// [i - 0.5, i + 0.5) x [j - 0.5, j + 0.5), so a point of a W x H picture
  /// lies in [-0.5, W - 0.5) x [-0.5, H - 0.5) (fixation_inside).
  double x = 0.0, y = 0.0;
};

/// The most fixation points one mapping takes. Each has its own statistic
/// in the pass (its own Lwa for the report and the page), about 0.5 MiB per
/// thread (1.5 MiB with the median's second pass), so a long list would
/// cost memory, not precision; 64 is far more than a gaze study's fixations
/// on one picture.
inline constexpr std::size_t max_fixation_points = 64;

/// The largest foveal diameter, degrees: a disc of 180 degrees is already a
/// hemisphere of directions.
inline constexpr double max_fovea_degrees = 180.0;

/// Whether `point` lies on the W x H picture (see FixationPoint); false for NaN.
inline bool fixation_inside(const FixationPoint& point, std::int64_t width, std::int64_t height) {
  return point.x >= -0.5 && point.x < static_cast<double>(width) - 0.5 && point.y >= -0.5 &&
         point.y < static_cast<double>(height) - 0.5;
}

/// The pixel a point lies in: floor(x + 0.5), so that -0.5 is pixel 0.
inline std::int64_t fixation_pixel(double coordinate) {
  return static_cast<std::int64_t>(std::floor(coordinate + 0.5));
}

/// The pixels whose viewing ray lies within fovea_degrees / 2 of the ray
/// through any of the fixation points: "how well a person would see while
/// looking at this point". Points must lie on the picture (fixation_inside;
/// std::invalid_argument otherwise) and fovea_degrees in (0, 180]. Built once, row span by row span, walking out from
/// each fixation point, so its cost follows the disc and not the picture.
class FovealArea : public AreaOfInterest {
 public:
  FovealArea(const View& view, std::int64_t width, std::int64_t height, const std::vector<FixationPoint>& points,
             double fovea_degrees);

  bool contains(std::int64_t x, std::int64_t y) const override;
  /// Smallest rectangle holding every disc; empty (width 0) when no pixel is in one.
  Region bounds() const { return bounds_; }
  std::int64_t pixel_count() const;

 private:
  /// Per row, the [begin, end) spans of the discs, merged.
  std::map<std::int64_t, std::vector<std::pair<std::int64_t, std::int64_t>>> spans_;
  Region bounds_;
};

/// A fisheye picture's image circle: the pixels that have a viewing ray.
class ImageCircle : public AreaOfInterest {
 public:
  ImageCircle(const View& view, std::int64_t width, std::int64_t height)
      : view_(view), width_(width), height_(height) {}
  bool contains(std::int64_t x, std::int64_t y) const override;

 private:
  View view_;
  std::int64_t width_, height_;
};

bool has_image_circle(const View& view);

}  // namespace wardtone
