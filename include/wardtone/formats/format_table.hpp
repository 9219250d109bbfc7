// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Formats are rows: each format declares itself once (names, extensions,
/// content detector, reader and writer factories, its options with their
/// defaults) in its own folder under src/formats/, and the table lists the
/// rows this build holds. Detection, --format, the help text, batch naming
/// and the report read from it.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wardtone/core/display.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/formats/reduction.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone {

/// Streaming keeps memory flat, so the limit bounds time and output size: a
/// gigapixel (2^30, 32768 × 32768) takes about 15 s on two cores and writes
/// a PNG of up to 3 GiB, while a header that claims more from a few bytes
/// (an OpenEXR display window of 40001², a run-length bomb) is refused
/// before any work. Real renderings and panoramas stay below it; larger ones
/// need --max-pixels.
inline constexpr std::int64_t default_max_pixels = std::int64_t{1} << 30;

/// What every reader may be told.
struct ReaderOptions {
  std::string exr_part;  ///< OpenEXR multi-part: a part name or index; empty: the first with colour
  std::string exr_layer = {};  ///< OpenEXR layers: NAME for NAME.R, NAME.G, NAME.B (Blender's "ViewLayer.Combined")
  std::int64_t max_pixels = default_max_pixels;  ///< larger pictures are refused after the header
  std::size_t memory_budget = default_memory_budget;  ///< decoded pixels kept between the passes (image.hpp)
  /// What the user knows better than the file (reader_adjustments.hpp):
  /// --view, Radiance view options for the picture as mapped (after --crop),
  /// in place of its VIEW line; --units, absolute or relative whatever the
  /// format says; and the reduction before mapping.
  std::optional<std::string> view;
  std::optional<bool> absolute;
  Reduction reduction;
};

/// A whole-number option of a writer, as the command line offers it
/// (`--NAME`). The row's default is the only place it is written.
struct FormatOption {
  std::string_view name;  ///< "png-level"
  std::string_view help;  ///< one line for --help, without the default
  int default_value = 0;
  int min = 0;
  int max = 0;
};

/// Option values by FormatOption::name; absent ones take the row's default.
using FormatOptionValues = std::map<std::string, int, std::less<>>;

/// Everything a writer is told about the picture it writes.
struct WriterRequest {
  std::int64_t width = 0;
  std::int64_t height = 0;
  DisplayEncoding encoding;   ///< of the codes (integer writers)
  std::string software;       ///< "wardtone 1.0.0"
  std::string description;    ///< one line that names the mapping (Mapping::description)
  std::vector<std::pair<std::string, std::string>> attributes;  ///< for formats with named fields
  double radiance_exposure = 1.0;  ///< EXPOSURE= of a Radiance output (Mapping::radiance_exposure)
  FormatOptionValues options;
};

struct FormatRow;

/// The value of option `name` of `row` in `request`: the request's, else the
/// row's default. Throws std::logic_error for a name the row does not have,
/// InvalidSetting (subject "--NAME") for a value out of the row's range.
int format_option(const FormatRow& row, const WriterRequest& request, std::string_view name);

/// One format. A row may read, write or both.
struct FormatRow {
  std::string_view name{};                    ///< "png": the report's output_format and --format's value
  std::span<const std::string_view> aliases{};  ///< every name and extension it answers to, name first
  std::string_view read_description{};        ///< "OpenEXR", for the list of formats read; empty: not read

  /// Whether the first bytes (up to 256) are this format's.
  bool (*detect)(std::span<const std::uint8_t> first_bytes) = nullptr;
  /// A detector that recognises a shape rather than a signature runs after
  /// every signature detector.
  bool heuristic_detection = false;
  std::unique_ptr<ImageReader> (*open_reader)(InputFile input, const ReaderOptions& options) = nullptr;

  std::unique_ptr<ImageWriter> (*make_writer)(ByteSink& output, const WriterRequest& request) = nullptr;
  SampleType samples = SampleType::uint8;  ///< float32: linear HDR values, unclipped, no transfer function
  bool holds_16_bits = false;              ///< integer writers that take --bits 16
  bool holds_10_and_12_bits = false;       ///< integer writers that take --bits 10 and 12 (codes in uint16)
  bool needs_seekable_output = false;      ///< its library seeks back while writing
  std::span<const FormatOption> options{};

  bool reads() const { return open_reader != nullptr; }
  bool writes() const { return make_writer != nullptr; }
  bool linear_float() const { return samples == SampleType::float32; }
};

/// The rows of this build, in the order --help lists them.
std::span<const FormatRow* const> format_table();

/// The row that answers to `name` (any alias, any case), or nullptr.
const FormatRow* find_format(std::string_view name);
/// The writing row for a path's extension ("x.JPG" → jpeg), or nullptr.
const FormatRow* output_format_for_path(std::string_view path);
/// The names of the rows that write: "png, jpeg, tiff, ppm, pgm, exr, hdr".
std::string output_format_names();
/// The formats read, for the error that an unknown file gets.
std::string supported_input_formats();

/// Detectors see at most this many of a file's first bytes.
inline constexpr std::size_t format_detection_bytes = 256;

/// The row whose detector takes the file's first bytes, or nullptr.
const FormatRow* detect_input_format(InputFile& input);
/// The same for bytes in hand: the first format_detection_bytes of `first_bytes`.
const FormatRow* detect_input_format(std::span<const std::uint8_t> first_bytes);
/// Throws Unsupported, naming `subject`, when the bytes that start a file
/// belong to no format wardtone reads; empty bytes pass (open_image then
/// says the file is empty). For streams: checked before they are spooled.
void require_readable_start(const std::string& subject, std::span<const std::uint8_t> first_bytes);

/// Detects the format and opens its reader; Unsupported when no reader
/// knows the file, LimitExceeded past options.max_pixels.
std::unique_ptr<ImageReader> open_image(InputFile input, const ReaderOptions& options = {});

/// The row's writer onto `output`; Unsupported for a row that does not
/// write, std::invalid_argument for a sink it cannot use.
std::unique_ptr<ImageWriter> make_image_writer(ByteSink& output, const FormatRow& format, const WriterRequest& request);

}  // namespace wardtone
