// SPDX-License-Identifier: MIT
#include "pipeline/false_color.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "wardtone/core/display.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/png.hpp"

namespace wardtone {
namespace {

// matplotlib's viridis, CC0 (Nathaniel J. Smith, Stefan van der Walt, Eric
// Firing), as round(255 * v) of its 256 sRGB entries.
constexpr std::uint8_t viridis[256][3] = {
    {68, 1, 84}, {68, 2, 86}, {69, 4, 87}, {69, 5, 89}, {70, 7, 90}, {70, 8, 92}, {70, 10, 93}, {70, 11, 94},
    {71, 13, 96}, {71, 14, 97}, {71, 16, 99}, {71, 17, 100}, {71, 19, 101}, {72, 20, 103}, {72, 22, 104}, {72, 23, 105},
    {72, 24, 106}, {72, 26, 108}, {72, 27, 109}, {72, 28, 110}, {72, 29, 111}, {72, 31, 112}, {72, 32, 113}, {72, 33, 115},
    {72, 35, 116}, {72, 36, 117}, {72, 37, 118}, {72, 38, 119}, {72, 40, 120}, {72, 41, 121}, {71, 42, 122}, {71, 44, 122},
    {71, 45, 123}, {71, 46, 124}, {71, 47, 125}, {70, 48, 126}, {70, 50, 126}, {70, 51, 127}, {70, 52, 128}, {69, 53, 129},
    {69, 55, 129}, {69, 56, 130}, {68, 57, 131}, {68, 58, 131}, {68, 59, 132}, {67, 61, 132}, {67, 62, 133}, {66, 63, 133},
    {66, 64, 134}, {66, 65, 134}, {65, 66, 135}, {65, 68, 135}, {64, 69, 136}, {64, 70, 136}, {63, 71, 136}, {63, 72, 137},
    {62, 73, 137}, {62, 74, 137}, {62, 76, 138}, {61, 77, 138}, {61, 78, 138}, {60, 79, 138}, {60, 80, 139}, {59, 81, 139},
    {59, 82, 139}, {58, 83, 139}, {58, 84, 140}, {57, 85, 140}, {57, 86, 140}, {56, 88, 140}, {56, 89, 140}, {55, 90, 140},
    {55, 91, 141}, {54, 92, 141}, {54, 93, 141}, {53, 94, 141}, {53, 95, 141}, {52, 96, 141}, {52, 97, 141}, {51, 98, 141},
    {51, 99, 141}, {50, 100, 142}, {50, 101, 142}, {49, 102, 142}, {49, 103, 142}, {49, 104, 142}, {48, 105, 142}, {48, 106, 142},
    {47, 107, 142}, {47, 108, 142}, {46, 109, 142}, {46, 110, 142}, {46, 111, 142}, {45, 112, 142}, {45, 113, 142}, {44, 113, 142},
    {44, 114, 142}, {44, 115, 142}, {43, 116, 142}, {43, 117, 142}, {42, 118, 142}, {42, 119, 142}, {42, 120, 142}, {41, 121, 142},
    {41, 122, 142}, {41, 123, 142}, {40, 124, 142}, {40, 125, 142}, {39, 126, 142}, {39, 127, 142}, {39, 128, 142}, {38, 129, 142},
    {38, 130, 142}, {38, 130, 142}, {37, 131, 142}, {37, 132, 142}, {37, 133, 142}, {36, 134, 142}, {36, 135, 142}, {35, 136, 142},
    {35, 137, 142}, {35, 138, 141}, {34, 139, 141}, {34, 140, 141}, {34, 141, 141}, {33, 142, 141}, {33, 143, 141}, {33, 144, 141},
    {33, 145, 140}, {32, 146, 140}, {32, 146, 140}, {32, 147, 140}, {31, 148, 140}, {31, 149, 139}, {31, 150, 139}, {31, 151, 139},
    {31, 152, 139}, {31, 153, 138}, {31, 154, 138}, {30, 155, 138}, {30, 156, 137}, {30, 157, 137}, {31, 158, 137}, {31, 159, 136},
    {31, 160, 136}, {31, 161, 136}, {31, 161, 135}, {31, 162, 135}, {32, 163, 134}, {32, 164, 134}, {33, 165, 133}, {33, 166, 133},
    {34, 167, 133}, {34, 168, 132}, {35, 169, 131}, {36, 170, 131}, {37, 171, 130}, {37, 172, 130}, {38, 173, 129}, {39, 173, 129},
    {40, 174, 128}, {41, 175, 127}, {42, 176, 127}, {44, 177, 126}, {45, 178, 125}, {46, 179, 124}, {47, 180, 124}, {49, 181, 123},
    {50, 182, 122}, {52, 182, 121}, {53, 183, 121}, {55, 184, 120}, {56, 185, 119}, {58, 186, 118}, {59, 187, 117}, {61, 188, 116},
    {63, 188, 115}, {64, 189, 114}, {66, 190, 113}, {68, 191, 112}, {70, 192, 111}, {72, 193, 110}, {74, 193, 109}, {76, 194, 108},
    {78, 195, 107}, {80, 196, 106}, {82, 197, 105}, {84, 197, 104}, {86, 198, 103}, {88, 199, 101}, {90, 200, 100}, {92, 200, 99},
    {94, 201, 98}, {96, 202, 96}, {99, 203, 95}, {101, 203, 94}, {103, 204, 92}, {105, 205, 91}, {108, 205, 90}, {110, 206, 88},
    {112, 207, 87}, {115, 208, 86}, {117, 208, 84}, {119, 209, 83}, {122, 209, 81}, {124, 210, 80}, {127, 211, 78}, {129, 211, 77},
    {132, 212, 75}, {134, 213, 73}, {137, 213, 72}, {139, 214, 70}, {142, 214, 69}, {144, 215, 67}, {147, 215, 65}, {149, 216, 64},
    {152, 216, 62}, {155, 217, 60}, {157, 217, 59}, {160, 218, 57}, {162, 218, 55}, {165, 219, 54}, {168, 219, 52}, {170, 220, 50},
    {173, 220, 48}, {176, 221, 47}, {178, 221, 45}, {181, 222, 43}, {184, 222, 41}, {186, 222, 40}, {189, 223, 38}, {192, 223, 37},
    {194, 223, 35}, {197, 224, 33}, {200, 224, 32}, {202, 225, 31}, {205, 225, 29}, {208, 225, 28}, {210, 226, 27}, {213, 226, 26},
    {216, 226, 25}, {218, 227, 25}, {221, 227, 24}, {223, 227, 24}, {226, 228, 24}, {229, 228, 25}, {231, 228, 25}, {234, 229, 26},
    {236, 229, 27}, {239, 229, 28}, {241, 229, 29}, {244, 230, 30}, {246, 230, 32}, {248, 230, 33}, {251, 231, 35}, {253, 231, 37},
};

// Luminance ratios within this of a 1-2-5 step count as on it: float
// rounding of a round luminance must not add a whole step to the range.
constexpr double step_tolerance = 1e-6;

// mantissa * 10^exponent as the double nearest to it (pow with a negative
// exponent gives 10^-k rounded twice; both factors are exact up to 10^22).
double step_value(double mantissa, int exponent) {
  return exponent >= 0 ? mantissa * std::pow(10.0, exponent) : mantissa / std::pow(10.0, -exponent);
}

constexpr int series[] = {1, 2, 5};

// The largest 1-2-5 step at or below v (within the tolerance).
double step_floor(double v) {
  // From a decade above, so that a value a hair under a step finds it.
  int exponent = static_cast<int>(std::floor(std::log10(v))) + 1;
  for (int attempt = 0; attempt < 4; ++attempt, --exponent) {
    for (int i = 2; i >= 0; --i) {
      const double step = step_value(series[i], exponent);
      if (step <= v * (1.0 + step_tolerance)) return step;
    }
  }
  return v;  // unreachable for finite positive v
}

// The smallest 1-2-5 step at or above v (within the tolerance).
double step_ceil(double v) {
  // From a decade below, in case log10 rounds up across a power of ten.
  int exponent = static_cast<int>(std::floor(std::log10(v))) - 1;
  for (int attempt = 0; attempt < 4; ++attempt, ++exponent) {
    for (int i = 0; i < 3; ++i) {
      const double step = step_value(series[i], exponent);
      if (step >= v * (1.0 - step_tolerance)) return step;
    }
  }
  return v;
}

double step_below(double step) { return step_floor(step * (1.0 - 10 * step_tolerance)); }
double step_above(double step) { return step_ceil(step * (1.0 + 10 * step_tolerance)); }

// One series of round values. Logarithmic: `decades` 0 is 1-2-5 in every
// decade, k > 0 the powers of ten whose exponent k divides. Linear: the
// multiples of mantissa * 10^exponent.
struct RoundSeries {
  FalseColorScale scale = FalseColorScale::logarithmic;
  int decades = 0;
  int mantissa = 1, exponent = 0;

  // The series' values from the largest at or below `low` to the smallest
  // at or above `high` (within the tolerance), increasing.
  std::vector<double> covering(double low, double high) const {
    std::vector<double> values;
    if (scale == FalseColorScale::linear) {
      const double step = step_value(mantissa, exponent);
      const double span = high - low;
      const double first = std::floor(low / step + span / step * step_tolerance);
      const double last = std::ceil(high / step - span / step * step_tolerance);
      for (double k = first; k <= last; k += 1.0) values.push_back(step_value(k * mantissa, exponent));
      return values;
    }
    const int from = static_cast<int>(std::floor(std::log10(low))) - std::max(decades, 1) - 1;
    const int to = static_cast<int>(std::floor(std::log10(high))) + std::max(decades, 1) + 1;
    std::vector<double> all;
    for (int e = from; e <= to; ++e) {
      if (decades == 0) {
        for (int m : series) all.push_back(step_value(m, e));
      } else if (e % decades == 0) {
        all.push_back(step_value(1, e));
      }
    }
    auto below = std::find_if(all.rbegin(), all.rend(), [&](double v) { return v <= low * (1.0 + step_tolerance); });
    auto above = std::find_if(all.begin(), all.end(), [&](double v) { return v >= high * (1.0 - step_tolerance); });
    if (below == all.rend() || above == all.end()) return values;
    values.assign(all.begin() + (all.rend() - below - 1), above + 1);
    return values;
  }

  // The range's ends and the series' values strictly between them.
  std::vector<double> between(double min, double max) const {
    std::vector<double> values{min};
    const bool linear = scale == FalseColorScale::linear;
    const double margin = (max - min) * step_tolerance;
    for (double v : covering(min, max)) {
      const bool inside = linear ? v > min + margin && v < max - margin
                                 : v > min * (1.0 + step_tolerance) && v < max * (1.0 - step_tolerance);
      if (inside) values.push_back(v);
    }
    values.push_back(max);
    return values;
  }

  // The next coarser series, or false when there is none left.
  bool coarsen() {
    if (scale == FalseColorScale::logarithmic) {
      ++decades;
      return decades < 1000;
    }
    if (mantissa == 5) {
      mantissa = 1;
      ++exponent;
    } else {
      mantissa = mantissa == 1 ? 2 : 5;
    }
    return exponent < 330;
  }
};

// The finest series for a range: linear steps start a decade below the
// span divided by the steps, so none finer could fit.
RoundSeries finest_series(double min, double max, FalseColorScale scale, int steps) {
  RoundSeries s;
  s.scale = scale;
  if (scale == FalseColorScale::linear)
    s.exponent = static_cast<int>(std::floor(std::log10((max - min) / steps))) - 1;
  return s;
}

void validate_steps(int steps) {
  if (steps < 1 || steps > max_legend_steps)
    throw InvalidSetting("--steps", fmt::format("expected 1 to {} legend steps, got {}", max_legend_steps, steps));
}

// The palette entry for a position on the scale, 0 .. 1.
std::size_t palette_index(double t) {
  if (!(t > 0.0)) return 0;
  if (t >= 1.0) return 255;
  return static_cast<std::size_t>(std::lround(t * 255.0));
}

std::array<std::uint8_t, 3> entry(std::size_t index) {
  return {viridis[index][0], viridis[index][1], viridis[index][2]};
}

void validate_contours(int contours) {
  if (contours < 0 || contours > max_contours)
    throw InvalidSetting("--contours",
                         fmt::format("expected 0 to {} contour lines, got {}", max_contours, contours));
}

}  // namespace

void validate_false_color_range(double min, double max, FalseColorScale scale) {
  const bool linear = scale == FalseColorScale::linear;
  if (!(std::isfinite(min) && std::isfinite(max) && (linear ? min >= 0.0 : min > 0.0) && max > min))
    throw InvalidSetting("--range",
                         linear ? fmt::format("expected MIN,MAX in cd/m² with 0 <= MIN < MAX, got {},{}", min, max)
                                : fmt::format("expected MIN,MAX in cd/m² with 0 < MIN < MAX, got {},{} (the scale "
                                              "is logarithmic, so MIN must be positive)",
                                              min, max));
}

std::pair<double, double> automatic_range(const LuminanceSummary& summary) {
  if (summary.pixels <= 0 || !(summary.max > 0.0) || !std::isfinite(summary.max)) return {1.0, 10.0};
  const double floor = summary.logmean > 0.0 ? summary.logmean / 1000.0 : summary.max / 1000.0;
  const double low = std::min(std::max(summary.min, floor), summary.max);
  double min = step_floor(low);
  double max = step_ceil(summary.max);
  if (!(min < max)) {
    min = step_below(min);
    max = step_above(max);
  }
  return {min, max};
}

std::vector<double> legend_values(double min, double max, FalseColorScale scale, int steps) {
  validate_false_color_range(min, max, scale);
  validate_steps(steps);
  RoundSeries s = finest_series(min, max, scale, steps);
  do {
    std::vector<double> values = s.between(min, max);
    if (static_cast<int>(values.size()) - 1 <= steps) return values;
  } while (s.coarsen());
  return {min, max};
}

int legend_intervals(const FalseColorSettings& settings) {
  validate_contours(settings.contours);
  if (settings.steps) {
    validate_steps(*settings.steps);
    return *settings.steps;
  }
  return settings.contours > 0 ? std::min(settings.contours + 1, max_legend_steps) : default_legend_steps;
}

double FalseColorMap::position(double luminance) const {
  if (scale == FalseColorScale::linear) return std::clamp((luminance - min) / (max - min), 0.0, 1.0);
  if (!(luminance > 0.0)) return 0.0;
  const double log_min = std::log10(min);
  return std::clamp((std::log10(luminance) - log_min) / (std::log10(max) - log_min), 0.0, 1.0);
}

std::array<std::uint8_t, 3> FalseColorMap::colour(double luminance) const {
  if (!(luminance >= 0.0)) return {0, 0, 0};
  return entry(palette_index(position(luminance)));
}

FalseColorMap false_color_map(const FalseColorSettings& settings, const LuminanceSummary& summary) {
  const int steps = legend_intervals(settings);
  FalseColorMap map;
  map.scale = settings.scale;
  if (settings.range) {
    map.min = settings.range->first;
    map.max = settings.range->second;
    map.values = legend_values(map.min, map.max, map.scale, steps);
    return map;
  }
  double low = 0.0, high = 1.0;
  if (map.scale == FalseColorScale::logarithmic) {
    std::tie(low, high) = automatic_range(summary);
  } else if (summary.pixels > 0 && summary.max > 0.0 && std::isfinite(summary.max)) {
    high = summary.max;
  }
  RoundSeries s = finest_series(low, high, map.scale, steps);
  RoundSeries decades;
  decades.decades = 1;
  do {
    // Linear: the multiples of the step that cover the picture. Log: the
    // 1-2-5 range itself, or on a series of decades that range widened to
    // whole decades, with the series' values between.
    std::vector<double> values = s.covering(low, high);
    if (map.scale == FalseColorScale::logarithmic && s.decades > 0) {
      const std::vector<double> ends = decades.covering(low, high);
      values = s.between(ends.front(), ends.back());
    }
    // A range that collapses onto one value (a uniform picture on a coarse
    // series) takes the series' neighbours.
    if (values.size() < 2) continue;
    if (static_cast<int>(values.size()) - 1 <= steps) {
      map.min = values.front();
      map.max = values.back();
      map.values = std::move(values);
      return map;
    }
  } while (s.coarsen());
  map.min = low;
  map.max = high;
  map.values = {low, high};
  return map;
}

std::vector<double> contour_levels(const FalseColorMap& map, int contours) {
  validate_contours(contours);
  if (contours == 0 || map.values.size() < 3) return {};
  return {map.values.begin() + 1, map.values.end() - 1};
}

std::string legend_label(double value) {
  if (value == 0.0) return "0";
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // The shortest digits that read back as the value, laid out by hand:
  // printf's %g would give "1e+06", or trailing zeros at a fixed precision.
  char buffer[64];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, std::fabs(value), std::chars_format::scientific);
  const std::string_view text(buffer, static_cast<std::size_t>(written.ptr - buffer));
  const std::size_t e = text.find('e');
  const std::string_view mantissa = text.substr(0, e);
  int exponent = 0;
  std::from_chars(text.data() + e + 1 + (text[e + 1] == '+' ? 1 : 0), text.data() + text.size(), exponent);
  std::string digits;
  for (char c : mantissa)
    if (c != '.') digits.push_back(c);
  std::string label;
  if (value < 0) label.push_back('-');
  const double magnitude = std::fabs(value);
  if (magnitude >= 1e-4 && magnitude < 1e6) {
    if (exponent < 0) {
      label.append("0.");
      label.append(static_cast<std::size_t>(-exponent - 1), '0');
      label.append(digits);
    } else {
      const auto whole = static_cast<std::size_t>(exponent) + 1;
      label.append(digits, 0, std::min(whole, digits.size()));
      if (digits.size() < whole) label.append(whole - digits.size(), '0');
      if (digits.size() > whole) {
        label.push_back('.');
        label.append(digits, whole, std::string::npos);
      }
    }
  } else {
    label.append(mantissa);
    label.push_back('e');
    label.append(std::to_string(exponent));
  }
  return label;
}

std::array<std::uint8_t, 3> false_color(double luminance, double min, double max) {
  FalseColorMap map;
  map.min = min;
  map.max = max;
  return map.colour(luminance);
}

std::array<std::uint8_t, 3> contrasting_colour(std::array<std::uint8_t, 3> colour) {
  TransferFunction srgb;
  const double y = 0.2126 * srgb.decode(colour[0] / 255.0) + 0.7152 * srgb.decode(colour[1] / 255.0) +
                   0.0722 * srgb.decode(colour[2] / 255.0);
  // (Y + 0.05) / 0.05 against black equals 1.05 / (Y + 0.05) against white at Y = 0.179.
  if (y > 0.179) return {0, 0, 0};
  return {255, 255, 255};
}

namespace {

// The binomial kernel of METHOD.md §6, (1 4 6 4 1) / 16.
constexpr std::array<double, 2 * contour_filter_radius + 1> filter_weights{1.0 / 16, 4.0 / 16, 6.0 / 16, 4.0 / 16,
                                                                           1.0 / 16};

std::int64_t checked_width(std::int64_t width, std::int64_t height, const FalseColorMap& map,
                           const FalseColorStyle& style) {
  if (width < 1 || height < 1)
    throw std::invalid_argument(fmt::format("FalseColorWriter: the picture must be at least 1x1, got {}x{}", width,
                                            height));
  validate_false_color_range(map.min, map.max, map.scale);
  validate_contours(style.contours);
  if (map.values.empty()) throw std::invalid_argument("FalseColorWriter: the map has no legend values");
  if (style.legend_size && *style.legend_size < 1)
    throw InvalidSetting(style.legend == LegendPlacement::right ? "--legend-width" : "--legend-height",
                         fmt::format("expected at least 1 pixel, got {}", *style.legend_size));
  return width;
}

std::vector<double> logarithms(const std::vector<double>& values) {
  std::vector<double> logs;
  for (double v : values) logs.push_back(v > 0.0 ? std::log10(v) : -std::numeric_limits<double>::infinity());
  return logs;
}

const char* scale_name(FalseColorScale scale) {
  return scale == FalseColorScale::linear ? "linear" : "logarithmic";
}

}  // namespace

FalseColorWriter::FalseColorWriter(ByteSink& output, std::int64_t width, std::int64_t height, FalseColorMap map,
                                   FalseColorStyle style)
    : width_(checked_width(width, height, map, style)),
      height_(height),
      map_(std::move(map)),
      style_(std::move(style)),
      levels_(contour_levels(map_, style_.contours)),
      log_levels_(logarithms(levels_)) {
  if (style_.legend != LegendPlacement::none) {
    LegendRequest request;
    request.placement = style_.legend;
    request.width = style_.legend == LegendPlacement::right ? style_.legend_size.value_or(legend_width(width_)) : width_;
    request.height = style_.legend == LegendPlacement::right ? height_ : style_.legend_size.value_or(0);
    request.unit = style_.unit;
    request.no_data = style_.no_data_in_legend;
    band_ = std::make_unique<LegendBand>(legend_layout(request, map_));
  }
  png::WriterSettings settings;
  settings.width = total_width();
  settings.height = total_height();
  settings.bits = 8;
  if (!style_.software.empty()) settings.text.emplace_back("Software", style_.software);
  settings.text.emplace_back(
      "Description",
      fmt::format("false colour: luminance from {} to {} {} on a {} scale (viridis){}{}", legend_label(map_.min),
                  legend_label(map_.max), style_.unit, scale_name(map_.scale),
                  !band_   ? std::string()
                  : bottom() ? fmt::format(", legend in the bottom {} rows", band_->layout().height)
                             : fmt::format(", legend in the right {} columns", band_->layout().width),
                  levels_.empty() ? "" : fmt::format(", {} contour lines", levels_.size())));
  writer_ = png::make_writer(output, settings);
  // Ring slots are y % window: a picture with fewer rows than the ring
  // uses only as many, and a very wide one (2^22 x 1) would otherwise pay
  // for seven rows it never has.
  const auto columns = static_cast<std::size_t>(width_);
  const auto rows_used = [this](std::size_t slots) {
    return std::min(slots, static_cast<std::size_t>(std::max<std::int64_t>(height_, 0)));
  };
  for (std::size_t slot = 0; slot < rows_used(window); ++slot) luminance_[slot].resize(columns);
  if (!levels_.empty()) {
    for (std::size_t slot = 0; slot < rows_used(window); ++slot) {
      sum_[slot].resize(columns);
      weight_[slot].resize(columns);
    }
    for (std::size_t slot = 0; slot < rows_used(bands_.size()); ++slot) bands_[slot].resize(columns);
    logs_.resize(columns);
  }
  out_.resize(static_cast<std::size_t>(total_width()) * 3);
}

FalseColorWriter::~FalseColorWriter() = default;

const LegendLayout& FalseColorWriter::legend() const {
  static const LegendLayout none;
  return band_ ? band_->layout() : none;
}

int FalseColorWriter::contour_band(double filtered_log) const {
  return static_cast<int>(std::upper_bound(log_levels_.begin(), log_levels_.end(), filtered_log) -
                          log_levels_.begin());
}

void FalseColorWriter::observe(const RenderedRow& row) {
  if (finished_) throw std::logic_error("FalseColorWriter: a row after finish()");
  if (row.y != received_ || row.y >= height_)
    throw std::logic_error(fmt::format("FalseColorWriter: expected row {} of {}, got row {}", received_, height_,
                                       row.y));
  if (row.luminance.size() != static_cast<std::size_t>(width_))
    throw std::logic_error(fmt::format("FalseColorWriter: expected {} luminances a row, got {}", width_,
                                       row.luminance.size()));
  const auto slot = static_cast<std::size_t>(row.y % static_cast<std::int64_t>(window));
  std::vector<double>& stored = luminance_[slot];
  for (std::size_t x = 0; x < stored.size(); ++x) {
    const double l = row.luminance[x];
    const bool outside = style_.outside && style_.outside(static_cast<std::int64_t>(x), row.y);
    // NaN marks no data; black (NaN, negative) is kept as -1.
    stored[x] = (outside || l == 0.0) ? std::numeric_limits<double>::quiet_NaN() : (l >= 0.0 ? l : -1.0);
  }
  if (!levels_.empty()) {
    // The horizontal half of the filter, over the pixels with data.
    std::vector<double>& sum = sum_[slot];
    std::vector<double>& weight = weight_[slot];
    const auto width = static_cast<std::int64_t>(stored.size());
    // One logarithm a pixel, NaN where it has no data (or +Inf).
    for (std::size_t x = 0; x < stored.size(); ++x) {
      const double l = stored[x];
      logs_[x] = l > 0.0 && !std::isinf(l) ? std::log10(l) : std::numeric_limits<double>::quiet_NaN();
    }
    for (std::int64_t x = 0; x < width; ++x) {
      double s = 0.0, w = 0.0;
      for (std::int64_t i = -contour_filter_radius; i <= contour_filter_radius; ++i) {
        const std::int64_t column = x + i;
        if (column < 0 || column >= width) continue;
        const double log_l = logs_[static_cast<std::size_t>(column)];
        if (std::isnan(log_l)) continue;
        const double k = filter_weights[static_cast<std::size_t>(i + contour_filter_radius)];
        s += k * log_l;
        w += k;
      }
      sum[static_cast<std::size_t>(x)] = s;
      weight[static_cast<std::size_t>(x)] = w;
    }
  }
  ++received_;
  advance();
}

void FalseColorWriter::advance() {
  // Row y's filtered value needs the rows down to y + radius; its contour
  // needs the filtered row below it. A row goes out before the next is
  // filtered, so that the ring of three filtered rows still holds the one
  // above it.
  for (;;) {
    if (emitted_ < filtered_ && (emitted_ + 1 < filtered_ || filtered_ == height_)) {
      emit_row(emitted_++);
    } else if (filtered_ < height_ && (filtered_ + contour_filter_radius < received_ || received_ == height_)) {
      filter_row(filtered_++);
    } else {
      return;
    }
  }
}

void FalseColorWriter::filter_row(std::int64_t y) {
  if (levels_.empty()) return;
  std::vector<int>& bands = bands_[static_cast<std::size_t>(y % 3)];
  const std::vector<double>& own = luminance_[static_cast<std::size_t>(y % static_cast<std::int64_t>(window))];
  for (std::size_t x = 0; x < bands.size(); ++x) {
    const double l = own[x];
    if (!(l >= 0.0)) {
      bands[x] = -1;
      continue;
    }
    double s = 0.0, w = 0.0;
    for (std::int64_t j = -contour_filter_radius; j <= contour_filter_radius; ++j) {
      const std::int64_t row = y + j;
      if (row < 0 || row >= received_) continue;
      const auto slot = static_cast<std::size_t>(row % static_cast<std::int64_t>(window));
      const double k = filter_weights[static_cast<std::size_t>(j + contour_filter_radius)];
      s += k * sum_[slot][x];
      w += k * weight_[slot][x];
    }
    // A pixel with data but none finite and positive around it (+Inf) takes
    // its own band.
    bands[x] = w > 0.0 ? contour_band(s / w) : contour_band(std::log10(l));
  }
}

void FalseColorWriter::emit_row(std::int64_t y) {
  const std::vector<double>& luminance = luminance_[static_cast<std::size_t>(y % static_cast<std::int64_t>(window))];
  const auto width = static_cast<std::size_t>(width_);
  const bool contours = !levels_.empty();
  const std::vector<int>* above = contours && y > 0 ? &bands_[static_cast<std::size_t>((y - 1) % 3)] : nullptr;
  const std::vector<int>* below = contours && y + 1 < filtered_ ? &bands_[static_cast<std::size_t>((y + 1) % 3)]
                                                                 : nullptr;
  const std::vector<int>* bands = contours ? &bands_[static_cast<std::size_t>(y % 3)] : nullptr;
  for (std::size_t x = 0; x < width; ++x) {
    const double l = luminance[x];
    std::array<std::uint8_t, 3> colour = std::isnan(l) ? no_data_colour : map_.colour(l);
    if (bands && l >= 0.0) {
      // Pixels without data or black (band -1) carry no luminance to
      // cross, so they draw no line.
      const int band = (*bands)[x];
      auto lower = [band](int neighbour) { return neighbour >= 0 && neighbour < band; };
      const bool on_contour = (x > 0 && lower((*bands)[x - 1])) || (x + 1 < width && lower((*bands)[x + 1])) ||
                              (above && lower((*above)[x])) || (below && lower((*below)[x]));
      if (on_contour) colour = contrasting_colour(colour);
    }
    std::copy(colour.begin(), colour.end(), &out_[x * 3]);
  }
  if (band_ && !bottom()) band_->row(y, std::span<std::uint8_t>(out_).subspan(width * 3));
  writer_->write_row(std::as_bytes(std::span<const std::uint8_t>(out_)));
}

void FalseColorWriter::finish() {
  if (finished_) throw std::logic_error("FalseColorWriter: finish() twice");
  if (received_ != height_)
    throw std::logic_error(fmt::format("FalseColorWriter: finish() after {} of {} rows", received_, height_));
  finished_ = true;
  advance();
  if (bottom()) {
    for (std::int64_t y = 0; y < band_->layout().height; ++y) {
      band_->row(y, out_);
      writer_->write_row(std::as_bytes(std::span<const std::uint8_t>(out_)));
    }
  }
  writer_->finish();
}

}  // namespace wardtone
