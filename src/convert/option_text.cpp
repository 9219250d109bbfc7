// SPDX-License-Identifier: MIT
#include "wardtone/option_text.hpp"

#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string_view>

#include "wardtone/core/display_preset.hpp"
#include "wardtone/core/errors.hpp"

namespace wardtone::option_text {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

// The messages carry their option in the text, as the command line prints them.
[[noreturn]] void refuse(const std::string& message) { throw UsageError("", message); }

}  // namespace

double number(const std::string& text, const std::string& option) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [pointer, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || pointer != end || !std::isfinite(value))
    refuse(fmt::format("{}: '{}' is not a number", option, text));
  return value;
}

namespace {

// What an option that takes a positive number accepts. Every one refuses
// denormals (below 2.2e-308): they carry few digits and, divided into
// anything, give infinity (--ldmax 1e-320 made n infinite). Some have
// narrower ranges, chosen so that the mapping stays in double range with
// room to spare, and the same as analyse() checks for library callers.
struct PositiveRange {
  std::string_view option;
  double low, high;  // inclusive
  std::string_view unit;
};

constexpr double smallest_normal = std::numeric_limits<double>::min();

constexpr std::array<PositiveRange, 4> positive_ranges{{
    // Far below any display to far above the sun's disc (1.6e9 cd/m2).
    {"--ldmax", min_display_luminance, max_display_luminance, "cd/m2"},
    {"--lda", min_display_luminance, max_display_luminance, "cd/m2"},
    // A disc of 180 degrees is already a hemisphere of directions.
    {"--fovea", smallest_normal, max_fovea_degrees, "degrees"},
    // The luminance the region should have: what the statistics can take.
    {"--calibrate", smallest_normal, max_statistic_luminance, "cd/m2"},
}};

}  // namespace

double positive(const std::string& text, const std::string& option) {
  double value = number(text, option);
  if (!(value > 0.0)) refuse(fmt::format("{}: must be positive, not {}", option, text));
  for (const PositiveRange& range : positive_ranges)
    if (range.option == option && !(value >= range.low && value <= range.high))
      refuse(range.low == smallest_normal
                 ? fmt::format("{}: must lie in (0, {:g}] {}, not {}", option, range.high, range.unit, text)
                 : fmt::format("{}: must lie in [{:g}, {:g}] {}, not {}", option, range.low, range.high, range.unit,
                               text));
  if (value < smallest_normal)
    refuse(fmt::format("{}: {} is too small to use (a denormal; the smallest is {:g})", option, text, smallest_normal));
  return value;
}

void adaptation(const std::string& text, AdaptationSettings& settings) {
  for (AdaptationKind kind : {AdaptationKind::mean, AdaptationKind::logmean, AdaptationKind::median}) {
    if (text == to_string(kind)) {
      settings.kind = kind;
      return;
    }
  }
  double value = 0.0;
  try {
    value = number(text, "--adapt");
  } catch (const UsageError&) {
    refuse(fmt::format("--adapt: expected mean, logmean, median or a luminance in cd/m2, not '{}'", text));
  }
  if (value < 0.0) refuse(fmt::format("--adapt: a luminance cannot be negative ({})", text));
  // Lwa as the statistics could give it: beyond, Ward's n leaves double range.
  if (value > max_statistic_luminance)
    refuse(fmt::format("--adapt: a luminance must lie in 0 .. {:g} cd/m2, not {}", max_statistic_luminance, text));
  settings.kind = AdaptationKind::fixed;
  settings.fixed_luminance = value;
}

Region region(const std::string& text, const char* option) {
  auto parts = split(text, ',');
  if (parts.size() != 4) refuse(fmt::format("{}: expected x,y,w,h in pixels, not '{}'", option, text));
  std::array<std::int64_t, 4> numbers{};
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string& part = parts[i];
    auto [pointer, error] = std::from_chars(part.data(), part.data() + part.size(), numbers[i]);
    if (error != std::errc() || pointer != part.data() + part.size() || numbers[i] < 0)
      refuse(fmt::format("{}: expected x,y,w,h as non-negative whole numbers, not '{}'", option, text));
  }
  if (numbers[2] == 0 || numbers[3] == 0) refuse(fmt::format("{}: '{}' is empty", option, text));
  return {numbers[0], numbers[1], numbers[2], numbers[3]};
}

Calibration calibration(const std::string& text) {
  auto equals = text.find('=');
  if (equals == std::string::npos)
    refuse(fmt::format("--calibrate: expected x,y,w,h=L (a region and its luminance in cd/m2), not '{}'", text));
  Calibration result;
  result.region = region(text.substr(0, equals), "--calibrate");
  result.luminance = positive(text.substr(equals + 1), "--calibrate");
  return result;
}

std::vector<FixationPoint> fixations(const std::string& text) {
  std::vector<FixationPoint> points;
  for (const std::string& part : split(text, ';')) {
    auto numbers = split(part, ',');
    if (numbers.size() != 2) refuse(fmt::format("--fixation: expected x,y[;x,y...] in pixels, not '{}'", text));
    const FixationPoint point{number(numbers[0], "--fixation"), number(numbers[1], "--fixation")};
    // The picture's size is not known here; its left and top edges are
    // (analyse checks the rest): pixel centres are whole numbers, so a
    // point lies in [-0.5, W - 0.5) x [-0.5, H - 0.5).
    if (!(point.x >= -0.5 && point.y >= -0.5))
      refuse(fmt::format("--fixation: {} lies off the picture: pixel centres are whole numbers from 0,0 at the "
                         "top-left, and a point lies at -0.5 or more",
                         part));
    points.push_back(point);
  }
  if (points.size() > max_fixation_points)
    refuse(fmt::format("--fixation: {} points; at most {} are taken", points.size(), max_fixation_points));
  return points;
}

std::pair<double, std::optional<double>> field_of_view(const std::string& text) {
  auto parts = split(text, ',');
  if (parts.size() > 2) refuse(fmt::format("--fov: expected H[,V] in degrees, not '{}'", text));
  double horizontal = positive(parts[0], "--fov");
  std::optional<double> vertical;
  if (parts.size() == 2) vertical = positive(parts[1], "--fov");
  if (horizontal >= 180.0 || (vertical && *vertical >= 180.0))
    refuse("--fov: a perspective view spans less than 180 degrees");
  return {horizontal, vertical};
}

TransferFunction transfer(const std::string& text) {
  TransferFunction result;
  if (text == "srgb") {
    result.kind = TransferFunction::Kind::srgb;
  } else if (text == "linear") {
    result.kind = TransferFunction::Kind::linear;
  } else if (text.rfind("gamma=", 0) == 0) {
    result.kind = TransferFunction::Kind::gamma;
    result.gamma = positive(text.substr(6), "--encode gamma");
  } else if (text == "pq") {
    result.kind = TransferFunction::Kind::pq;
  } else if (text == "hlg") {
    result.kind = TransferFunction::Kind::hlg;
  } else {
    refuse(fmt::format("--encode: expected srgb, gamma=G, linear, pq or hlg, not '{}'", text));
  }
  return result;
}

IccIntent icc_intent(const std::string& text) {
  if (text == "relative") return IccIntent::relative;
  if (text == "absolute") return IccIntent::absolute;
  refuse(fmt::format("--intent: expected relative or absolute, not '{}'", text));
}

void icc(const std::string& path, const std::string& intent, ToneMapSettings& settings) {
  std::ifstream file(path, std::ios::binary);
  if (!file.is_open()) throw IoError(path, fmt::format("cannot open the ICC profile: {}", std::strerror(errno)));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) throw IoError(path, "cannot read the ICC profile");
  const IccDisplay display = describe_icc_profile(bytes, path);
  settings.encoding.intent = icc_intent(intent);
  settings.encoding.primaries = icc_working_primaries(display, settings.encoding.intent);
  settings.encoding.transfer = TransferFunction{};
  settings.encoding.transfer.kind = TransferFunction::Kind::linear;
  settings.encoding.display = "icc";
  settings.encoding.icc_profile = std::move(bytes);
  if (display.luminance) {
    settings.ldmax = *display.luminance;
    settings.lda.reset();
  }
}

void display(const std::string& text, ToneMapSettings& settings) {
  const DisplayPreset* preset = find_display_preset(text);
  if (preset == nullptr) refuse(fmt::format("--display: expected {}, not '{}'", display_preset_names(), text));
  settings.ldmax = preset->ldmax;
  settings.lda = preset->lda;
  settings.encoding.transfer = TransferFunction{};
  settings.encoding.transfer.kind = preset->transfer;
  settings.encoding.bits = preset->bits;
  settings.encoding.primaries = preset->primaries;
  settings.encoding.display = std::string(preset->name);
}

ClipMode clip(const std::string& text) {
  if (text == "channel") return ClipMode::channel;
  if (text == "hue") return ClipMode::hue;
  if (text == "desaturate") return ClipMode::desaturate;
  refuse(fmt::format("--clip: expected channel, hue or desaturate, not '{}'", text));
}

std::pair<double, double> luminance_range(const std::string& text, FalseColorScale scale) {
  auto bounds = split(text, ',');
  if (bounds.size() != 2) refuse(fmt::format("--range: expected MIN,MAX in cd/m2, not '{}'", text));
  // A linear scale may start at black; a logarithmic one cannot.
  const bool from_zero = scale == FalseColorScale::linear && number(bounds[0], "--range") == 0.0;
  double low = from_zero ? 0.0 : positive(bounds[0], "--range"), high = positive(bounds[1], "--range");
  if (!(low < high)) refuse(fmt::format("--range: MIN must be below MAX, not '{}'", text));
  return {low, high};
}

FalseColorScale false_color_scale(const std::string& text) {
  if (text == "log") return FalseColorScale::logarithmic;
  if (text == "linear") return FalseColorScale::linear;
  refuse(fmt::format("--fc-scale: expected log or linear, not '{}'", text));
}

LegendPlacement legend_placement(const std::string& text) {
  if (text == "bottom") return LegendPlacement::bottom;
  if (text == "right") return LegendPlacement::right;
  if (text == "none") return LegendPlacement::none;
  refuse(fmt::format("--legend: expected bottom, right or none, not '{}'", text));
}

std::pair<std::int64_t, std::int64_t> picture_size(const std::string& text, const char* option) {
  auto sides = split(text, 'x');
  std::array<std::int64_t, 2> numbers{};
  bool whole = sides.size() == 2;
  for (std::size_t i = 0; whole && i < 2; ++i) {
    auto [pointer, error] = std::from_chars(sides[i].data(), sides[i].data() + sides[i].size(), numbers[i]);
    whole = error == std::errc() && pointer == sides[i].data() + sides[i].size() && numbers[i] >= 1;
  }
  if (!whole) refuse(fmt::format("{}: expected WxH, two whole numbers from 1, not '{}'", option, text));
  return {numbers[0], numbers[1]};
}

bool absolute_units(const std::string& text) {
  if (text == "absolute") return true;
  if (text == "relative") return false;
  refuse(fmt::format("--units: expected absolute or relative, not '{}'", text));
}

}  // namespace wardtone::option_text
