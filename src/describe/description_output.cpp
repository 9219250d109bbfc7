// SPDX-License-Identifier: MIT
// The two ways `wardtone info` says what describe() found.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "pipeline/report.hpp"
#include "wardtone/core/text.hpp"
#include "wardtone/describe.hpp"

namespace wardtone {
namespace {

std::string primaries_text(const Primaries& p) {
  return fmt::format("red {:.4f} {:.4f}, green {:.4f} {:.4f}, blue {:.4f} {:.4f}, white {:.4f} {:.4f}", p.red.x,
                     p.red.y, p.green.x, p.green.y, p.blue.x, p.blue.y, p.white.x, p.white.y);
}

std::string view_text(const PictureDescription& d) {
  const std::string angles = fmt::format("{} view, {:g} x {:g} degrees", to_string(d.view.type),
                                         d.view.horizontal_degrees, d.view.vertical_degrees);
  if (d.info.view.empty()) return fmt::format("none; pcond's default assumed: {}", angles);
  return fmt::format("{} ({})", d.info.view, angles);
}

// The unit of luminance values: cd/m² only where the file says so.
std::string unit(const ImageInfo& info) { return info.absolute ? "cd/m²" : "(relative)"; }

}  // namespace

std::string description_text(const PictureDescription& d) {
  const ImageInfo& info = d.info;
  const LuminanceSummary& lum = d.luminance;
  std::string text = terminal_text(d.input) + ":\n";
  auto line = [&text](std::string_view key, const std::string& value) {
    text += fmt::format("  {}: {}\n", key, terminal_text(value));
  };
  line("format", d.format_title.empty() ? info.format : fmt::format("{} ({})", info.format, d.format_title));
  line("size", fmt::format("{} x {}", info.width, info.height));
  line("units", info.absolute ? "absolute (cd/m²)" : "relative (no calibration: give --scale or --calibrate)");
  line("to cd/m²", fmt::format("stored value x {:g}, {:g}, {:g} (red, green, blue)", info.to_absolute[0],
                               info.to_absolute[1], info.to_absolute[2]));
  line("exposure", fmt::format("{:g}", info.exposure));
  line("colour correction", fmt::format("{:g} {:g} {:g}", info.colorcorr[0], info.colorcorr[1], info.colorcorr[2]));
  line("primaries", primaries_text(info.primaries));
  line("pixel aspect", fmt::format("{:g}", info.pixel_aspect));
  line("view", view_text(d));
  if (info.data_window)
    line("data window", fmt::format("{},{} {} x {}", info.data_window->x, info.data_window->y,
                                    info.data_window->width, info.data_window->height));
  if (!info.software.empty()) line("software", info.software);
  if (info.frames_per_second) line("frames a second", fmt::format("{:g}", *info.frames_per_second));
  for (const std::string& layout : info.layout) line("layout", layout);
  line("pixels with data", fmt::format("{}", lum.pixels));
  line("luminance min", fmt::format("{:.6g} {}", lum.min, unit(info)));
  line("luminance max", fmt::format("{:.6g} {}", lum.max, unit(info)));
  line("luminance mean", fmt::format("{:.6g} {}", lum.mean, unit(info)));
  line("luminance log mean", fmt::format("{:.6g} {} (of the {} pixels above 0)", lum.logmean, unit(info),
                                         lum.positive_pixels));
  if (lum.median) line("luminance median", fmt::format("{:.6g} {}", *lum.median, unit(info)));
  if (lum.invalid_pixels > 0) line("invalid pixels", fmt::format("{} (non-finite, negative or too large)", lum.invalid_pixels));
  for (const std::string& warning : d.warnings) line("warning", warning);
  return text;
}

std::string description_json(const std::vector<PictureDescription>& descriptions) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (const PictureDescription& d : descriptions) {
    const ImageInfo& info = d.info;
    const LuminanceSummary& lum = d.luminance;
    nlohmann::ordered_json json;
    json["input"] = d.input;
    json["format_title"] = d.format_title;
    add_picture_header(json, info);
    json["to_absolute"] = info.to_absolute;
    json["view_type"] = to_string(d.view.type);
    json["view_degrees"] = {d.view.horizontal_degrees, d.view.vertical_degrees};
    json["data_window"] = info.data_window ? nlohmann::ordered_json{info.data_window->x, info.data_window->y,
                                                                    info.data_window->width, info.data_window->height}
                                           : nullptr;
    json["software"] = info.software;
    json["frames_per_second"] = info.frames_per_second ? nlohmann::ordered_json(*info.frames_per_second) : nullptr;
    json["layout"] = info.layout;
    json["statistic_pixels"] = lum.pixels;
    json["positive_pixels"] = lum.positive_pixels;
    json["invalid_pixels"] = lum.invalid_pixels;
    add_luminance_statistics(json, lum);
    json["warnings"] = d.warnings;
    array.push_back(std::move(json));
  }
  return json_text(array.size() == 1 ? array.front() : array);
}

}  // namespace wardtone
