// SPDX-License-Identifier: MIT
#include <array>

#include "formats/format_rows.hpp"
#include "wardtone/formats/openexr.hpp"

namespace wardtone::format_rows {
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

}  // namespace wardtone::format_rows
