// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The whole job in one call: read a picture, analyse it, write the display
/// image and whatever extras were asked for (visibility map, false colour,
/// HTML page, JSON report), each appearing whole or not at all. The command
/// line, the fuzzers and the benchmarks run conversions through here.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wardtone/formats/format_table.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/pipeline/false_color_settings.hpp"
#include "wardtone/pipeline/mapping.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {

/// One conversion. Paths may be "-" for the standard streams.
struct ConvertRequest {
  std::string input;   ///< the picture; "-" reads standard input
  std::string output;  ///< the display image; "-" writes standard output
  /// A format row's name or alias; empty: from the output's extension
  /// (PNG for "-").
  std::string output_format;
  ToneMapSettings settings;
  ReaderOptions reader;
  FormatOptionValues format_options;  ///< by FormatOption::name
  std::optional<std::string> report_path;  ///< the JSON report; "-" writes standard output
  std::optional<std::string> visibility_path;
  std::optional<std::string> falsecolor_path;
  FalseColorSettings falsecolor;
  std::optional<std::string> html_path;
  /// The interactive viewer page (--viewer, `wardtone view`; include/wardtone/viewer.hpp) and the most
  /// pixels on the long side of the picture it embeds (0: full resolution).
  std::optional<std::string> viewer_path;
  std::int64_t viewer_size = 2048;
  /// More than 0: ConvertResult::thumbnail_png holds the display image
  /// reduced to at most this many pixels on its long side (a sequence page's
  /// filmstrip), from the same pass.
  int thumbnail_side = 0;
  /// Where the display image goes instead of the file `output` (which then
  /// only names it in the report); not owned. Lets a caller keep it in memory.
  ByteSink* output_sink = nullptr;
  /// Called with (input, warning) for each warning before the long pass;
  /// unset: warnings only reach the report.
  std::function<void(const std::string& subject, const std::string& warning)> on_warning;
  /// Turns the picture's measured mapping into the one it is shown with (a
  /// sequence frame's adapted state: adapted_mapping); unset: the measured.
  std::function<Mapping(const Mapping& measured)> adjust_mapping;
};

/// What a conversion did.
struct ConvertResult {
  Mapping mapping;
  RenderResult render;
  std::string report_json;  ///< the report, as written to report_path when set
  std::string thumbnail_png;  ///< with ConvertRequest::thumbnail_side
};

/// The output format the request asks for. Throws UsageError when neither
/// the name nor the extension names a format that writes.
const FormatRow& output_format_of(const ConvertRequest& request);

/// Checks what can be checked without reading the picture; throws
/// UsageError. The output format and depth; and every output of the run
/// together: none may name the input or another output (compared by device
/// and inode where the files exist), be a folder, or name standard output
/// when another does. convert() calls it first.
void check_request(const ConvertRequest& request);

/// check_request for every job of a batch, and the outputs of all of them
/// (with the batch's report) against each other and against every input.
void check_batch(const std::vector<ConvertRequest>& jobs, const std::optional<std::string>& report_path);

/// A picture opened and measured: convert()'s first pass, kept so that its
/// rendering pass can come later (a sequence frame's mapping waits for the
/// frames before it) without opening or measuring the picture again, nor
/// decoding it again where the reader kept its pixels (an OpenEXR picture
/// within the memory budget).
struct MeasuredPicture {
  std::unique_ptr<ImageReader> reader;
  Mapping mapping;  ///< as measured, before the request's adjust_mapping
  double seconds = 0.0;  ///< the measuring took, for the report
};

/// check_request(), then opens the request's input and measures it with the
/// request's settings, as the output's format takes them. Errors name the
/// input.
MeasuredPicture measure_picture(const ConvertRequest& request);

/// The rest of the conversion of a picture measure_picture() opened: with
/// the request it was measured with, or one that differs only in what comes
/// after the measuring (adjust_mapping, thumbnail_side, output_sink). The
/// picture's mapping is taken as it is, not measured again.
ConvertResult convert(MeasuredPicture picture, const ConvertRequest& request);

/// Runs the conversion. Errors are wardtone::Error with a subject (the input
/// when the picture is at fault); UsageError for a request that cannot be
/// right whatever the input holds (an output that names the input).
ConvertResult convert(const ConvertRequest& request);

/// What one input of a batch came to: its report, or the error that stopped it.
struct BatchOutcome {
  std::string input;
  std::string output;
  std::string report_json;  ///< empty when it failed
  std::string error;        ///< empty when it converted
};

/// One JSON array for a batch, in the order given: each converted input's
/// report, and for a failed one its input, output and error.
std::string batch_report_json(const std::vector<BatchOutcome>& outcomes);

/// Writes a report to `path`, atomically, or to standard output for "-".
/// Throws IoError (subject the path, "-" for standard output) when it
/// cannot be written whole.
void write_report(const std::string& path, const std::string& text);

/// The same from an input already open (a picture in memory, a spooled
/// stream); request.input only names it.
ConvertResult convert(InputFile input, const ConvertRequest& request);

}  // namespace wardtone
