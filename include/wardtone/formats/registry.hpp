// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/core/display.hpp"
#include "wardtone/formats/image.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone {

// Input formats are recognised by their content, never by the file name:
// magic bytes first, then the shape of a Radiance header (which may lack its
// signature line).
enum class InputFormat { radiance, openexr, tiff, pfm };

std::optional<InputFormat> detect_input_format(InputFile& input);
std::string supported_input_formats();  // for the error that an unknown file gets

// Streaming keeps memory flat, so the default only stops absurd headers:
// 2^36 pixels (a 262144 x 262144 panorama) is hours of work, not a crash.
inline constexpr std::int64_t default_max_pixels = std::int64_t{1} << 36;

struct ReaderOptions {
  std::string exr_part;  // OpenEXR multi-part: a part name or index; empty: the first with colour
  std::int64_t max_pixels = default_max_pixels;  // larger pictures are refused after the header
};

// Detects the format and opens its reader; Unsupported when no reader knows the file.
std::unique_ptr<ImageReader> open_image(InputFile input, const ReaderOptions& options = {});

enum class OutputFormat { png, jpeg, tiff, ppm, pgm, openexr, radiance };

std::optional<OutputFormat> output_format_from_name(const std::string& name);       // "png", "jpeg", ...
std::optional<OutputFormat> output_format_from_extension(const std::string& path);  // ".png", ".jpg", ...
std::string to_string(OutputFormat format);
std::string supported_output_formats();

// Linear floating-point outputs keep the picture unclipped (HDR).
bool is_linear_float(OutputFormat format);
// Whether the format's library seeks back while writing.
OutputAccess output_access(OutputFormat format);

struct WriterOptions {
  std::int64_t width = 0;
  std::int64_t height = 0;
  DisplayEncoding encoding;
  int jpeg_quality = 92;
  int png_compression_level = 1;
  double radiance_exposure = 1.0;  // EXPOSURE= of a Radiance output
  std::string software;            // "wardtone 1.0.0"
  std::string parameters;          // one line: Lwa, Ldmax, Lda, n, encoding
  std::vector<std::pair<std::string, std::string>> attributes;  // key/value pairs for formats with named fields
};

std::unique_ptr<ImageWriter> make_image_writer(OutputFile& output, OutputFormat format, const WriterOptions& options);

}  // namespace wardtone
