// SPDX-License-Identifier: MIT
#include <array>

#include "formats/cicp.hpp"
#include "formats/format_rows.hpp"
#include "icc/display_profile.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/avif.hpp"

namespace wardtone::format_rows {
namespace {

constexpr std::array<std::string_view, 1> aliases{"avif"};
constexpr std::array<FormatOption, 2> options{{
    {"avif-quality", "AVIF quality 0..100 (100: lossless)", avif::default_quality, 0, 100},
    {"avif-speed", "AVIF encoder speed 0 (smallest) .. 10 (fastest)", avif::default_speed, 0, 10},
}};

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request);

const FormatRow row{.name = "avif",
                    .aliases = aliases,
                    .make_writer = make_writer,
                    .samples = SampleType::uint16,
                    .holds_10_and_12_bits = true,
                    .options = options};

std::unique_ptr<ImageWriter> make_writer(ByteSink& output, const WriterRequest& request) {
  avif::WriterSettings settings;
  settings.width = request.width;
  settings.height = request.height;
  settings.bits = request.encoding.bits;
  const auto cicp = detail::cicp_of(request.encoding);
  if (cicp) {
    settings.primaries = cicp->primaries;
    settings.transfer = cicp->transfer;
  } else {
    // A pure gamma or a measured display has no H.273 code: "unspecified", and the profile says it.
    settings.primaries = 2;
    settings.transfer = 2;
  }
  if (!cicp || detail::beyond_srgb(request.encoding)) settings.icc_profile = icc::display_profile(request.encoding);
  settings.quality = format_option(row, request, "avif-quality");
  settings.speed = format_option(row, request, "avif-speed");
  return avif::make_writer(output, settings);
}

}  // namespace

const FormatRow& avif() { return row; }

}  // namespace wardtone::format_rows
