// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/core/display.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone::png {

/// The default compression: the PNG row's option and WriterSettings take it from here.
inline constexpr int default_compression_level = 1;

struct WriterSettings {
  std::int64_t width = 0;
  std::int64_t height = 0;
  int bits = 8;                      ///< 8 or 16; rows of uint8 or uint16 RGB
  TransferFunction transfer;         ///< sRGB chunk for srgb, gAMA otherwise (without a profile or cICP)
  /// cICP (ITU-T H.273 primaries, transfer, matrix, full range), written when set.
  std::optional<std::array<std::uint8_t, 4>> cicp;
  /// An iCCP profile (in place of the sRGB, gAMA and cHRM chunks) when not empty.
  std::vector<std::uint8_t> icc_profile;
  int compression_level = default_compression_level;  ///< 0 stored, 1 igzip (fastest), 2..9 zlib's levels
  std::vector<std::pair<std::string, std::string>> text;  ///< tEXt chunks
};

/// Writes the signature and header chunks at once; rows are RGB in host byte
/// order. finish() writes the end but does not commit `output`: the caller
/// commits it, so an abandoned or failed write leaves no file behind.
/// Text: tEXt for ASCII values, iTXt (UTF-8) for any other.
/// Throws std::invalid_argument for impossible settings (size <= 0,
/// compression outside 0..9, a bad text keyword), Unsupported for bits other
/// than 8 or 16, LimitExceeded past 2^31 - 1 pixels a side; write errors come
/// as the sink's IoError, encoder errors as IoError on output.name(). After
/// an error the writer refuses further calls with std::logic_error.
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings);

}  // namespace wardtone::png
