// SPDX-License-Identifier: MIT
#include "support/picture_bytes.hpp"

#include <fmt/format.h>

#include <cstring>

namespace wardtone::testing {

std::string flat_radiance(int width, int height, const std::string& pixel, const std::string& extra_header) {
  std::string bytes =
      fmt::format("#?RADIANCE\n{}FORMAT=32-bit_rle_rgbe\n\n-Y {} +X {}\n", extra_header, height, width);
  for (int i = 0; i < width * height; ++i) bytes.append(pixel);
  return bytes;
}

std::string grey_radiance(int width, int height, int mantissa, int exponent) {
  const char pixel[4] = {static_cast<char>(mantissa), static_cast<char>(mantissa), static_cast<char>(mantissa),
                         static_cast<char>(exponent)};
  return flat_radiance(width, height, std::string(pixel, 4));
}

std::string grey_pfm(const std::vector<float>& values, int width, int height) {
  std::string bytes = fmt::format("Pf\n{} {}\n-1.0\n", width, height);
  for (float value : values) {
    char raw[4];
    std::memcpy(raw, &value, 4);
    bytes.append(raw, 4);
  }
  return bytes;
}

}  // namespace wardtone::testing
