// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone::radiance {

/// The eight resolution-line orders. The first axis named is the slow one.
enum class Order {
  minus_y_plus_x,   ///< "-Y N +X M": the standard, top to bottom, left to right
  minus_y_minus_x,  ///< "-Y N -X M"
  plus_y_plus_x,    ///< "+Y N +X M"
  plus_y_minus_x,   ///< "+Y N -X M"
  plus_x_plus_y,    ///< "+X M +Y N"
  plus_x_minus_y,   ///< "+X M -Y N"
  minus_x_plus_y,   ///< "-X M +Y N"
  minus_x_minus_y,  ///< "-X M -Y N"
};

enum class ScanlineEncoding { new_rle, old_rle, flat };

/// One RGBE/XYZE pixel as stored.
struct Rgbe {
  std::uint8_t r = 0, g = 0, b = 0, e = 0;
};

/// (mantissa + 0.5) * 2^(exponent - 136), zero when the exponent byte is 0.
void decode_rgbe(std::span<const Rgbe> pixels, std::span<float> rgb);
/// Radiance's setcolr: truncating mantissas, so that the +0.5 decode is unbiased.
Rgbe encode_rgbe(float r, float g, float b);

/// Appends one scanline of `pixels` to `out` in the given encoding. new_rle
/// needs a width of 8..32767; the others take any width.
void encode_scanline(std::span<const Rgbe> pixels, ScanlineEncoding encoding, std::vector<std::uint8_t>& out);

/// Reads one scanline of pixels.size() pixels in whichever encoding the next
/// bytes use (Radiance's freadcolrs rules). Throws CorruptInput on a run past
/// the end of the line, a length mismatch or a truncated file.
void decode_scanline(InputFile& input, std::span<Rgbe> pixels);

/// The header facts a reader needs (ImageInfo is filled from them).
struct Header {
  bool xyze = false;
  Order order = Order::minus_y_plus_x;
  std::int64_t width = 0;   ///< display columns
  std::int64_t height = 0;  ///< display rows
  std::uint64_t data_offset = 0;  ///< first byte after the resolution line
  ImageInfo info;
};

/// Parses the header and resolution line, validating them against the file
/// size before anything is allocated for pixels.
Header read_header(InputFile& input);

std::unique_ptr<ImageReader> open_reader(InputFile input);

struct WriterSettings {
  std::int64_t width = 0;
  std::int64_t height = 0;
  bool xyze = false;
  double exposure = 1.0;              ///< written as EXPOSURE= unless 1
  Primaries primaries = radiance_primaries;  ///< written as PRIMARIES= unless the default
  std::vector<std::string> header_lines;    ///< extra KEY= lines (SOFTWARE=...)
};

/// Writes a standard-order (-Y +X) picture with new RLE where the width allows
/// it, flat otherwise. Rows of width * 3 floats, to any sink (a file,
/// memory, standard output).
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings);

}  // namespace wardtone::radiance
