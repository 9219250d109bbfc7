// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/adaptation_area.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "wardtone/core/errors.hpp"

namespace wardtone {
namespace {

// start + length, saturating at INT64_MAX: a requested region may hold any
// int64_t, and its end must not overflow.
std::int64_t span_end(std::int64_t start, std::int64_t length) {
  if (length <= 0) return start;
  return start > std::numeric_limits<std::int64_t>::max() - length ? std::numeric_limits<std::int64_t>::max()
                                                                    : start + length;
}

Region intersect(const Region& a, const Region& b) {
  std::int64_t x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  std::int64_t x1 = std::min(span_end(a.x, a.width), span_end(b.x, b.width));
  std::int64_t y1 = std::min(span_end(a.y, a.height), span_end(b.y, b.height));
  if (x1 <= x0 || y1 <= y0) return Region{0, 0, 0, 0};
  return Region{x0, y0, x1 - x0, y1 - y0};
}

// Both areas must hold a pixel for it to count.
class BothAreas : public AreaOfInterest {
 public:
  BothAreas(std::shared_ptr<const AreaOfInterest> first, std::shared_ptr<const AreaOfInterest> second)
      : first_(std::move(first)), second_(std::move(second)) {}
  bool contains(std::int64_t x, std::int64_t y) const override {
    return first_->contains(x, y) && second_->contains(x, y);
  }

 private:
  std::shared_ptr<const AreaOfInterest> first_, second_;
};

}  // namespace

View picture_view(const ImageInfo& info, const Gaze& gaze) {
  if (gaze.field_of_view) {
    View view = default_view(info.width, info.height, info.pixel_aspect);
    view.horizontal_degrees = gaze.field_of_view->first;
    if (gaze.field_of_view->second) {
      view.vertical_degrees = *gaze.field_of_view->second;
    } else {
      double ratio = static_cast<double>(info.height) * info.pixel_aspect / static_cast<double>(info.width);
      view.vertical_degrees =
          2.0 * std::atan(std::tan(view.horizontal_degrees * std::numbers::pi / 360.0) * ratio) * 180.0 /
          std::numbers::pi;
    }
    return view;
  }
  // Unusable values fall back to Radiance's defaults; the reader has said
  // which (ImageInfo::warnings).
  if (!info.view.empty()) return parse_radiance_view(info.view, radiance_default_view());
  return default_view(info.width, info.height, info.pixel_aspect);
}

ResolvedArea resolve_adaptation_area(const AdaptationSettings& requested, const ImageInfo& info, const Gaze& gaze) {
  ResolvedArea resolved;
  resolved.adaptation = requested;
  resolved.view = picture_view(info, gaze);
  const Region whole{0, 0, info.width, info.height};
  Region area = requested.region.value_or(whole);
  if (info.data_window) area = intersect(area, *info.data_window);

  std::shared_ptr<const AreaOfInterest> shape = requested.area;
  if (has_image_circle(resolved.view)) {
    auto circle = std::make_shared<ImageCircle>(resolved.view, info.width, info.height);
    shape = shape ? std::make_shared<BothAreas>(shape, circle) : std::shared_ptr<const AreaOfInterest>(circle);
  }
  if (!gaze.fixations.empty()) {
    if (resolved.view.type == View::Type::parallel)
      throw InvalidSetting("", "--fixation: a parallel view (-vtl) has no visual angles; give --fov H[,V]");
    try {
      resolved.fovea =
          std::make_shared<FovealArea>(resolved.view, info.width, info.height, gaze.fixations, gaze.fovea_degrees);
    } catch (const std::invalid_argument& error) {
      throw InvalidSetting("", fmt::format("--fixation: {} ({}x{}, {} view)", error.what(), info.width, info.height,
                                           to_string(resolved.view.type)));
    }
    area = intersect(area, resolved.fovea->bounds());
    shape = shape ? std::make_shared<BothAreas>(shape, resolved.fovea)
                  : std::shared_ptr<const AreaOfInterest>(resolved.fovea);
  }
  if (area.width == 0 || area.height == 0)
    throw InvalidSetting("", "the adaptation area holds no pixel of the picture's data");
  resolved.adaptation.region = area;
  resolved.adaptation.area = shape;
  return resolved;
}

}  // namespace wardtone
