// SPDX-License-Identifier: MIT
#include <array>

#include "formats/format_rows.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::format_rows {
namespace {

constexpr std::array<std::string_view, 4> aliases{"hdr", "pic", "rgbe", "radiance"};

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
  return bytes.size() == format_detection_bytes;  // a long first line of text
}

std::unique_ptr<ImageReader> open_reader(InputFile input, const ReaderOptions&) {
  return radiance::open_reader(std::move(input));
}

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request) {
  radiance::WriterSettings settings;
  settings.width = request.width;
  settings.height = request.height;
  settings.exposure = request.radiance_exposure;
  settings.primaries = request.encoding.primaries;  // the display's: sRGB unless --display says otherwise
  settings.header_lines = {"SOFTWARE=" + request.software, "WARDTONE= " + request.description};
  return radiance::make_writer(output, settings);
}

const FormatRow row{.name = "hdr",
                    .aliases = aliases,
                    .read_description = "Radiance RGBE/XYZE (.hdr, .pic)",
                    .detect = looks_like_radiance_header,
                    .heuristic_detection = true,
                    .open_reader = open_reader,
                    .make_writer = make_writer,
                    .samples = SampleType::float32};

}  // namespace

const FormatRow& radiance() { return row; }

}  // namespace wardtone::format_rows
