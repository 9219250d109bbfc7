// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/core/color.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone::openexr {

/// True when the bytes start with OpenEXR's magic number 76 2f 31 01.
bool looks_like(std::span<const std::uint8_t> first_bytes);

struct ReaderSettings {
  /// Which part of a multi-part file to read: empty for the first part with
  /// colour channels, else a part's name or, failing that, its decimal index.
  std::string part = {};
  /// A layer's name: its R, G, B (or Y) channels are NAME.R, NAME.G, NAME.B,
  /// as in Blender's multilayer files ("ViewLayer.Combined"); empty: the
  /// channels without a layer (or the default view's).
  std::string layer = {};
  /// The data window is kept decoded (as halves where its channels are HALF)
  /// when it fits in this many bytes: the first pass decodes it whole, on
  /// OpenEXR's threads, and the later ones read it from memory. Larger, it
  /// is decoded in bands in every pass.
  std::size_t memory_budget = default_memory_budget;
};

/// Reads the display window of one part, top row first, as R,G,B floats in the
/// file's chromaticities (ImageInfo::primaries). Rows outside the data window
/// are black; ImageInfo::data_window says where the data lies.
///
/// Which channels give the colour, in the part's default view (the channels
/// without a view prefix, else those of the first view its multiView attribute
/// lists):
///  - R, G, B (one or two missing read as 0, with a warning);
///  - Y with RY and/or BY (luminance/chroma, subsampled or not): rebuilt to RGB
///    by OpenEXR's RgbaInputFile; only in the first part of a file;
///  - Y alone, or a lone one of R, G, B: a luminance picture, delivered as
///    grey (the value in all three channels, so that any primaries give
///    luminance = that value), with a warning for a lone R, G or B.
/// Units: whiteLuminance (cd/m² of RGB (1,1,1)) makes them absolute; without
/// it they are relative (ImageInfo::absolute false, to_absolute 1).
///
/// The header is checked against the file's size before anything is sized
/// from it. Throws CorruptInput for a broken file, LimitExceeded for a picture
/// beyond the limits, Unsupported for valid data this reader does not handle
/// (deep parts, no colour channels), InvalidSetting (subject "--part") for a
/// part that is not there or holds no colour.
std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderSettings& settings = {});

struct WriterSettings {
  std::int64_t width = 0;
  std::int64_t height = 0;
  /// String attributes recorded in the header (software, comments, ...). The
  /// names of OpenEXR's required attributes and "chromaticities" are refused.
  std::vector<std::pair<std::string, std::string>> attributes;
  Primaries primaries = srgb_primaries;  ///< the chromaticities the values are in (the display's)
};

/// Writes a scanline, ZIP-compressed picture of HALF R,G,B channels with
/// the settings' chromaticities (sRGB/Rec.709, D65, by default). Rows are width * 3 linear floats
/// (SampleType::float32) and are compressed as they arrive, 16 rows at a time;
/// finite values beyond the half range become +-65504, NaN and infinities
/// stay as they are.
///
/// OpenEXR writes its table of chunk offsets last, seeking back to the start
/// of the file, so `output` must be seekable (an OutputFile opened with
/// OutputAccess::seekable, a MemorySink): make_writer refuses any other with
/// std::invalid_argument naming it. Errors name output.name(). The file is
/// complete only after finish().
std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterSettings& settings);

}  // namespace wardtone::openexr
