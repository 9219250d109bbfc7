// SPDX-License-Identifier: MIT
// In-memory Radiance pictures for tests, written with the library's own
// encode_rgbe / encode_scanline so that there is one RLE encoder.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wardtone/formats/image.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone::radiance {

// For EXPECT_EQ on pixels; here, beside the type, so that lookup finds them.
inline bool operator==(const Rgbe& a, const Rgbe& b) { return a.r == b.r && a.g == b.g && a.b == b.b && a.e == b.e; }
inline void PrintTo(const Rgbe& p, std::ostream* os) {
  *os << '(' << int{p.r} << ',' << int{p.g} << ',' << int{p.b} << ',' << int{p.e} << ')';
}

}  // namespace wardtone::radiance

namespace wardtone::testing {

// Pictures in display order: rows top to bottom, pixels left to right.
struct RgbeImage {
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::vector<radiance::Rgbe> pixels;

  RgbeImage(std::int64_t w, std::int64_t h) : width(w), height(h), pixels(static_cast<std::size_t>(w * h)) {}
  radiance::Rgbe& at(std::int64_t column, std::int64_t row) {
    return pixels[static_cast<std::size_t>(row * width + column)];
  }
  const radiance::Rgbe& at(std::int64_t column, std::int64_t row) const {
    return pixels[static_cast<std::size_t>(row * width + column)];
  }
};

struct FloatImage {
  std::int64_t width = 0;
  std::int64_t height = 0;
  std::vector<float> rgb;

  FloatImage(std::int64_t w, std::int64_t h) : width(w), height(h), rgb(static_cast<std::size_t>(w * h * 3)) {}
  float* at(std::int64_t column, std::int64_t row) {
    return &rgb[static_cast<std::size_t>((row * width + column) * 3)];
  }
  const float* at(std::int64_t column, std::int64_t row) const {
    return &rgb[static_cast<std::size_t>((row * width + column) * 3)];
  }
};

struct RadianceFileOptions {
  radiance::Order order = radiance::Order::minus_y_plus_x;
  // Encodings of the file's scanlines in turn, cycling. Empty: new RLE where
  // the scanline length allows it, flat otherwise.
  std::vector<radiance::ScanlineEncoding> encodings;
  std::string signature = "#?RADIANCE";  // empty: no signature line
  std::vector<std::string> header_lines = {"FORMAT=32-bit_rle_rgbe"};
  std::optional<std::string> resolution_line;  // replaces the one the order implies
};

// "-Y 7 +X 11" and its relatives; width and height are display sizes.
std::string resolution_line(radiance::Order order, std::int64_t width, std::int64_t height);

// Display (column, row) of the pixel at `position` in file scanline
// `scanline`, worked out from Radiance's coordinates (X right, Y up).
std::pair<std::int64_t, std::int64_t> display_pixel(radiance::Order order, std::int64_t width, std::int64_t height,
                                                    std::int64_t scanline, std::int64_t position);

std::vector<std::uint8_t> radiance_file(const RgbeImage& image, const RadianceFileOptions& options = {});
// Encodes with encode_rgbe first.
std::vector<std::uint8_t> radiance_file(const FloatImage& image, const RadianceFileOptions& options = {});

std::vector<std::uint8_t> bytes_of(std::string_view text);
void append(std::vector<std::uint8_t>& bytes, std::string_view text);

// The bytes must outlive the InputFile.
InputFile memory_input(const std::vector<std::uint8_t>& bytes, std::string name = "memory.hdr");

// Every row of the reader, in display order.
FloatImage read_all(ImageReader& reader);

// (mantissa + 0.5) * 2^(exponent - 136) in double, independent of the library.
double reference_decode(std::uint8_t mantissa, std::uint8_t exponent);

}  // namespace wardtone::testing
