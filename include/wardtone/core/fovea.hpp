// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/view.hpp"

namespace wardtone {

struct FixationPoint {
  // Display pixel coordinates, origin top-left; whole numbers are pixel
  // centres, so (0, 0) is the top-left pixel.
  double x = 0.0, y = 0.0;
};

// The pixels whose viewing ray lies within fovea_degrees / 2 of the ray
// through any of the fixation points: "how well a person would see while
// looking at this point". Built once, row span by row span, walking out from
// each fixation point, so its cost follows the disc and not the picture.
class FovealArea : public AreaOfInterest {
 public:
  FovealArea(const View& view, std::int64_t width, std::int64_t height, const std::vector<FixationPoint>& points,
             double fovea_degrees);

  bool contains(std::int64_t x, std::int64_t y) const override;
  // Smallest rectangle holding every disc; empty (width 0) when no pixel is in one.
  Region bounds() const { return bounds_; }
  std::int64_t pixel_count() const;

 private:
  // Per row, the [begin, end) spans of the discs, merged.
  std::map<std::int64_t, std::vector<std::pair<std::int64_t, std::int64_t>>> spans_;
  Region bounds_;
};

// A fisheye picture's image circle: the pixels that have a viewing ray.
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
