// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wardtone/core/color.hpp"

namespace wardtone {

/// The camera of a picture, as far as visual angles go: Radiance's view types
/// and their field of view. Only directions relative to the view matter here,
/// so the view is canonical: looking along +z, right is +x, up is +y.
struct View {
  enum class Type { perspective, parallel, angular_fisheye, hemispherical_fisheye, planisphere, cylindrical };
  Type type = Type::perspective;
  double horizontal_degrees = 45.0;
  double vertical_degrees = 45.0;
  double shift = 0.0;  ///< -vs, in picture widths
  double lift = 0.0;   ///< -vl, in picture heights
};

/// Radiance's default when a picture says nothing: pcond assumes a 40 degree
/// horizontal perspective view; the vertical angle follows the aspect ratio.
View default_view(std::int64_t width, std::int64_t height, double pixel_aspect = 1.0);

/// Radiance's own defaults for what a VIEW line leaves out: a 45 x 45 degree
/// perspective view, unshifted.
View radiance_default_view();

/// The most a view may be shifted or lifted (-vs, -vl), in picture widths and
/// heights: a tiled rendering's pieces lie a few widths off centre, 1000 is
/// far beyond any of them and keeps every ray finite.
inline constexpr double max_view_shift = 1000.0;

/// Reads the options of a VIEW= header value ("-vtv -vh 45 -vv 30 ..."); later
/// options override earlier ones, as in Radiance. Unknown options are skipped.
/// Options it lacks keep the values of `base`. A value that is not a number,
/// or that the final view type cannot use, is ignored (the option keeps the
/// value of `base`), and when `problems` is given a line saying so is added
/// to it. The limits are Radiance's setview() ones: angles above 0 and, for
/// -vtv below 180 degrees, -vtc 360 by 180, -vta 360, -vth 180, -vts below
/// 360; a parallel view's (-vtl) sizes above 0 and finite; shifts and lifts
/// within +-max_view_shift. NaN and infinities never pass.
View parse_radiance_view(const std::string& options, const View& base,
                         std::vector<std::string>* problems = nullptr);

/// The unit direction of the ray through display pixel (x, y) (pixel centres,
/// origin top-left), or nullopt outside a fisheye's image circle.
std::optional<Vec3> view_ray(const View& view, std::int64_t width, std::int64_t height, double x, double y);

std::string to_string(View::Type type);

}  // namespace wardtone
