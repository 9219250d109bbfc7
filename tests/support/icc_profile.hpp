// SPDX-License-Identifier: MIT
#pragma once

// Monitor profiles for the tests, made with Little CMS itself: a matrix and
// one curve on every channel, as a measured display's profile would be.

#include <string>

#include "wardtone/core/color.hpp"

namespace wardtone::testing {

// `primaries` and white with the pure gamma `gamma` on every channel, and a
// luminance tag of `luminance` cd/m² when it is above 0. The profile's bytes.
std::string rgb_icc_profile(const Primaries& primaries, double gamma, double luminance = 0.0);

}  // namespace wardtone::testing
