// SPDX-License-Identifier: MIT
#include "wardtone/formats/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>

#include "wardtone/core/errors.hpp"
#include "wardtone/formats/jpeg.hpp"
#include "wardtone/formats/openexr.hpp"
#include "wardtone/formats/pfm.hpp"
#include "wardtone/formats/png.hpp"
#include "wardtone/formats/ppm.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/formats/tiff.hpp"

namespace wardtone {
namespace {

constexpr std::size_t sniff_size = 256;

// A Radiance file without its "#?" signature starts directly with header
// lines: text up to the first newline. Binary bytes there rule it out.
bool looks_like_radiance_header(std::span<const std::uint8_t> bytes) {
  if (bytes.size() >= 2 && bytes[0] == '#' && bytes[1] == '?') return true;
  if (bytes.empty()) return false;
  for (std::uint8_t byte : bytes) {
    if (byte == '\n') return true;
    bool text = (byte >= 0x20 && byte < 0x7F) || byte == '\t' || byte == '\r';
    if (!text) return false;
  }
  return bytes.size() == sniff_size;  // a long first line of text
}

}  // namespace

std::optional<InputFormat> detect_input_format(InputFile& input) {
  std::array<std::uint8_t, sniff_size> buffer{};
  const std::uint64_t start = input.position();
  input.seek(0);
  std::size_t got = input.read(buffer.data(), buffer.size());
  input.seek(start);
  std::span<const std::uint8_t> bytes(buffer.data(), got);
  if (openexr::looks_like(bytes)) return InputFormat::openexr;
  if (tiff::looks_like(bytes)) return InputFormat::tiff;
  if (pfm::looks_like(bytes)) return InputFormat::pfm;
  if (looks_like_radiance_header(bytes)) return InputFormat::radiance;
  return std::nullopt;
}

std::string supported_input_formats() {
  return "Radiance RGBE/XYZE (.hdr, .pic), OpenEXR, TIFF (LogLuv, LogL, float, half) and PFM";
}

std::unique_ptr<ImageReader> open_image(InputFile input, const ReaderOptions& options) {
  auto format = detect_input_format(input);
  if (!format) {
    if (input.size() == 0) throw CorruptInput(input.name(), "the file is empty");
    throw Unsupported(input.name(), "not a picture wardtone reads; it reads " + supported_input_formats());
  }
  const std::string name = input.name();
  std::unique_ptr<ImageReader> reader;
  switch (*format) {
    case InputFormat::radiance: reader = radiance::open_reader(std::move(input)); break;
    case InputFormat::openexr: reader = openexr::open_reader(std::move(input), {options.exr_part}); break;
    case InputFormat::tiff: reader = tiff::open_reader(std::move(input)); break;
    case InputFormat::pfm: reader = pfm::open_reader(std::move(input)); break;
  }
  const ImageInfo& info = reader->info();
  // Compared in floating point: the product of two sides may not fit 64 bits.
  if (static_cast<double>(info.width) * static_cast<double>(info.height) > static_cast<double>(options.max_pixels))
    throw LimitExceeded(name, fmt::format("the picture is {}x{}, more than --max-pixels {} allows", info.width,
                                          info.height, options.max_pixels));
  return reader;
}

std::unique_ptr<ImageWriter> make_image_writer(OutputFile& output, OutputFormat format, const WriterOptions& options) {
  const std::string description = options.software + ": " + options.parameters;
  switch (format) {
    case OutputFormat::png: {
      png::WriterSettings settings;
      settings.width = options.width;
      settings.height = options.height;
      settings.bits = options.encoding.bits;
      settings.transfer = options.encoding.transfer;
      settings.compression_level = options.png_compression_level;
      settings.text = {{"Software", options.software}, {"Comment", options.parameters}};
      return png::make_writer(output, settings);
    }
    case OutputFormat::jpeg: {
      jpeg::WriterSettings settings;
      settings.width = options.width;
      settings.height = options.height;
      settings.quality = options.jpeg_quality;
      settings.comment = description;
      return jpeg::make_writer(output, settings);
    }
    case OutputFormat::tiff: {
      tiff::WriterSettings settings;
      settings.width = options.width;
      settings.height = options.height;
      settings.bits = options.encoding.bits;
      settings.transfer = options.encoding.transfer;
      settings.description = options.parameters;
      settings.software = options.software;
      return tiff::make_writer(output, settings);
    }
    case OutputFormat::ppm:
    case OutputFormat::pgm: {
      ppm::WriterSettings settings;
      settings.width = options.width;
      settings.height = options.height;
      settings.bits = options.encoding.bits;
      settings.grey = format == OutputFormat::pgm;
      settings.comment = description;
      return ppm::make_writer(output, settings);
    }
    case OutputFormat::openexr: {
      openexr::WriterSettings settings;
      settings.width = options.width;
      settings.height = options.height;
      settings.attributes = options.attributes;
      settings.attributes.emplace_back("software", options.software);
      settings.attributes.emplace_back("comments", options.parameters);
      return openexr::make_writer(output, settings);
    }
    case OutputFormat::radiance: {
      radiance::WriterSettings settings;
      settings.width = options.width;
      settings.height = options.height;
      settings.exposure = options.radiance_exposure;
      settings.primaries = srgb_primaries;
      settings.header_lines = {"SOFTWARE=" + options.software, "WARDTONE= " + options.parameters};
      return radiance::make_writer(output, settings);
    }
  }
  throw std::logic_error("make_image_writer: unknown format");
}

}  // namespace wardtone
