// SPDX-License-Identifier: MIT
#include "reader_options.hpp"

#include <fmt/format.h>

#include "wardtone/core/errors.hpp"
#include "wardtone/option_text.hpp"

namespace wardtone::app {

void add_reader_options(CLI::App& cli, ReaderOptions& options, ReaderOptionText& text) {
  cli.add_option("--part", options.exr_part,
                 "OpenEXR multi-part files: the part's name or index (default: the first with colour)");
  cli.add_option("--layer", options.exr_layer,
                 "OpenEXR layers: read NAME.R, NAME.G, NAME.B (Blender: ViewLayer.Combined)");
  cli.add_option("--max-pixels", options.max_pixels,
                 fmt::format("refuse pictures with more pixels (default {})", default_max_pixels))
      ->check(CLI::PositiveNumber);
  cli.add_option("--memory-budget", text.memory_budget_mib,
                 fmt::format("MiB of decoded pixels kept after the first pass, so that an OpenEXR or a "
                             "compressed TIFF picture is decoded once (default {}; 0: decode in every pass)",
                             default_memory_budget >> 20))
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 20));
  cli.add_option("--view", text.view,
                 "Radiance view options in place of the VIEW line (after --crop): \"-vta -vh 180 -vv 180\"");
  cli.add_option("--units", text.units, "the values are absolute (cd/m2) or relative, whatever the format says")
      ->check(CLI::IsMember({"absolute", "relative"}));
  cli.add_option("--crop", text.crop, "use only the area x,y,w,h (pixels, origin top-left), first");
  cli.add_option("--downsample", text.downsample,
                 "box-filter each side down N times (pfilt -1 -x /N -y /N)")
      ->check(CLI::PositiveNumber);
  cli.add_option("--resize", text.resize, "box-filter down to WxH pixels (pfilt -1 -x W -y H)");
}

void apply_reader_options(const ReaderOptionText& text, ReaderOptions& options) {
  options.memory_budget = static_cast<std::size_t>(text.memory_budget_mib) << 20;
  if (!text.view.empty()) options.view = text.view;
  if (!text.units.empty()) options.absolute = option_text::absolute_units(text.units);
  if (!text.crop.empty()) options.reduction.crop = option_text::region(text.crop, "--crop");
  options.reduction.downsample = text.downsample;
  if (!text.resize.empty()) options.reduction.resize = option_text::picture_size(text.resize, "--resize");
  if (text.downsample != 1 && options.reduction.resize)
    throw UsageError("", "--downsample and --resize both set the size; give one of them");
}

}  // namespace wardtone::app
