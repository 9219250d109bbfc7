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

// 10^exponent as the double nearest to it (pow with a negative exponent
// gives 10^-k rounded twice).
double step_value(int mantissa, int exponent) {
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

// The double nearest to v rounded to `digits` significant decimal digits:
// through text, so that 0.32 is the double that prints as 0.32.
double round_significant(double v, int digits) {
  char buffer[64];
  auto written = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::scientific, digits - 1);
  double rounded = v;
  std::from_chars(buffer, written.ptr, rounded, std::chars_format::scientific);
  return rounded;
}

bool strictly_increasing(const std::vector<double>& values) {
  return std::adjacent_find(values.begin(), values.end(), [](double a, double b) { return !(a < b); }) ==
         values.end();
}

// The palette entry for a luminance on the range's log scale; the caller has
// sorted out NaN and negative values.
std::size_t palette_index(double luminance, double log_min, double inverse_log_span) {
  const double t = (std::log10(luminance) - log_min) * inverse_log_span;  // -inf for 0, +inf for +Inf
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

void validate_false_color_range(double min, double max) {
  if (!(std::isfinite(min) && std::isfinite(max) && min > 0.0 && max > min))
    throw InvalidSetting("--range", fmt::format("expected MIN,MAX in cd/m² with 0 < MIN < MAX, got {},{} (the scale "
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

std::pair<double, double> false_color_range(const FalseColorSettings& settings, const LuminanceSummary& summary) {
  validate_contours(settings.contours);
  if (settings.range) {
    validate_false_color_range(settings.range->first, settings.range->second);
    return *settings.range;
  }
  return automatic_range(summary);
}

std::vector<double> legend_values(double min, double max, int steps) {
  validate_false_color_range(min, max);
  if (steps < 2 || steps > 10000)
    throw std::invalid_argument(fmt::format("legend_values: expected 2 to 10000 steps, got {}", steps));
  const double ratio = max / min;
  std::vector<double> exact(static_cast<std::size_t>(steps));
  for (int i = 0; i < steps; ++i) exact[static_cast<std::size_t>(i)] = min * std::pow(ratio, static_cast<double>(i) / (steps - 1));
  exact.front() = min;
  exact.back() = max;
  for (int digits = 2; digits <= 17; ++digits) {
    std::vector<double> rounded = exact;
    for (std::size_t i = 1; i + 1 < rounded.size(); ++i) rounded[i] = round_significant(exact[i], digits);
    if (strictly_increasing(rounded)) return rounded;
  }
  return exact;  // a range so narrow that neighbouring doubles meet; nothing to round
}

int legend_steps(int contours) {
  validate_contours(contours);
  if (contours == 0) return default_legend_steps;
  const int bands = contours + 1;
  const int per_band = (default_legend_steps - 1 + bands - 1) / bands;  // ceil(7 / bands)
  return per_band * bands + 1;
}

std::vector<double> contour_levels(double min, double max, int contours) {
  const int steps = legend_steps(contours);
  if (contours == 0) return {};
  const std::vector<double> values = legend_values(min, max, steps);
  const int per_band = (steps - 1) / (contours + 1);
  std::vector<double> levels;
  for (int j = 1; j <= contours; ++j) levels.push_back(values[static_cast<std::size_t>(j * per_band)]);
  return levels;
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
  if (!(luminance >= 0.0)) return {0, 0, 0};
  const double log_min = std::log10(min);
  return entry(palette_index(luminance, log_min, 1.0 / (std::log10(max) - log_min)));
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

std::int64_t checked_width(std::int64_t width, std::int64_t height, std::pair<double, double> range, int contours) {
  if (width < 1 || height < 1)
    throw std::invalid_argument(fmt::format("FalseColorWriter: the picture must be at least 1x1, got {}x{}", width,
                                            height));
  validate_false_color_range(range.first, range.second);
  validate_contours(contours);
  return width;
}

LegendLayout layout_for(std::int64_t width, std::pair<double, double> range, int contours) {
  const std::vector<double> values = legend_values(range.first, range.second, legend_steps(contours));
  return legend_layout(width, values, range.first, range.second);
}

}  // namespace

FalseColorWriter::FalseColorWriter(ByteSink& output, std::int64_t width, std::int64_t height,
                                   std::pair<double, double> range, int contours, std::string software)
    : width_(checked_width(width, height, range, contours)),
      height_(height),
      min_(range.first),
      max_(range.second),
      levels_(contour_levels(range.first, range.second, contours)),
      band_(layout_for(width, range, contours)) {
  png::WriterSettings settings;
  settings.width = width_;
  settings.height = total_height();
  settings.bits = 8;
  if (!software.empty()) settings.text.emplace_back("Software", std::move(software));
  settings.text.emplace_back(
      "Description", fmt::format("false colour: luminance from {} to {} {} on a logarithmic scale (viridis), "
                                 "legend in the bottom {} rows{}",
                                 legend_label(min_), legend_label(max_), luminance_unit, band_.layout().height,
                                 levels_.empty() ? "" : fmt::format(", {} contour lines", levels_.size())));
  writer_ = png::make_writer(output, settings);
  const auto columns = static_cast<std::size_t>(width_);
  for (auto& row : luminance_) row.resize(columns);
  if (!levels_.empty())
    for (auto& row : bands_) row.resize(columns);
  out_.resize(columns * 3);
}

FalseColorWriter::~FalseColorWriter() = default;

int FalseColorWriter::contour_band(double luminance) const {
  if (!(luminance >= 0.0)) return -1;
  return static_cast<int>(std::upper_bound(levels_.begin(), levels_.end(), luminance) - levels_.begin());
}

void FalseColorWriter::observe(const RenderedRow& row) {
  if (finished_) throw std::logic_error("FalseColorWriter: a row after finish()");
  if (row.y != received_ || row.y >= height_)
    throw std::logic_error(fmt::format("FalseColorWriter: expected row {} of {}, got row {}", received_, height_,
                                       row.y));
  if (row.luminance.size() != static_cast<std::size_t>(width_))
    throw std::logic_error(fmt::format("FalseColorWriter: expected {} luminances a row, got {}", width_,
                                       row.luminance.size()));
  const auto slot = static_cast<std::size_t>(row.y % 3);
  std::copy(row.luminance.begin(), row.luminance.end(), luminance_[slot].begin());
  if (!levels_.empty())
    for (std::size_t x = 0; x < row.luminance.size(); ++x) bands_[slot][x] = contour_band(row.luminance[x]);
  ++received_;
  // A row goes out once the row below it is known.
  if (received_ >= 2) emit_row(received_ - 2);
}

void FalseColorWriter::emit_row(std::int64_t y) {
  const auto slot = static_cast<std::size_t>(y % 3);
  const std::vector<double>& luminance = luminance_[slot];
  const double log_min = std::log10(min_);
  const double inverse_log_span = 1.0 / (std::log10(max_) - log_min);
  const auto width = static_cast<std::size_t>(width_);
  const std::vector<int>* above = y > 0 ? &bands_[static_cast<std::size_t>((y - 1) % 3)] : nullptr;
  const std::vector<int>* below = y + 1 < received_ ? &bands_[static_cast<std::size_t>((y + 1) % 3)] : nullptr;
  const std::vector<int>& bands = bands_[slot];
  for (std::size_t x = 0; x < width; ++x) {
    const double l = luminance[x];
    std::array<std::uint8_t, 3> colour{0, 0, 0};
    if (l >= 0.0) {
      colour = entry(palette_index(l, log_min, inverse_log_span));
      if (!levels_.empty()) {
        // Invalid neighbours (band -1) carry no luminance to cross, so
        // they draw no line.
        const int band = bands[x];
        auto lower = [band](int neighbour) { return neighbour >= 0 && neighbour < band; };
        const bool on_contour = (x > 0 && lower(bands[x - 1])) || (x + 1 < width && lower(bands[x + 1])) ||
                                (above && lower((*above)[x])) || (below && lower((*below)[x]));
        if (on_contour) colour = contrasting_colour(colour);
      }
    }
    std::copy(colour.begin(), colour.end(), &out_[x * 3]);
  }
  writer_->write_row(std::as_bytes(std::span<const std::uint8_t>(out_)));
}

void FalseColorWriter::finish() {
  if (finished_) throw std::logic_error("FalseColorWriter: finish() twice");
  if (received_ != height_)
    throw std::logic_error(fmt::format("FalseColorWriter: finish() after {} of {} rows", received_, height_));
  finished_ = true;
  emit_row(height_ - 1);
  for (std::int64_t y = 0; y < band_.layout().height; ++y) {
    band_.row(y, out_);
    writer_->write_row(std::as_bytes(std::span<const std::uint8_t>(out_)));
  }
  writer_->finish();
}

}  // namespace wardtone
