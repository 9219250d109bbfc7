// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wardtone/core/color.hpp"
#include "wardtone/core/region.hpp"

namespace wardtone {

/// What a reader knows about a picture once its header is read, before any
/// pixel: enough to validate settings and to plan both passes.
struct ImageInfo {
  std::int64_t width = 0;
  std::int64_t height = 0;

  std::string format;  ///< "radiance-rgbe", "radiance-xyze", ...

  /// Chromaticities of the stored channels.
  Primaries primaries = radiance_primaries;

  /// stored value * to_absolute[c] = absolute linear value of channel c, so
  /// that luminance_weights(primaries) . absolute = luminance in cd/m².
  /// Radiance RGBE: 179 / (EXPOSURE * COLORCORR[c]).
  Vec3 to_absolute{1.0, 1.0, 1.0};
  bool absolute = true;  ///< false: the units need a calibration (--scale)

  /// The part of the picture that holds data (OpenEXR's data window inside its
  /// display window); rows outside it arrive black and take no part in any
  /// statistic. Unset: the whole picture.
  std::optional<Region> data_window;

  /// Header facts kept for the report and for later features.
  double exposure = 1.0;             ///< product of the top-level EXPOSURE lines
  Vec3 colorcorr{1.0, 1.0, 1.0};     ///< product of the top-level COLORCORR lines
  double pixel_aspect = 1.0;         ///< product of the PIXASPECT lines
  std::string view;                  ///< VIEW options, in header order
  std::string software;              ///< SOFTWARE line, if any
  /// OpenEXR's framesPerSecond: a sequence's rate when --fps is not given.
  std::optional<double> frames_per_second;
  /// The file's parts, layers and channels, one line each, as `wardtone
  /// info` lists them ("channels R G B, shared exponent (RGBE)").
  std::vector<std::string> layout;
  std::vector<std::string> warnings; ///< tolerated oddities (unusable PRIMARIES, ...)
};

/// A source of rows in display order: top to bottom, left to right.
/// Each row is width * 3 floats, interleaved channel triples in the file's
/// primaries and the file's own units (see ImageInfo::to_absolute).
class ImageReader {
 public:
  virtual ~ImageReader() = default;
  virtual const ImageInfo& info() const = 0;

  /// Fills `row` (width * 3 floats) with the next row; throws on a broken file.
  virtual void read_row(std::span<float> row) = 0;

  /// Fills `rows` (a whole number of rows) with the next rows, as read_row
  /// would one by one. Readers override it where a band can be decoded
  /// faster than its rows, for example with the conversion spread over the
  /// threads; the values are the same.
  virtual void read_rows(std::span<float> rows);

  /// Goes back to the top row, so that a second pass can re-read the picture
  /// rather than hold it.
  virtual void restart() = 0;
};

/// How many bytes of decoded pixels a reader may keep after the first pass,
/// so that later passes read them again rather than decode the file again
/// (OpenEXR, whose decoding costs most); a picture above it is decoded in
/// every pass, in bands, as a streaming reader does.
inline constexpr std::size_t default_memory_budget = std::size_t{64} << 20;

enum class SampleType { uint8, uint16, float32 };

/// A sink of rows in display order. Each row is width * 3 samples of
/// sample_type(): quantised display codes, or linear floats for HDR outputs.
class ImageWriter {
 public:
  virtual ~ImageWriter() = default;
  virtual SampleType sample_type() const = 0;
  virtual void write_row(std::span<const std::byte> row) = 0;
  /// `rows` holds `count` rows one after another, as write_row would take
  /// them one by one; writers override it where a band can be encoded in
  /// parallel. The bytes written are the same either way.
  virtual void write_rows(std::span<const std::byte> rows, std::size_t count);
  /// Completes the file after the last row; nothing is complete before it.
  virtual void finish() = 0;
};

}  // namespace wardtone
