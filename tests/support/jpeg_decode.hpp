// SPDX-License-Identifier: MIT
#pragma once

// A JPEG reader for tests, independent of the writer: libjpeg's read API,
// RGB output, with the COM markers and the stored sampling factors, so that
// a test can check what the file says as well as what it shows.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace wardtone::test {

struct DecodedJpeg {
  int width = 0;
  int height = 0;
  int components = 0;        // in the file: 3 for YCbCr, 1 for grey
  int jpeg_color_space = 0;  // J_COLOR_SPACE as stored: 3 is JCS_YCbCr
  bool jfif = false;         // a JFIF APP0 marker was read
  bool progressive = false;
  std::vector<int> h_sampling;  // per component, as stored
  std::vector<int> v_sampling;
  std::vector<std::string> comments;  // COM marker payloads in file order

  // Row-major RGB samples after libjpeg's colour conversion.
  std::vector<std::uint8_t> samples;

  std::uint8_t sample(int x, int y, int channel) const {
    return samples[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3 +
                   static_cast<std::size_t>(channel)];
  }
  // All COM payloads joined, for a comment the writer split across markers.
  std::string comment() const;
};

// Throws std::runtime_error when the file cannot be read or is not a valid JPEG.
DecodedJpeg decode_jpeg(const std::filesystem::path& path);
DecodedJpeg decode_jpeg(std::span<const std::uint8_t> bytes);

}  // namespace wardtone::test
