// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"

/// AVIF output through libavif (and the AV1 encoder it finds: aom on
/// Debian 12): RGB codes as 4:4:4 with the identity matrix (H.273 matrix 0,
/// full range), so that quality 100 is lossless and no YCbCr conversion is
/// made, and the display's CICP in the colour description.
///
/// libavif encodes a whole frame in one call, so the writer cannot stream:
/// it holds the picture once, in the encoder's own planes (width × height ×
/// 3 samples of 1 byte at 8 bits, 2 at 10 and 12), filled row by row, and
/// no other copy.
namespace wardtone::avif {

/// The defaults: the AVIF row's options and WriterSettings take them from here.
inline constexpr int default_quality = 90;
inline constexpr int default_speed = 6;

struct WriterSettings {
  std::int64_t width = 0;
  std::int64_t height = 0;
  int bits = 10;                    ///< 8, 10 or 12; rows of uint8 (8) or uint16 codes
  std::uint8_t primaries = 1;       ///< H.273 colour primaries
  std::uint8_t transfer = 13;       ///< H.273 transfer characteristics
  int quality = default_quality;    ///< 0..100; 100 is lossless
  int speed = default_speed;        ///< 0 (slowest) .. 10 (fastest)
  std::vector<std::uint8_t> icc_profile;  ///< embedded when not empty
};

/// Throws std::invalid_argument for impossible settings, LimitExceeded for a
/// picture libavif cannot hold, IoError naming the sink when encoding fails.
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings);

}  // namespace wardtone::avif
