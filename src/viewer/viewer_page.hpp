// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include "viewer/viewer_picture.hpp"
#include "wardtone/convert.hpp"
#include "wardtone/pipeline/mapping.hpp"

namespace wardtone::detail {

// The interactive viewer: one HTML file that holds its scripts, its style
// and the picture, and loads nothing (its Content-Security-Policy allows
// inline code and data: URLs only). The page re-maps the picture itself
// from the mapping's matrices and the settings it starts from, with the
// same formulas as the library (src/viewer/web/viewer_math.js).
std::string viewer_page(const ConvertRequest& request, const Mapping& mapping, const ViewerPicture& picture);

}  // namespace wardtone::detail
