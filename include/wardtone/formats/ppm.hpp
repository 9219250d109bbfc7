// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/output_file.hpp"

/// Binary Netpbm output: P6 (PPM, RGB) or P5 (PGM, grey), maxval 255 for 8
/// bits or 65535 for 16 (two bytes per sample, most significant first, as
/// Netpbm specifies). The header is
///
///   P6
///   # first comment line
///   # second comment line
///   WIDTH HEIGHT
///   MAXVAL
///
/// followed by the raster, streamed row by row as rows arrive.
namespace wardtone::ppm {

struct WriterSettings {
  std::int64_t width = 0;
  std::int64_t height = 0;
  int bits = 8;  ///< 8 or 16; rows of uint8 or uint16 RGB (host byte order)

  /// P5 instead of P6. Rows still arrive as RGB triples, and the writer keeps
  /// the first sample of each: the caller asks for grey only when the three
  /// channels are equal (a grey source with a neutral display mapping). The
  /// writer does not check this, so that one code off by a rounding step in
  /// a near-neutral picture cannot stop a conversion.
  bool grey = false;

  /// Written as "# " comment lines after the magic number: one per line of
  /// the text (CR, LF and CR LF all end a line); empty text writes none.
  std::string comment;
};

/// To any sink (a file, memory, standard output); errors name output.name().
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings);

}  // namespace wardtone::ppm
