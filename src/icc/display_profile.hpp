// SPDX-License-Identifier: MIT
#pragma once

// ICC profiles of the displays wardtone encodes for, made by Little CMS, so
// that JPEG, 8-bit PNG and any reader without CICP see wide-gamut codes in
// their own primaries.

#include <cstdint>
#include <vector>

#include "wardtone/core/display.hpp"

namespace wardtone::icc {

// A matrix/curve RGB profile (ICC v4) of the display's primaries, white and
// curve. Empty for PQ and HLG, which a matrix/curve profile cannot hold
// (their containers say CICP instead). A measured display's own profile
// (DisplayEncoding::icc_profile) as it is. Throws std::runtime_error when Little
// CMS cannot make one (unusable primaries).
std::vector<std::uint8_t> display_profile(const DisplayEncoding& encoding);

}  // namespace wardtone::icc
