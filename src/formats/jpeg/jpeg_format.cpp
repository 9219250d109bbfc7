// SPDX-License-Identifier: MIT
#include <array>

#include "formats/cicp.hpp"
#include "formats/format_rows.hpp"
#include "icc/display_profile.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/jpeg.hpp"

namespace wardtone::format_rows {
namespace {

constexpr std::array<std::string_view, 2> aliases{"jpeg", "jpg"};
constexpr std::array<FormatOption, 1> options{
    {{"quality", "JPEG quality 1..100 (4:4:4 chroma at 90 and above, 4:2:0 below)", jpeg::default_quality, 1, 100}}};

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request);

const FormatRow row{.name = "jpeg",
                    .aliases = aliases,
                    .make_writer = make_writer,
                    .samples = SampleType::uint8,
                    .options = options};

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request) {
  jpeg::WriterSettings settings;
  settings.width = request.width;
  settings.height = request.height;
  settings.quality = format_option(row, request, "quality");
  settings.comment = request.software + ": " + request.description;
  if (detail::beyond_srgb(request.encoding)) {
    if (request.encoding.icc_profile.empty() && !(request.encoding.transfer.kind == TransferFunction::Kind::srgb ||
                                                  request.encoding.transfer.kind == TransferFunction::Kind::gamma))
      throw UsageError("--display", "JPEG holds 8-bit SDR codes; write PNG, AVIF or JPEG XL for this display");
    settings.icc_profile = icc::display_profile(request.encoding);
  }
  return jpeg::make_writer(output, settings);
}

}  // namespace

const FormatRow& jpeg() { return row; }

}  // namespace wardtone::format_rows
