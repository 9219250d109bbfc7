// SPDX-License-Identifier: MIT
#include <array>

#include "formats/format_rows.hpp"
#include "wardtone/formats/tiff.hpp"

namespace wardtone::format_rows {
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

}  // namespace wardtone::format_rows
