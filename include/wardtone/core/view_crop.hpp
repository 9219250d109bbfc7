// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// A view after a crop, and a view written back as Radiance options, so
/// that a reduced picture's VIEW still gives every pixel its own ray.

#include <cstdint>
#include <optional>
#include <string>

#include "wardtone/core/region.hpp"
#include "wardtone/core/view.hpp"

namespace wardtone {

/// The view of the part `crop` of a width x height picture seen through
/// `view`: every pixel of the part keeps the ray it had (view_ray), so the
/// field narrows and the centre shifts (-vs, -vl), as Radiance's rpiece
/// gives each tile its own view. nullopt for fisheye views: their image
/// circle is the ellipse inscribed in the frame (view_ray), which no view
/// of a smaller frame can place off its centre; and for a crop whose shift
/// would pass max_view_shift.
std::optional<View> cropped_view(const View& view, std::int64_t width, std::int64_t height, const Region& crop);

/// "-vtv -vh 40 -vv 27.3 -vs 0 -vl 0": options that parse_radiance_view
/// reads back as `view`, numbers written to round-trip exactly.
std::string radiance_view_options(const View& view);

}  // namespace wardtone
