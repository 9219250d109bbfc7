// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/output_file.hpp"

/// Baseline JFIF output through libjpeg(-turbo): 8-bit RGB rows, encoded as
/// YCbCr and streamed one scanline at a time.
///
/// Chroma subsampling: 4:4:4 at quality 90 and above, 4:2:0 below. At high
/// quality the user is asking for fidelity, and halving the chroma
/// resolution then costs more (colour fringes on the saturated edges that
/// tone mapping keeps) than full chroma costs in bytes; below 90 the file
/// size matters more and 4:2:0 is what every viewer expects.
///
/// Huffman tables are libjpeg's standard ones: optimised tables would need
/// libjpeg to keep the whole picture's coefficients for a second pass.
///
/// The comment goes into COM markers, split across several when it exceeds
/// one marker's 65533 bytes. Nothing else is added to it: the writer does
/// not know the display encoding, so any colour-space note (the samples are
/// sRGB-encoded unless the user chose another transfer) is the caller's to
/// put in the comment. An ICC profile is written only when given (displays
/// beyond sRGB): browsers and most viewers take an untagged JPEG as sRGB.
namespace wardtone::jpeg {

/// The default quality: the JPEG row's option and WriterSettings take it from here.
inline constexpr int default_quality = 92;

struct WriterSettings {
  std::int64_t width = 0;   ///< 1..65500 (JPEG_MAX_DIMENSION)
  std::int64_t height = 0;  ///< 1..65500
  int quality = default_quality;  ///< 1..100, libjpeg's scale; std::invalid_argument otherwise
  std::string comment;      ///< COM marker text; empty writes none
  std::vector<std::uint8_t> icc_profile;  ///< APP2 ICC_PROFILE markers (a wide-gamut display's); empty writes none
};

/// Rows of width * 3 uint8 samples, to any sink (a file, memory, standard
/// output). Errors from libjpeg arrive as IoError naming the sink
/// (output.name()), an exception from the sink is rethrown as it is; after
/// one, the writer refuses further calls.
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings);

}  // namespace wardtone::jpeg
