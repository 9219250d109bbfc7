// SPDX-License-Identifier: MIT
#include <array>

#include "formats/format_rows.hpp"
#include "wardtone/formats/tiff.hpp"

namespace wardtone {

// Here, not beside the reader: the table detects every file's format, and
// the reader may live in a module that only a TIFF needs opened.
bool tiff::looks_like(std::span<const std::uint8_t> first_bytes) {
  if (first_bytes.size() < 4) return false;
  const std::uint8_t a = first_bytes[0], b = first_bytes[1], c = first_bytes[2], d = first_bytes[3];
  if (a == 'I' && b == 'I') return (c == 42 || c == 43) && d == 0;
  if (a == 'M' && b == 'M') return c == 0 && (d == 42 || d == 43);
  return false;
}

namespace format_rows {
namespace {

constexpr std::array<std::string_view, 2> aliases{"tiff", "tif"};

std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderOptions& options) {
  return tiff::open_reader(std::move(input), options.memory_budget);
}

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request) {
  tiff::WriterSettings settings;
  settings.width = request.width;
  settings.height = request.height;
  settings.bits = request.encoding.bits;
  settings.transfer = request.encoding.transfer;
  settings.primaries = request.encoding.primaries;
  settings.description = request.description;
  settings.software = request.software;
  return tiff::make_writer(output, settings);
}

const FormatRow row{.name = "tiff",
                    .aliases = aliases,
                    .read_description = "TIFF (LogLuv, LogL, float, half)",
                    .detect = tiff::looks_like,
                    .open_reader = open_reader,
                    .make_writer = make_writer,
                    .samples = SampleType::uint8,
                    .holds_16_bits = true,
                    .needs_seekable_output = true};

}  // namespace

const FormatRow& tiff() { return row; }

}  // namespace format_rows
}  // namespace wardtone
