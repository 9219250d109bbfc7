// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>

#include "wardtone/core/display.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"

/// JPEG XL output through libjxl, with the display's own colour encoding
/// (primaries, white, transfer: sRGB, linear, a gamma, PQ or HLG) in the
/// codestream rather than an ICC profile.
///
/// Debian 12's libjxl (0.7) takes a frame only whole, so the writer cannot
/// stream rows: it gathers the codes (width × height × 3 samples of 1 or 2
/// bytes) and hands them over at finish(); the encoded bytes then go to the
/// sink in 64 KiB pieces as libjxl makes them.
namespace wardtone::jxl {

/// The defaults: the JPEG XL row's options and WriterSettings take them from here.
inline constexpr int default_quality = 90;
inline constexpr int default_effort = 7;

struct WriterSettings {
  std::int64_t width = 0;
  std::int64_t height = 0;
  int bits = 8;                  ///< 8 or 16; rows of uint8 or uint16 codes
  DisplayEncoding encoding;      ///< the primaries, white and transfer the codes are in
  int quality = default_quality; ///< 0..100 on cjxl's scale; 100 is lossless
  int effort = default_effort;   ///< 1 (fastest) .. 9
};

/// Throws std::invalid_argument for impossible settings, Unsupported for a
/// display libjxl cannot describe, IoError naming the sink when encoding fails.
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings);

}  // namespace wardtone::jxl
