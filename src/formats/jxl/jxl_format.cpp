// SPDX-License-Identifier: MIT
#include <array>

#include "formats/format_rows.hpp"
#include "wardtone/formats/jxl.hpp"

namespace wardtone::format_rows {
namespace {

constexpr std::array<std::string_view, 2> aliases{"jxl", "jpegxl"};
constexpr std::array<FormatOption, 2> options{{
    {"jxl-quality", "JPEG XL quality 0..100 on cjxl's scale (100: lossless)", jxl::default_quality, 0, 100},
    {"jxl-effort", "JPEG XL encoder effort 1 (fastest) .. 9 (smallest)", jxl::default_effort, 1, 9},
}};

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request);

const FormatRow row{.name = "jxl",
                    .aliases = aliases,
                    .make_writer = make_writer,
                    .samples = SampleType::uint8,
                    .holds_16_bits = true,
                    .options = options};

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request) {
  jxl::WriterSettings settings;
  settings.width = request.width;
  settings.height = request.height;
  settings.bits = request.encoding.bits;
  settings.encoding = request.encoding;
  settings.quality = format_option(row, request, "jxl-quality");
  settings.effort = format_option(row, request, "jxl-effort");
  return jxl::make_writer(output, settings);
}

}  // namespace

const FormatRow& jxl() { return row; }

}  // namespace wardtone::format_rows
