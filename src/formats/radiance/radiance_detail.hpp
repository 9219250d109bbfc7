// SPDX-License-Identifier: MIT
// Internals shared by the Radiance sources and their tests; not public API.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance::detail {

// Largest band of display rows held for the orders that cannot be read
// row by row (+Y and X-major): bounds memory whatever the picture size.
inline constexpr std::size_t default_band_bytes = std::size_t{64} << 20;

// Pictures wider or taller than this are refused before any allocation: old
// RLE can claim 2^24 pixels in 20 bytes, and one display row of such a
// picture is already 192 MiB of floats. No real picture comes near it.
inline constexpr std::int64_t max_dimension = std::int64_t{1} << 24;
inline constexpr std::int64_t max_pixels = std::int64_t{1} << 40;
// The most pixels one byte of pixel data may stand for. The densest new-RLE
// scanline (four runs of 128 per 128 pixels) holds 16 a byte, flat scanlines
// a quarter; only old-RLE repeat markers go further (12 bytes repeat a
// pixel 2^24 times), and no writer in use emits such runs, so a file that
// needs more is a decompression bomb: 196 KB claiming 268 Mpx.
inline constexpr std::int64_t max_pixels_per_byte = 64;

// The new-RLE widths (Radiance's MINELEN and MAXELEN).
inline constexpr std::int64_t min_rle_width = 8;
inline constexpr std::int64_t max_rle_width = 0x7fff;

// 2^(e - 136) as float (denormal below e = 10), 0 for e = 0; every
// (m + 0.5) * scale[e] is then exact in float.
inline constexpr std::array<float, 256> exponent_scale = [] {
  std::array<float, 256> table{};
  double scale = 0x1p-136;
  for (std::size_t e = 1; e < table.size(); ++e) {
    scale *= 2.0;
    table[e] = static_cast<float>(scale);
  }
  return table;
}();

inline void decode_pixel(const Rgbe& pixel, float* rgb) {
  const float scale = exponent_scale[pixel.e];
  rgb[0] = (static_cast<float>(pixel.r) + 0.5f) * scale;
  rgb[1] = (static_cast<float>(pixel.g) + 0.5f) * scale;
  rgb[2] = (static_cast<float>(pixel.b) + 0.5f) * scale;
}

// decode_pixel for `count` pixels with AVX2; only where simd::has_avx2().
void decode_rgbe_avx2(const Rgbe* pixels, float* rgb, std::size_t count);

// As the public decode_scanline, naming the scanline in its errors
// (index is 0-based, messages count from 1).
void decode_scanline(InputFile& input, std::span<Rgbe> pixels, std::int64_t index, std::int64_t count);

// The bytes of the new-RLE scanline of `width` pixels that `bytes` begins
// with, found from its run codes alone; 0 when it is of another encoding,
// is malformed (decode_scanline says how) or does not end within `bytes`.
std::size_t new_rle_scanline_bytes(std::span<const unsigned char> bytes, std::int64_t width);
// Whether `bytes` begin as a new-RLE scanline of `width` pixels: false for
// another encoding (or a length of another picture), and for fewer than 4.
bool starts_new_rle_scanline(std::span<const unsigned char> bytes, std::int64_t width);

// The most bytes a new-RLE scanline of `width` pixels takes without empty
// literals (no writer emits them): a literal of one before every byte.
constexpr std::size_t max_new_rle_scanline_bytes(std::int64_t width) {
  return 4 + 8 * static_cast<std::size_t>(width);
}

// The fewest bytes any encoding can spend on a scanline of `length` pixels:
// one literal pixel, then one old-RLE marker per base-256 digit of the rest.
std::uint64_t min_scanline_bytes(std::int64_t length);

// True for the orders whose file scanlines are display columns.
constexpr bool x_major(Order order) {
  return order == Order::plus_x_plus_y || order == Order::plus_x_minus_y || order == Order::minus_x_plus_y ||
         order == Order::minus_x_minus_y;
}

// Printable, one line, at most about `limit` characters: for quoting file
// bytes in error messages.
std::string quote(std::string_view text, std::size_t limit = 80);

// open_reader with an injectable band size, so tests can force several bands.
std::unique_ptr<ImageReader> open_reader(InputFile input, std::size_t band_bytes);

// The scanlines `reader` (one open_reader made) found by their run codes and
// decoded on every thread in its first pass: how tests see that path taken.
std::int64_t scanlines_found_by_their_codes(const ImageReader& reader);

}  // namespace wardtone::radiance::detail
