// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "wardtone/core/display.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"

/// TIFF through libtiff, METHOD.md §3. libtiff only ever sees the InputFile
/// or ByteSink (TIFFClientOpen); it never opens a path, so memory inputs and
/// spooled standard input work alike, and so do memory outputs. Its error and
/// warning messages are captured per handle and never printed: errors become
/// exceptions naming the file, warnings while opening go to ImageInfo::warnings.
///
/// Reading. The HDR kinds of TIFF and nothing else:
///   "tiff-logluv"  Photometric LogLuv (32845), Compression SGILOG (34676) or
///                  SGILOG24 (34677): CIE XYZ, primaries xyz_primaries, so
///                  that luminance is the middle channel.
///   "tiff-logl"    Photometric LogL (32844), SGILOG: Y only, delivered as
///                  (Y, Y, Y) with srgb_primaries, a neutral grey whose
///                  luminance is Y (any primaries' luminance weights sum to 1;
///                  sRGB's white is the output's, so no adaptation tints it).
///   "tiff-float"   SampleFormat IEEE float, 32 bits; "tiff-half" 16 bits.
///                  Photometric RGB (3 or more samples, extra samples such as
///                  alpha ignored) or MinIsBlack (the first sample, replicated).
///                  Relative units (absolute = false) and srgb_primaries: the
///                  PrimaryChromaticities and WhitePoint tags are not read yet.
/// Units of LogLuv and LogL: the STONITS tag (37439) converts sample Y to
/// cd/m², so to_absolute = (STONITS, STONITS, STONITS) and absolute = true.
/// Without STONITS (or with one that is not a positive finite number, a
/// warning then) the units are unknown: to_absolute = (1, 1, 1) and
/// absolute = false, so that the program asks for a calibration instead of
/// taking the samples for cd/m² (METHOD.md's "assume 1" is the scale used).
///
/// Strips or tiles, contiguous or separate planes, any compression libtiff
/// was built with. The Orientation tag (1..8) is honoured: rows arrive in
/// display order. Orientation 1 and 2 in contiguous strips stream row by row;
/// the others (and separate planes, and tiles) are assembled in bands of at
/// most band_bytes of display rows, each band decoding only the strips or
/// tiles it needs: the picture is never held whole.
///
/// Everything else (integer samples, palette, CMYK, YCbCr, CIE L*a*b*,
/// 64-bit float...) is Unsupported, with a message that names it. Before any
/// pixel memory exists the header is validated: width and height 1 to 2^31
/// and at most 2^40 pixels (LimitExceeded), chunks (tiles, LogLuv's strip
/// buffer) of at most 256 MiB decoded (LimitExceeded), every strip or tile
/// inside the file, and enough stored bytes for the claimed picture at a
/// generous maximum compression ratio for its codec (CorruptInput
/// "truncated: ..."). libtiff's own allocations are capped at 1 GiB each.
///
/// Writing. 8- or 16-bit RGB display images (rows of width * 3 uint8 or
/// uint16 samples, host order), contiguous, in strips of about 64 KiB,
/// Adobe Deflate (zlib level 6) with horizontal differencing (Predictor 2),
/// streamed with TIFFWriteScanline: memory is one strip whatever the size.
/// BigTIFF when the uncompressed samples could pass 4 GiB. The transfer
/// function goes into the TransferFunction tag (code to linear, as TIFF
/// defines it), sRGB primaries and D65 into PrimaryChromaticities and
/// WhitePoint. libtiff seeks back (the directory offset in the header), so
/// the sink must be seekable (an OutputFile opened with OutputAccess::seekable,
/// a MemorySink); make_writer refuses any other with std::invalid_argument.
namespace wardtone::tiff {

/// "II*\0", "MM\0*" (classic TIFF) and "II+\0", "MM\0+" (BigTIFF).
bool looks_like(std::span<const std::uint8_t> first_bytes);

/// A compressed picture whose decoded rows (12 bytes a pixel) fit
/// `memory_budget` is decoded once: later passes read the rows the first
/// kept. The spooled layouts (transposed, bottom-up or separate strips longer
/// than a band) are decoded once whatever the budget.
std::unique_ptr<ImageReader> open_reader(InputFile input, std::size_t memory_budget = default_memory_budget);

struct WriterSettings {
  std::int64_t width = 0;     ///< 1 .. 2^32 - 1
  std::int64_t height = 0;    ///< 1 .. 2^32 - 1
  int bits = 8;               ///< 8 or 16: rows of uint8 or uint16 RGB
  TransferFunction transfer;  ///< written as the TransferFunction tag
  Primaries primaries = srgb_primaries;  ///< PrimaryChromaticities and WhitePoint
  std::string description;    ///< ImageDescription tag; empty writes none
  std::string software;       ///< Software tag; empty writes none
};

/// Errors from libtiff arrive as IoError naming the sink (output.name()); an
/// exception from the sink is rethrown as it is; after one, the writer
/// refuses further calls. Nothing is complete before finish().
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings);

}  // namespace wardtone::tiff
