// SPDX-License-Identifier: MIT
#include "wardtone/core/view_crop.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "wardtone/core/fovea.hpp"

namespace wardtone {
namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }
double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// view_ray places a pixel at u (or v) times the frame's size on the image
// plane; the size is this function of the angle, for each view type and
// axis. A crop scales the size by the share of the frame it keeps.
double plane_size(View::Type type, bool vertical, double angle_degrees) {
  const double a = radians(angle_degrees);
  switch (type) {
    case View::Type::perspective: return std::tan(a / 2.0);
    case View::Type::planisphere: return std::tan(a / 4.0);
    case View::Type::cylindrical: return vertical ? std::tan(a / 2.0) : a;
    case View::Type::parallel:
    case View::Type::angular_fisheye: return a;
    case View::Type::hemispherical_fisheye: return std::sin(a / 2.0);
  }
  return a;
}

double angle_of_size(View::Type type, bool vertical, double size) {
  switch (type) {
    case View::Type::perspective: return degrees(2.0 * std::atan(size));
    case View::Type::planisphere: return degrees(4.0 * std::atan(size));
    case View::Type::cylindrical: return vertical ? degrees(2.0 * std::atan(size)) : degrees(size);
    case View::Type::parallel:
    case View::Type::angular_fisheye: return degrees(size);
    case View::Type::hemispherical_fisheye: return degrees(2.0 * std::asin(size));
  }
  return degrees(size);
}

char type_letter(View::Type type) {
  switch (type) {
    case View::Type::perspective: return 'v';
    case View::Type::parallel: return 'l';
    case View::Type::angular_fisheye: return 'a';
    case View::Type::hemispherical_fisheye: return 'h';
    case View::Type::planisphere: return 's';
    case View::Type::cylindrical: return 'c';
  }
  return 'v';
}

}  // namespace

std::optional<View> cropped_view(const View& view, std::int64_t width, std::int64_t height, const Region& crop) {
  if (has_image_circle(view)) return std::nullopt;
  const double w = static_cast<double>(width), h = static_cast<double>(height);
  const double cw = static_cast<double>(crop.width), ch = static_cast<double>(crop.height);
  View part = view;
  part.horizontal_degrees =
      angle_of_size(view.type, false, plane_size(view.type, false, view.horizontal_degrees) * cw / w);
  part.vertical_degrees = angle_of_size(view.type, true, plane_size(view.type, true, view.vertical_degrees) * ch / h);
  // u' = u * W / w' for the same pixel (u as in view_ray), solved for -vs;
  // v likewise, with rows counted downwards.
  part.shift = (static_cast<double>(crop.x) + (view.shift - 0.5) * w) / cw + 0.5;
  part.lift = ((view.lift + 0.5) * h - static_cast<double>(crop.y)) / ch - 0.5;
  if (!(std::abs(part.shift) <= max_view_shift && std::abs(part.lift) <= max_view_shift)) return std::nullopt;
  return part;
}

std::string radiance_view_options(const View& view) {
  return fmt::format("-vt{} -vh {} -vv {} -vs {} -vl {}", type_letter(view.type), view.horizontal_degrees,
                     view.vertical_degrees, view.shift, view.lift);
}

}  // namespace wardtone
