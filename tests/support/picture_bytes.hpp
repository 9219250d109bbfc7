// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

namespace wardtone::testing {

// Small pictures as file bytes, written by hand so that the command-line
// tests do not depend on the writers they check.

// A flat-RGBE Radiance picture whose every pixel is the 4 bytes `pixel`.
std::string flat_radiance(int width, int height, const std::string& pixel, const std::string& extra_header = "");

// A grey flat-RGBE picture, every pixel (m, m, m, e).
std::string grey_radiance(int width, int height, int mantissa, int exponent);

// A little-endian grey PFM; `values` in file order (bottom row first).
std::string grey_pfm(const std::vector<float>& values, int width, int height);

}  // namespace wardtone::testing
