// SPDX-License-Identifier: MIT
// Output format names and properties: no format library is needed to parse
// a command line.
#include <algorithm>
#include <cctype>

#include "wardtone/formats/registry.hpp"

namespace wardtone {
namespace {

std::string lowercase_extension(const std::string& path) {
  auto slash = path.find_last_of('/');
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string extension = path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

}  // namespace

std::optional<OutputFormat> output_format_from_name(const std::string& name) {
  if (name == "png") return OutputFormat::png;
  if (name == "jpeg" || name == "jpg") return OutputFormat::jpeg;
  if (name == "tiff" || name == "tif") return OutputFormat::tiff;
  if (name == "ppm") return OutputFormat::ppm;
  if (name == "pgm") return OutputFormat::pgm;
  if (name == "exr" || name == "openexr") return OutputFormat::openexr;
  if (name == "hdr" || name == "pic" || name == "rgbe" || name == "radiance") return OutputFormat::radiance;
  return std::nullopt;
}

std::optional<OutputFormat> output_format_from_extension(const std::string& path) {
  return output_format_from_name(lowercase_extension(path));
}

std::string to_string(OutputFormat format) {
  switch (format) {
    case OutputFormat::png: return "png";
    case OutputFormat::jpeg: return "jpeg";
    case OutputFormat::tiff: return "tiff";
    case OutputFormat::ppm: return "ppm";
    case OutputFormat::pgm: return "pgm";
    case OutputFormat::openexr: return "exr";
    case OutputFormat::radiance: return "hdr";
  }
  return "?";
}

std::string supported_output_formats() { return "png, jpeg, tiff, ppm, pgm, exr, hdr"; }

bool is_linear_float(OutputFormat format) {
  return format == OutputFormat::openexr || format == OutputFormat::radiance;
}

OutputAccess output_access(OutputFormat format) {
  return format == OutputFormat::tiff || format == OutputFormat::openexr ? OutputAccess::seekable
                                                                         : OutputAccess::sequential;
}

}  // namespace wardtone
