// SPDX-License-Identifier: MIT
#include <array>

#include "formats/format_rows.hpp"
#include "wardtone/formats/openexr.hpp"

namespace wardtone {

// Here, not beside the reader: the table detects every file's format, and
// the reader may live in a module that only an OpenEXR file needs opened.
bool openexr::looks_like(std::span<const std::uint8_t> first_bytes) {
  return first_bytes.size() >= 4 && first_bytes[0] == 0x76 && first_bytes[1] == 0x2f && first_bytes[2] == 0x31 &&
         first_bytes[3] == 0x01;
}

namespace format_rows {
namespace {

constexpr std::array<std::string_view, 2> aliases{"exr", "openexr"};

std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderOptions& options) {
  return openexr::open_reader(std::move(input), {options.exr_part, options.exr_layer, options.memory_budget});
}

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request) {
  openexr::WriterSettings settings;
  settings.width = request.width;
  settings.height = request.height;
  settings.attributes = request.attributes;
  settings.attributes.emplace_back("software", request.software);
  settings.attributes.emplace_back("comments", request.description);
  settings.primaries = request.encoding.primaries;
  return openexr::make_writer(output, settings);
}

const FormatRow row{.name = "exr",
                    .aliases = aliases,
                    .read_description = "OpenEXR",
                    .detect = openexr::looks_like,
                    .open_reader = open_reader,
                    .make_writer = make_writer,
                    .samples = SampleType::float32,
                    .needs_seekable_output = true};

}  // namespace

const FormatRow& openexr() { return row; }

}  // namespace format_rows
}  // namespace wardtone
