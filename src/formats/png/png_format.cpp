// SPDX-License-Identifier: MIT
#include <array>

#include "formats/format_rows.hpp"
#include "formats/png/png_display.hpp"
#include "wardtone/formats/png.hpp"

namespace wardtone::format_rows {
namespace {

constexpr std::array<std::string_view, 1> aliases{"png"};
constexpr std::array<FormatOption, 1> options{
    {{"png-level",
      "PNG compression 0..9: 0 stored, 1 ISA-L's fast deflate (fastest), 2..9 zlib's levels (smaller, slower)",
      png::default_compression_level, 0, 9}}};

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request);

const FormatRow row{.name = "png",
                    .aliases = aliases,
                    .make_writer = make_writer,
                    .samples = SampleType::uint8,
                    .holds_16_bits = true,
                    .options = options};

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request) {
  png::WriterSettings settings;
  settings.width = request.width;
  settings.height = request.height;
  settings.bits = request.encoding.bits;
  png::describe_display(settings, request.encoding);
  settings.compression_level = format_option(row, request, "png-level");
  settings.text = {{"Software", request.software}, {"Comment", request.description}};
  return png::make_writer(output, settings);
}

}  // namespace

const FormatRow& png() { return row; }

}  // namespace wardtone::format_rows
