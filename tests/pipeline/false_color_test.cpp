// SPDX-License-Identifier: MIT
#include "pipeline/false_color.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/picture_info.hpp"
#include "support/png_decode.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

namespace fs = std::filesystem;
using Rgb = std::array<std::uint8_t, 3>;

// viridis entries 0, 64, 191 and 255 as 8-bit codes (matplotlib's table,
// round(255 v)), written out here so that a slip in the table shows.
constexpr Rgb viridis_0{68, 1, 84};
constexpr Rgb viridis_64{59, 82, 139};
constexpr Rgb viridis_191{92, 200, 99};
constexpr Rgb viridis_255{253, 231, 37};
constexpr Rgb black{0, 0, 0};
constexpr Rgb white{255, 255, 255};

const double not_a_number = std::numeric_limits<double>::quiet_NaN();
const double infinity = std::numeric_limits<double>::infinity();

LuminanceSummary summary_of(double min, double max, double logmean, std::int64_t pixels = 100) {
  LuminanceSummary summary;
  summary.pixels = pixels;
  summary.positive_pixels = pixels;
  summary.min = min;
  summary.max = max;
  summary.logmean = logmean;
  summary.mean = max;
  return summary;
}

TEST(FalseColorRange, AutomaticRangeRoundsOutwardOntoOneTwoFive) {
  EXPECT_EQ(automatic_range(summary_of(1.0, 10000.0, 100.0)), std::make_pair(1.0, 10000.0));
  EXPECT_EQ(automatic_range(summary_of(0.3, 7000.0, 80.0)), std::make_pair(0.2, 10000.0));
  EXPECT_EQ(automatic_range(summary_of(1.5, 1900.0, 80.0)), std::make_pair(1.0, 2000.0));
  EXPECT_EQ(automatic_range(summary_of(0.07, 3.0, 1.0)), std::make_pair(0.05, 5.0));
}

TEST(FalseColorRange, FloatRoundingOfARoundLuminanceAddsNoStep) {
  // 179 * float(L / 179) is a little off L; a range of 0.5 to 20000 would be wrong.
  EXPECT_EQ(automatic_range(summary_of(0.99999994, 10000.0008, 100.0)), std::make_pair(1.0, 10000.0));
}

TEST(FalseColorRange, ZerosAndNearBlackPixelsAreCutAtLogmeanOverAThousand) {
  // Zero pixels (a fisheye's corners): the floor is logmean / 1000 = 0.05.
  EXPECT_EQ(automatic_range(summary_of(0.0, 900.0, 50.0)), std::make_pair(0.05, 1000.0));
  // One near-black pixel would stretch the scale over nine decades.
  EXPECT_EQ(automatic_range(summary_of(1e-9, 500.0, 10.0)), std::make_pair(0.01, 500.0));
  // A genuine minimum above the floor is kept.
  EXPECT_EQ(automatic_range(summary_of(2.0, 500.0, 10.0)), std::make_pair(2.0, 500.0));
}

TEST(FalseColorRange, UniformBlackAndEmptyPictures) {
  EXPECT_EQ(automatic_range(summary_of(50.0, 50.0, 50.0)), std::make_pair(20.0, 100.0));
  EXPECT_EQ(automatic_range(summary_of(30.0, 30.0, 30.0)), std::make_pair(20.0, 50.0));
  EXPECT_EQ(automatic_range(summary_of(0.0, 0.0, 0.0)), std::make_pair(1.0, 10.0));
  EXPECT_EQ(automatic_range(summary_of(0.0, 0.0, 0.0, 0)), std::make_pair(1.0, 10.0));
}

TEST(FalseColorRange, GivenRangeIsCheckedAndHonoured) {
  FalseColorSettings settings;
  settings.range = std::make_pair(10.0, 1000.0);
  const FalseColorMap given = false_color_map(settings, summary_of(1.0, 10000.0, 100.0));
  EXPECT_EQ(std::make_pair(given.min, given.max), std::make_pair(10.0, 1000.0));
  settings.range.reset();
  const FalseColorMap automatic = false_color_map(settings, summary_of(1.0, 10000.0, 100.0));
  EXPECT_EQ(std::make_pair(automatic.min, automatic.max), std::make_pair(1.0, 10000.0));

  for (auto bad : {std::make_pair(0.0, 10.0), std::make_pair(-1.0, 10.0), std::make_pair(10.0, 1.0),
                   std::make_pair(5.0, 5.0), std::make_pair(not_a_number, 10.0), std::make_pair(1.0, infinity)}) {
    settings.range = bad;
    try {
      false_color_map(settings, summary_of(1.0, 10.0, 3.0));
      ADD_FAILURE() << bad.first << "," << bad.second << " was accepted";
    } catch (const InvalidSetting& error) {
      EXPECT_EQ(error.subject(), "--range");
    }
  }
  settings.range.reset();
  settings.contours = max_contours + 1;
  EXPECT_THROW(false_color_map(settings, summary_of(1.0, 10.0, 3.0)), InvalidSetting);
  settings.contours = -1;
  EXPECT_THROW(false_color_map(settings, summary_of(1.0, 10.0, 3.0)), InvalidSetting);
  // A linear scale may start at 0, a logarithmic one not.
  settings.contours = 0;
  settings.range = std::make_pair(0.0, 1000.0);
  EXPECT_THROW(false_color_map(settings, summary_of(1.0, 10.0, 3.0)), InvalidSetting);
  settings.scale = FalseColorScale::linear;
  EXPECT_EQ(false_color_map(settings, summary_of(1.0, 10.0, 3.0)).min, 0.0);
}

constexpr FalseColorScale log_scale = FalseColorScale::logarithmic;
constexpr FalseColorScale linear_scale = FalseColorScale::linear;

// The map for a given range, as the command line's --range makes it.
FalseColorMap map_of(double min, double max, int steps = default_legend_steps, FalseColorScale scale = log_scale) {
  FalseColorSettings settings;
  settings.range = std::make_pair(min, max);
  settings.steps = steps;
  settings.scale = scale;
  return false_color_map(settings, LuminanceSummary{});
}

TEST(FalseColorLegend, LogValuesAreDecadesOrOneTwoFive) {
  // 1-2-5 over four decades is 12 intervals, more than 8: decades.
  EXPECT_EQ(legend_values(1.0, 10000.0, log_scale, 8), (std::vector<double>{1, 10, 100, 1000, 10000}));
  EXPECT_EQ(legend_values(1.0, 10000.0, log_scale, 12),
            (std::vector<double>{1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000}));
  EXPECT_EQ(legend_values(10.0, 1000.0, log_scale, 8), (std::vector<double>{10, 20, 50, 100, 200, 500, 1000}));
  // The ends of a given range are kept as given, round values between.
  EXPECT_EQ(legend_values(0.05, 20000.0, log_scale, 8),
            (std::vector<double>{0.05, 0.1, 1, 10, 100, 1000, 10000, 20000}));
  EXPECT_EQ(legend_values(1.234, 5678.0, log_scale, 3), (std::vector<double>{1.234, 100, 5678}));
  // Twelve decades in at most 8 intervals: every second decade.
  EXPECT_EQ(legend_values(1.0, 1e12, log_scale, 8), (std::vector<double>{1, 1e2, 1e4, 1e6, 1e8, 1e10, 1e12}));
  // Nothing round between: the ends alone.
  EXPECT_EQ(legend_values(100.0, 120.0, log_scale, 8), (std::vector<double>{100, 120}));
  EXPECT_EQ(legend_values(1.0, 2.0, log_scale, 1), (std::vector<double>{1, 2}));
}

TEST(FalseColorLegend, InnerValuesAreNeverOffTheSeries) {
  // Whatever the range and the steps, every inner value is 1, 2 or 5 times a
  // power of ten (never 4.7 or 22), and there are at most `steps` intervals.
  for (double min : {1e-3, 0.037, 0.5, 3.3, 47.0, 180.0}) {
    for (double ratio : {3.0, 17.0, 240.0, 1e4, 3e7}) {
      for (int steps : {1, 2, 5, 8, 10, 30}) {
        const std::vector<double> values = legend_values(min, min * ratio, log_scale, steps);
        EXPECT_LE(values.size(), static_cast<std::size_t>(steps) + 1);
        EXPECT_EQ(values.front(), min);
        EXPECT_EQ(values.back(), min * ratio);
        for (std::size_t i = 1; i + 1 < values.size(); ++i) {
          const double exponent = std::floor(std::log10(values[i]) + 1e-12);
          const double mantissa = values[i] / std::pow(10.0, exponent);
          EXPECT_TRUE(std::fabs(mantissa - 1) < 1e-9 || std::fabs(mantissa - 2) < 1e-9 ||
                      std::fabs(mantissa - 5) < 1e-9)
              << values[i] << " in " << min << ".." << min * ratio;
          EXPECT_GT(values[i], values[i - 1]);
        }
      }
    }
  }
}

TEST(FalseColorLegend, LinearValuesAreRoundMultiples) {
  // falsecolor -s 1000 -n 10.
  EXPECT_EQ(legend_values(0.0, 1000.0, linear_scale, 10),
            (std::vector<double>{0, 100, 200, 300, 400, 500, 600, 700, 800, 900, 1000}));
  EXPECT_EQ(legend_values(0.0, 1000.0, linear_scale, 8), (std::vector<double>{0, 200, 400, 600, 800, 1000}));
  EXPECT_EQ(legend_values(0.0, 1.0, linear_scale, 5), (std::vector<double>{0, 0.2, 0.4, 0.6, 0.8, 1}));
  // Steps of 20 would give 15, 20, 40, 60, 80, 95: five intervals.
  EXPECT_EQ(legend_values(15.0, 95.0, linear_scale, 4), (std::vector<double>{15, 50, 95}));
  EXPECT_THROW(legend_values(0.0, 10.0, linear_scale, 0), InvalidSetting);
  EXPECT_THROW(legend_values(0.0, 10.0, log_scale, 8), InvalidSetting);
  EXPECT_THROW(legend_values(10.0, 1.0, log_scale, 8), InvalidSetting);
  EXPECT_THROW(legend_values(1.0, 10.0, log_scale, max_legend_steps + 1), InvalidSetting);
}

TEST(FalseColorLegend, AutomaticMapsEndOnRoundValues) {
  FalseColorSettings settings;
  // 1 .. 10^4 on decades.
  FalseColorMap map = false_color_map(settings, summary_of(1.0, 10000.0, 100.0));
  EXPECT_EQ(map.values, (std::vector<double>{1, 10, 100, 1000, 10000}));
  // 0.2 .. 10^4 in 1-2-5 is too many entries; on decades the range widens to 0.1.
  map = false_color_map(settings, summary_of(0.3, 7000.0, 80.0));
  EXPECT_EQ(map.min, 0.1);
  EXPECT_EQ(map.values, (std::vector<double>{0.1, 1, 10, 100, 1000, 10000}));
  // Two decades fit 1-2-5.
  map = false_color_map(settings, summary_of(1.5, 90.0, 10.0));
  EXPECT_EQ(map.values, (std::vector<double>{1, 2, 5, 10, 20, 50, 100}));
  // Linear: from 0 up to the maximum rounded up to the step.
  settings.scale = linear_scale;
  map = false_color_map(settings, summary_of(1.0, 730.0, 100.0));
  EXPECT_EQ(map.values, (std::vector<double>{0, 100, 200, 300, 400, 500, 600, 700, 800}));
  map = false_color_map(settings, summary_of(0.0, 0.0, 0.0, 0));
  EXPECT_EQ(std::make_pair(map.min, map.max), std::make_pair(0.0, 1.0));
}

TEST(FalseColorLegend, ContourLevelsAreTheInnerLegendValues) {
  FalseColorSettings settings;
  EXPECT_EQ(legend_intervals(settings), default_legend_steps);
  settings.contours = 3;
  EXPECT_EQ(legend_intervals(settings), 4);
  settings.steps = 12;
  EXPECT_EQ(legend_intervals(settings), 12);
  settings.steps.reset();
  const FalseColorMap map = false_color_map(settings, summary_of(1.0, 10000.0, 100.0));
  EXPECT_EQ(contour_levels(map, 3), (std::vector<double>{10, 100, 1000}));
  EXPECT_EQ(contour_levels(map, 0), std::vector<double>{});
  EXPECT_THROW(contour_levels(map, max_contours + 1), InvalidSetting);
}

TEST(FalseColorLegend, LabelsArePlainNumbersWithCompactExponentsAtTheExtremes) {
  EXPECT_EQ(legend_label(0.05), "0.05");
  EXPECT_EQ(legend_label(0.32), "0.32");
  EXPECT_EQ(legend_label(3.7), "3.7");
  EXPECT_EQ(legend_label(190), "190");
  EXPECT_EQ(legend_label(10000), "10000");
  EXPECT_EQ(legend_label(123456), "123456");
  EXPECT_EQ(legend_label(1.234), "1.234");
  EXPECT_EQ(legend_label(0.0001), "0.0001");
  EXPECT_EQ(legend_label(1e6), "1e6");
  EXPECT_EQ(legend_label(2.5e7), "2.5e7");
  EXPECT_EQ(legend_label(2.5e-5), "2.5e-5");
  EXPECT_EQ(legend_label(0.0), "0");
  EXPECT_EQ(legend_label(-3.7), "-3.7");
}

TEST(FalseColorPalette, EndsMiddleAndOutOfRange) {
  EXPECT_EQ(false_color(1.0, 1.0, 10000.0), viridis_0);
  EXPECT_EQ(false_color(10000.0, 1.0, 10000.0), viridis_255);
  EXPECT_EQ(false_color(10.0, 1.0, 10000.0), viridis_64);     // t = 1/4: entry 63.75 -> 64
  EXPECT_EQ(false_color(1000.0, 1.0, 10000.0), viridis_191);  // t = 3/4: entry 191.25 -> 191
  EXPECT_EQ(false_color(0.5, 1.0, 10000.0), viridis_0);
  EXPECT_EQ(false_color(0.0, 1.0, 10000.0), viridis_0);
  EXPECT_EQ(false_color(1e9, 1.0, 10000.0), viridis_255);
  EXPECT_EQ(false_color(infinity, 1.0, 10000.0), viridis_255);
  EXPECT_EQ(false_color(not_a_number, 1.0, 10000.0), black);
  EXPECT_EQ(false_color(-1.0, 1.0, 10000.0), black);
  EXPECT_EQ(false_color(-infinity, 1.0, 10000.0), black);
  // The scale is logarithmic and relative to the range.
  EXPECT_EQ(false_color(100.0, 10.0, 1000.0), false_color(1000.0, 1.0, 1e6));
}

TEST(FalseColorPalette, ContoursContrastWithThePalette) {
  EXPECT_EQ(contrasting_colour(viridis_0), white);
  EXPECT_EQ(contrasting_colour(viridis_64), white);
  EXPECT_EQ(contrasting_colour(viridis_191), black);
  EXPECT_EQ(contrasting_colour(viridis_255), black);
  EXPECT_EQ(contrasting_colour(black), white);
  EXPECT_EQ(contrasting_colour(white), black);
}

TEST(FalseColorPalette, LightnessRisesAlongTheScale) {
  TransferFunction srgb;
  auto luminance = [&](Rgb c) {
    return 0.2126 * srgb.decode(c[0] / 255.0) + 0.7152 * srgb.decode(c[1] / 255.0) +
           0.0722 * srgb.decode(c[2] / 255.0);
  };
  double previous = -1.0;
  for (int i = 0; i <= 64; ++i) {
    const double y = luminance(false_color(std::pow(10.0, i / 16.0), 1.0, 10000.0));
    EXPECT_GT(y, previous) << i;
    previous = y;
  }
}

TEST(FalseColorLegend, LayoutOfAWideBandLabelsEverySwatch) {
  const FalseColorMap map = map_of(1.0, 10000.0, 12);
  const std::vector<double>& values = map.values;
  ASSERT_EQ(values.size(), 13u);
  const LegendLayout layout = legend_layout(LegendRequest{800, 0, luminance_unit, false}, map);
  EXPECT_EQ(layout.height, 48);
  EXPECT_EQ(legend_height(800), 48);
  EXPECT_EQ(legend_height(1600), 96);
  EXPECT_EQ(legend_height(100000), 192);
  EXPECT_TRUE(layout.unit_shown);
  EXPECT_GT(layout.font_size, 10.0);
  ASSERT_EQ(layout.swatches.size(), values.size());
  ASSERT_EQ(layout.texts.size(), values.size() + 1);
  EXPECT_EQ(layout.texts.back().text, "cd/m\xc2\xb2");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const LegendSwatch& swatch = layout.swatches[i];
    EXPECT_TRUE(swatch.labelled);
    EXPECT_EQ(swatch.value, values[i]);
    EXPECT_EQ(swatch.colour, false_color(values[i], 1.0, 10000.0));
    EXPECT_LT(swatch.x0, swatch.x1);
    if (i > 0) {
      EXPECT_EQ(swatch.x0, layout.swatches[i - 1].x1);
    }
    EXPECT_EQ(layout.texts[i].text, legend_label(values[i]));
  }
  EXPECT_EQ(layout.swatches.back().x1, 800 - 6);
  // The unit sits left of the swatches.
  EXPECT_LE(layout.texts.back().right, layout.swatches.front().x0);
}

// Geometry that holds whatever font fontconfig supplies.
void expect_sane(const LegendLayout& layout) {
  std::int64_t previous = 0;
  for (const LegendSwatch& swatch : layout.swatches) {
    EXPECT_GE(swatch.x0, previous);
    EXPECT_LE(swatch.x0, swatch.x1);
    EXPECT_LE(swatch.x1, layout.width);
    previous = swatch.x1;
  }
  for (std::size_t i = 0; i < layout.texts.size(); ++i) {
    const LegendText& a = layout.texts[i];
    EXPECT_GE(a.left, 0);
    EXPECT_LE(a.right, layout.width);
    EXPECT_GE(a.top, 0);
    EXPECT_LE(a.bottom, layout.height);
    for (std::size_t j = i + 1; j < layout.texts.size(); ++j) {
      const LegendText& b = layout.texts[j];
      // Ink boxes (the pixel boxes less their one-pixel border) do not meet.
      EXPECT_TRUE(a.right - 1 <= b.left + 1 || b.right - 1 <= a.left + 1 || a.bottom - 1 <= b.top + 1 ||
                  b.bottom - 1 <= a.top + 1)
          << a.text << " overlaps " << b.text;
    }
  }
}

TEST(FalseColorLegend, NarrowBandsDropTextButNeverFail) {
  const FalseColorMap map = map_of(0.05, 20000.0, 20);
  const std::vector<double>& values = map.values;
  for (std::int64_t width : {800, 400, 240, 160, 100, 65, 30, 14, 8, 3, 2, 1}) {
    SCOPED_TRACE(width);
    const LegendLayout layout = legend_layout(LegendRequest{width, 0, luminance_unit, false}, map);
    EXPECT_EQ(layout.width, width);
    EXPECT_EQ(layout.height, 48);
    ASSERT_EQ(layout.swatches.size(), values.size());
    expect_sane(layout);
    if (width >= 240) {
      EXPECT_TRUE(layout.unit_shown);
    }
    // Fewer labels still span the scale: both ends, while two fit.
    const auto labelled = std::count_if(layout.swatches.begin(), layout.swatches.end(),
                                        [](const LegendSwatch& swatch) { return swatch.labelled; });
    EXPECT_EQ(layout.texts.size(), static_cast<std::size_t>(labelled) + (layout.unit_shown ? 1 : 0));
    if (labelled >= 2) {
      EXPECT_TRUE(layout.swatches.front().labelled);
      EXPECT_TRUE(layout.swatches.back().labelled);
    }
    LegendBand band(layout);
    std::vector<std::uint8_t> row(static_cast<std::size_t>(width) * 3);
    for (std::int64_t y = 0; y < layout.height; ++y) band.row(y, row);
  }
  EXPECT_TRUE(legend_layout(LegendRequest{1, 0, luminance_unit, false}, map).texts.empty());
}

TEST(FalseColorLegend, BandsWiderThanCairoSurfacesRender) {
  const LegendLayout layout = legend_layout(LegendRequest{40000, 0, luminance_unit, false}, map_of(1.0, 10000.0));
  expect_sane(layout);
  EXPECT_EQ(layout.height, 192);
  LegendBand band(layout);
  std::vector<std::uint8_t> row(40000 * 3);
  band.row((layout.swatch_top + layout.swatch_bottom) / 2, row);
  for (const LegendSwatch& swatch : layout.swatches) {
    const auto x = static_cast<std::size_t>((swatch.x0 + swatch.x1) / 2);
    EXPECT_EQ((Rgb{row[3 * x], row[3 * x + 1], row[3 * x + 2]}), swatch.colour);
  }
}

class FalseColorWriterTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  // Feeds the picture's rows to a writer directly, as render() would.
  test::DecodedPng write(std::int64_t width, std::int64_t height, const std::function<double(std::int64_t, std::int64_t)>& luminance,
                         std::pair<double, double> range, int contours, LegendLayout* layout = nullptr,
                         FalseColorStyle style = {}) {
    OutputFile output(path("out.png"));
    style.contours = contours;
    style.software = "wardtone test";
    FalseColorSettings settings;
    settings.range = range;
    settings.contours = contours;
    FalseColorWriter writer(output, width, height, false_color_map(settings, LuminanceSummary{}), style);
    std::vector<double> row(static_cast<std::size_t>(width));
    for (std::int64_t y = 0; y < height; ++y) {
      for (std::int64_t x = 0; x < width; ++x) row[static_cast<std::size_t>(x)] = luminance(x, y);
      writer.observe(RenderedRow{y, {}, row, {}, {}});
    }
    writer.finish();
    output.commit();
    if (layout) *layout = writer.legend();
    auto png = test::decode_png(path("out.png"));
    EXPECT_EQ(static_cast<std::int64_t>(png.height), writer.total_height());
    return png;
  }

  wardtone::testing::TemporaryDirectory directory_;
};

Rgb pixel(const test::DecodedPng& png, std::int64_t x, std::int64_t y) {
  const auto px = static_cast<std::uint32_t>(x), py = static_cast<std::uint32_t>(y);
  return {static_cast<std::uint8_t>(png.sample(px, py, 0)), static_cast<std::uint8_t>(png.sample(px, py, 1)),
          static_cast<std::uint8_t>(png.sample(px, py, 2))};
}

// The legend below a picture of `height` rows: swatch colours where the
// layout puts them, text pixels in the label rows, more than one colour.
void expect_legend(const test::DecodedPng& png, std::int64_t height, const LegendLayout& layout,
                   std::pair<double, double> range, int contours) {
  FalseColorSettings settings;
  settings.range = range;
  settings.contours = contours;
  const std::vector<double> values = false_color_map(settings, LuminanceSummary{}).values;
  ASSERT_EQ(layout.swatches.size(), values.size());
  const std::int64_t middle = height + (layout.swatch_top + layout.swatch_bottom) / 2;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const LegendSwatch& swatch = layout.swatches[i];
    EXPECT_EQ(swatch.value, values[i]);
    if (swatch.x0 == swatch.x1) continue;
    EXPECT_EQ(pixel(png, (swatch.x0 + swatch.x1) / 2, middle), false_color(values[i], range.first, range.second))
        << "swatch " << i << " for " << values[i];
    EXPECT_EQ(pixel(png, swatch.x0, height + layout.swatch_top), false_color(values[i], range.first, range.second));
    EXPECT_EQ(pixel(png, swatch.x1 - 1, height + layout.swatch_bottom - 1),
              false_color(values[i], range.first, range.second));
  }
  EXPECT_EQ(pixel(png, 0, height), legend_background);  // above the swatches, at the margin
  std::set<Rgb> colours, drawn{legend_background};
  for (const LegendSwatch& swatch : layout.swatches)
    if (swatch.x0 < swatch.x1) drawn.insert(swatch.colour);
  for (std::int64_t y = height; y < height + layout.height; ++y)
    for (std::int64_t x = 0; x < layout.width; ++x) colours.insert(pixel(png, x, y));
  EXPECT_GT(drawn.size(), 2u);
  for (const Rgb& colour : drawn) EXPECT_EQ(colours.count(colour), 1u);
  // Antialiased text adds colours of its own.
  if (!layout.texts.empty()) {
    EXPECT_GT(colours.size(), drawn.size());
  }
  // Text: the label rows hold pixels other than the background, and only
  // inside the boxes the layout gave the texts.
  std::int64_t text_pixels = 0;
  for (std::int64_t y = layout.text_top; y < layout.text_bottom; ++y)
    for (std::int64_t x = 0; x < layout.width; ++x) {
      if (pixel(png, x, height + y) == legend_background) continue;
      bool inside = false;
      for (const LegendText& text : layout.texts)
        inside = inside || (x >= text.left && x < text.right && y >= text.top && y < text.bottom);
      EXPECT_TRUE(inside) << x << "," << y;
      ++text_pixels;
    }
  if (!layout.texts.empty()) {
    EXPECT_GT(text_pixels, 20);
  }
}

TEST_F(FalseColorWriterTest, RenderedLogRampThroughTheRenderingPass) {
  // L(x) = 10^(4 (x + 0.5) / 200): 1.05 to 9550 cd/m², stored as Radiance values.
  constexpr std::int64_t width = 200, height = 8;
  auto ramp = [](std::int64_t x) { return std::pow(10.0, 4.0 * (static_cast<double>(x) + 0.5) / width); };
  std::vector<float> pixels;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(ramp(x) / 179.0));
  MemoryImageReader reader(testing::radiance_like_info(width, height), pixels);
  const Mapping analysis = analyse(reader, ToneMapSettings{});
  FalseColorSettings settings;
  settings.contours = 3;
  const FalseColorMap map = false_color_map(settings, analysis.luminance);
  const auto range = std::make_pair(map.min, map.max);
  ASSERT_EQ(range, std::make_pair(1.0, 10000.0));

  OutputFile output(path("ramp.png"));
  FalseColorStyle style;
  style.contours = settings.contours;
  style.software = "wardtone test";
  FalseColorWriter false_colour(output, width, height, map, style);
  EXPECT_EQ(false_colour.levels(), (std::vector<double>{10, 100, 1000}));
  MemoryImageWriter display(SampleType::uint8, width, height);
  RowObserver* observers[] = {&false_colour};
  render(reader, analysis, display, observers);
  output.commit();

  const auto png = test::decode_png(path("ramp.png"));
  EXPECT_EQ(png.width, static_cast<std::uint32_t>(width));
  EXPECT_EQ(png.height, static_cast<std::uint32_t>(height + legend_height(width)));
  EXPECT_EQ(png.bit_depth, 8);
  EXPECT_EQ(png.color_type, 2);
  EXPECT_TRUE(png.srgb_intent.has_value());
  EXPECT_EQ(png.text_value("Software"), "wardtone test");
  ASSERT_TRUE(png.text_value("Description").has_value());
  EXPECT_NE(png.text_value("Description")->find("from 1 to 10000 cd/m\xc2\xb2 on a logarithmic scale"),
            std::string::npos);

  for (std::int64_t y = 0; y < height; ++y) {
    for (std::int64_t x = 0; x < width; ++x) {
      const Rgb colour = false_color(ramp(x), 1.0, 10000.0);
      // The levels 10, 100, 1000 fall between columns 49|50, 99|100, 149|150;
      // the line is on the brighter side, in every row.
      const bool on_contour = x == 50 || x == 100 || x == 150;
      EXPECT_EQ(pixel(png, x, y), on_contour ? contrasting_colour(colour) : colour) << x << "," << y;
    }
  }
  EXPECT_EQ(pixel(png, 50, 3), white);   // dark blue there
  EXPECT_EQ(pixel(png, 150, 3), black);  // light green there
  expect_legend(png, height, false_colour.legend(), range, settings.contours);
}

TEST_F(FalseColorWriterTest, KnownLuminancesGetThePaletteColours) {
  // Columns at 1, 10, 1000 and 10000 cd/m², then out of range and invalid.
  const std::vector<double> columns{1.0, 10.0, 1000.0, 10000.0, 0.0, 0.01, 1e7, infinity, not_a_number, -5.0};
  const std::vector<Rgb> expected{viridis_0, viridis_64, viridis_191, viridis_255, no_data_colour,
                                  viridis_0, viridis_255, viridis_255, black, black};
  LegendLayout layout;
  const auto png = write(static_cast<std::int64_t>(columns.size()), 3,
                         [&](std::int64_t x, std::int64_t) { return columns[static_cast<std::size_t>(x)]; },
                         {1.0, 10000.0}, 0, &layout);
  ASSERT_EQ(png.width, columns.size());
  ASSERT_EQ(png.height, 3u + 48u);
  for (std::int64_t y = 0; y < 3; ++y)
    for (std::size_t x = 0; x < columns.size(); ++x)
      EXPECT_EQ(pixel(png, static_cast<std::int64_t>(x), y), expected[x]) << columns[x];
  expect_legend(png, 3, layout, {1.0, 10000.0}, 0);
}

TEST_F(FalseColorWriterTest, GivenRangeClampsToTheEndColours) {
  // A ramp over 1 .. 10^4 with the range 10 .. 1000: the outer quarters clamp.
  constexpr std::int64_t width = 100;
  auto ramp = [](std::int64_t x, std::int64_t) { return std::pow(10.0, 4.0 * (static_cast<double>(x) + 0.5) / width); };
  LegendLayout layout;
  const auto png = write(width, 2, ramp, {10.0, 1000.0}, 0, &layout);
  for (std::int64_t x = 0; x < width; ++x) {
    const double l = ramp(x, 0);
    const Rgb colour = pixel(png, x, 1);
    if (l <= 10.0) {
      EXPECT_EQ(colour, viridis_0) << x;
    }
    if (l >= 1000.0) {
      EXPECT_EQ(colour, viridis_255) << x;
    }
    if (l > 10.0 && l < 1000.0) {
      EXPECT_NE(colour, viridis_0) << x;
      EXPECT_NE(colour, viridis_255) << x;
      EXPECT_EQ(colour, false_color(l, 10.0, 1000.0)) << x;
    }
  }
  EXPECT_EQ(pixel(png, 50, 0), false_color(100.0 * std::pow(10.0, 0.02), 10.0, 1000.0));
  expect_legend(png, 2, layout, {10.0, 1000.0}, 0);
  EXPECT_EQ(layout.swatches.front().value, 10.0);
  EXPECT_EQ(layout.swatches.back().value, 1000.0);
}

// The contour rule of METHOD.md §6, written out here on its own: log10 L of
// the pixels with data (L > 0, finite) under the 5x5 binomial kernel, the
// weights renormalised; a pixel's band is the number of levels at or below
// its filtered value; it is on a contour when a 4-neighbour with data has a
// lower band.
std::vector<std::vector<bool>> expected_contours(std::int64_t width, std::int64_t height,
                                                 const std::function<double(std::int64_t, std::int64_t)>& picture,
                                                 const std::vector<double>& levels) {
  const double kernel[5] = {1, 4, 6, 4, 1};
  auto has_data = [&](std::int64_t x, std::int64_t y) {
    const double l = picture(x, y);
    return l > 0.0 && std::isfinite(l);
  };
  std::vector<std::vector<int>> band(static_cast<std::size_t>(height), std::vector<int>(static_cast<std::size_t>(width), -1));
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x) {
      if (!has_data(x, y)) continue;
      double sum = 0.0, weight = 0.0;
      for (std::int64_t j = -2; j <= 2; ++j)
        for (std::int64_t i = -2; i <= 2; ++i) {
          const std::int64_t u = x + i, v = y + j;
          if (u < 0 || v < 0 || u >= width || v >= height || !has_data(u, v)) continue;
          const double w = kernel[i + 2] * kernel[j + 2];
          sum += w * std::log10(picture(u, v));
          weight += w;
        }
      int count = 0;
      for (double level : levels) count += std::log10(level) <= sum / weight ? 1 : 0;
      band[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = count;
    }
  std::vector<std::vector<bool>> on(static_cast<std::size_t>(height), std::vector<bool>(static_cast<std::size_t>(width)));
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x) {
      const int own = band[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
      bool lower = false;
      for (auto [dx, dy] : {std::pair{-1, 0}, std::pair{1, 0}, std::pair{0, -1}, std::pair{0, 1}}) {
        const std::int64_t u = x + dx, v = y + dy;
        if (u < 0 || v < 0 || u >= width || v >= height) continue;
        const int other = band[static_cast<std::size_t>(v)][static_cast<std::size_t>(u)];
        lower = lower || (other >= 0 && other < own);
      }
      on[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = own >= 0 && lower;
    }
  return on;
}

TEST_F(FalseColorWriterTest, ContoursFollowTheSmoothedLuminance) {
  // Three levels 10, 100, 1000 over 1 .. 10^4. Rows 0-5 at 5 cd/m², rows
  // 6-13 at 50 except a block at 2000 (x 8..13, y 10..13), a NaN pixel at
  // (2,1) and a no-data (zero) pixel at (16, 8).
  constexpr std::int64_t width = 20, height = 14;
  auto picture = [](std::int64_t x, std::int64_t y) {
    if (x == 2 && y == 1) return not_a_number;
    if (x == 16 && y == 8) return 0.0;
    if (y < 6) return 5.0;
    if (y >= 10 && x >= 8 && x <= 13) return 2000.0;
    return 50.0;
  };
  const auto png = write(width, height, picture, {1.0, 10000.0}, 3);
  const auto on = expected_contours(width, height, picture, {10.0, 100.0, 1000.0});
  std::int64_t lines = 0;
  for (std::int64_t y = 0; y < height; ++y) {
    for (std::int64_t x = 0; x < width; ++x) {
      const double l = picture(x, y);
      const Rgb colour = false_color(l, 1.0, 10000.0);
      const bool line = on[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
      lines += line ? 1 : 0;
      if (std::isnan(l))
        EXPECT_EQ(pixel(png, x, y), black);
      else if (l == 0.0)
        EXPECT_EQ(pixel(png, x, y), no_data_colour);
      else
        EXPECT_EQ(pixel(png, x, y), line ? contrasting_colour(colour) : colour) << x << "," << y;
    }
  }
  // The step from 5 to 50 (log 0.70 to 1.70) crosses the level 10 (log 1)
  // where the filter has taken a little over 30% of the brighter side: at
  // the last dark row, (1 + 4 + 6) / 16 dark and 5 / 16 bright gives 1.01.
  for (std::int64_t x = 0; x < width; ++x) {
    EXPECT_TRUE(on[5][static_cast<std::size_t>(x)]) << x;
    EXPECT_FALSE(on[6][static_cast<std::size_t>(x)]) << x;
  }
  EXPECT_GT(lines, width + 10);  // the block's outline too
}

TEST_F(FalseColorWriterTest, PhotographNoiseDrawsNoSpeckles) {
  // A noisy wall at 80 cd/m² (±35%, uniform) next to a lit patch at 700: a
  // single pixel's noise often crosses the level 100, the filtered value
  // never does, so the only line is the patch's edge.
  constexpr std::int64_t width = 64, height = 48;
  std::vector<double> noise(static_cast<std::size_t>(width * height));
  std::uint32_t state = 12345;
  for (double& n : noise) {
    state = state * 1664525u + 1013904223u;  // Numerical Recipes' LCG: a fixed, portable sequence
    n = (static_cast<double>(state >> 8) / 16777216.0 - 0.5) * 0.7;
  }
  auto picture = [&](std::int64_t x, std::int64_t y) {
    const double base = x >= 48 ? 700.0 : 80.0;
    return base * (1.0 + noise[static_cast<std::size_t>(y * width + x)]);
  };
  std::int64_t above_level = 0;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < 48; ++x) above_level += picture(x, y) >= 100.0 ? 1 : 0;
  ASSERT_GT(above_level, 100);  // unfiltered, these would each be a speckle

  const auto png = write(width, height, picture, {1.0, 10000.0}, 3);
  const auto on = expected_contours(width, height, picture, {10.0, 100.0, 1000.0});
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x) {
      const bool line = on[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
      const Rgb colour = false_color(picture(x, y), 1.0, 10000.0);
      EXPECT_EQ(pixel(png, x, y), line ? contrasting_colour(colour) : colour) << x << "," << y;
      // Lines only along the edge between column 47 and 48.
      if (x < 45 || x > 49) {
        EXPECT_FALSE(line) << x << "," << y;
      }
    }
}

TEST_F(FalseColorWriterTest, NoDataIsNeutralAndNamedInTheLegend) {
  // Zeros and the pixels a mask puts outside (here: a disc's outside, as a
  // fisheye's image circle would be) are grey; the legend ends with a
  // no-data swatch apart from the scale.
  constexpr std::int64_t width = 400, height = 40;
  auto outside = [](std::int64_t x, std::int64_t y) {
    const double dx = static_cast<double>(x) - 200.0, dy = static_cast<double>(y) - 20.0;
    return dx * dx + dy * dy > 18.0 * 18.0;
  };
  auto picture = [](std::int64_t x, std::int64_t) { return x == 200 ? 0.0 : 100.0; };
  FalseColorStyle style;
  style.outside = outside;
  style.no_data_in_legend = true;
  LegendLayout layout;
  const auto png = write(width, height, picture, {1.0, 10000.0}, 0, &layout, style);
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x) {
      const bool no_data = outside(x, y) || x == 200;
      EXPECT_EQ(pixel(png, x, y), no_data ? no_data_colour : false_color(100.0, 1.0, 10000.0)) << x << "," << y;
    }
  ASSERT_EQ(layout.swatches.size(), 6u);  // 1, 10, 100, 1000, 10000 and no data
  const LegendSwatch& last = layout.swatches.back();
  EXPECT_TRUE(last.no_data);
  EXPECT_EQ(last.colour, no_data_colour);
  EXPECT_GT(last.x0, layout.swatches[4].x1);  // a gap: it is not part of the scale
  EXPECT_EQ(pixel(png, (last.x0 + last.x1) / 2, height + (layout.swatch_top + layout.swatch_bottom) / 2),
            no_data_colour);
  EXPECT_TRUE(last.labelled);
  bool named = false;
  for (const LegendText& text : layout.texts) named = named || text.text == no_data_label;
  EXPECT_TRUE(named);
  // Without the request the legend has the scale alone.
  LegendLayout plain;
  (void)write(width, height, picture, {1.0, 10000.0}, 0, &plain);
  EXPECT_EQ(plain.swatches.size(), 5u);
  EXPECT_EQ(pixel(test::decode_png(path("out.png")), 200, 5), no_data_colour);  // zeros are grey all the same
}

TEST_F(FalseColorWriterTest, UnitTextAndLegendPlacement) {
  auto picture = [](std::int64_t x, std::int64_t) { return std::pow(10.0, static_cast<double>(x) / 100.0); };
  FalseColorStyle relative;
  relative.unit = relative_unit;
  LegendLayout layout;
  (void)write(500, 4, picture, {1.0, 10000.0}, 0, &layout, relative);
  ASSERT_TRUE(layout.unit_shown);
  EXPECT_EQ(layout.texts.back().text, "relative");
  (void)write(500, 4, picture, {1.0, 10000.0}, 0, &layout);
  EXPECT_EQ(layout.texts.back().text, "cd/m\xc2\xb2");

  FalseColorStyle none;
  none.legend = LegendPlacement::none;
  auto png = write(500, 4, picture, {1.0, 10000.0}, 0, &layout, none);
  EXPECT_EQ(png.height, 4u);
  EXPECT_TRUE(layout.swatches.empty());

  FalseColorStyle tall;
  tall.legend_size = 96;
  png = write(500, 4, picture, {1.0, 10000.0}, 0, &layout, tall);
  EXPECT_EQ(png.height, 100u);
  EXPECT_EQ(layout.height, 96);
  EXPECT_EQ(layout.swatch_top, 10);  // the 48-row design at twice the scale
  EXPECT_EQ(layout.swatch_bottom, 50);
}

TEST_F(FalseColorWriterTest, RightHandLegendStacksTheValuesHighestFirst) {
  // 300 x 200 at 100 cd/m², a zero column at x = 0: the legend is a column
  // of legend_width(300) = 100 pixels beside the picture.
  constexpr std::int64_t width = 300, height = 200;
  auto picture = [](std::int64_t x, std::int64_t) { return x == 0 ? 0.0 : 100.0; };
  FalseColorStyle style;
  style.legend = LegendPlacement::right;
  style.no_data_in_legend = true;
  LegendLayout layout;
  const auto png = write(width, height, picture, {1.0, 10000.0}, 0, &layout, style);
  ASSERT_EQ(png.width, static_cast<std::uint32_t>(width + 100));
  ASSERT_EQ(png.height, static_cast<std::uint32_t>(height));
  EXPECT_EQ(layout.width, 100);
  EXPECT_EQ(layout.height, height);
  EXPECT_EQ(pixel(png, 0, 10), no_data_colour);
  EXPECT_EQ(pixel(png, 150, 10), false_color(100.0, 1.0, 10000.0));
  ASSERT_EQ(layout.swatches.size(), 6u);  // 1 .. 10000 and no data
  // Increasing values from the bottom up; no data lowest, apart.
  for (std::size_t i = 0; i + 1 < 5; ++i) EXPECT_GE(layout.swatches[i].y0, layout.swatches[i + 1].y1);
  EXPECT_GT(layout.swatches[5].y0, layout.swatches[0].y1);
  for (const LegendSwatch& swatch : layout.swatches) {
    ASSERT_LT(swatch.y0, swatch.y1);
    EXPECT_EQ(pixel(png, width + (swatch.x0 + swatch.x1) / 2, (swatch.y0 + swatch.y1) / 2), swatch.colour);
  }
  EXPECT_EQ(layout.swatches.back().colour, no_data_colour);
  // Every label and the unit fit beside their swatches, inside the column.
  EXPECT_TRUE(layout.unit_shown);
  ASSERT_EQ(layout.texts.size(), 7u);
  EXPECT_EQ(layout.texts.back().text, "cd/m\xc2\xb2");
  for (const LegendText& text : layout.texts) {
    EXPECT_GE(text.left, 0);
    EXPECT_LE(text.right, layout.width);
  }
  // A given width is kept; a short picture still gets its swatches.
  style.legend_size = 60;
  (void)write(width, 12, picture, {1.0, 10000.0}, 0, &layout, style);
  EXPECT_EQ(layout.width, 60);
  EXPECT_EQ(layout.height, 12);
}

TEST_F(FalseColorWriterTest, NoContoursWithoutTheOption) {
  auto picture = [](std::int64_t, std::int64_t y) { return y < 2 ? 5.0 : 500.0; };
  const auto png = write(4, 4, picture, {1.0, 10000.0}, 0);
  for (std::int64_t y = 0; y < 4; ++y)
    for (std::int64_t x = 0; x < 4; ++x) EXPECT_EQ(pixel(png, x, y), false_color(picture(x, y), 1.0, 10000.0));
}

TEST_F(FalseColorWriterTest, OnePixelPicture) {
  LegendLayout layout;
  const auto png = write(1, 1, [](std::int64_t, std::int64_t) { return 100.0; }, {1.0, 10000.0}, 5, &layout);
  EXPECT_EQ(png.width, 1u);
  EXPECT_EQ(png.height, 49u);
  EXPECT_EQ(pixel(png, 0, 0), false_color(100.0, 1.0, 10000.0));
  EXPECT_TRUE(layout.texts.empty());
}

TEST_F(FalseColorWriterTest, WideLegendLabelsEverythingAndDrawsText) {
  constexpr std::int64_t width = 640;
  auto ramp = [](std::int64_t x, std::int64_t) { return std::pow(10.0, 5.0 * static_cast<double>(x) / (width - 1)) * 0.05; };
  LegendLayout layout;
  const auto png = write(width, 4, ramp, {0.05, 20000.0}, 0, &layout);
  EXPECT_TRUE(layout.unit_shown);
  for (const LegendSwatch& swatch : layout.swatches) EXPECT_TRUE(swatch.labelled);
  expect_legend(png, 4, layout, {0.05, 20000.0}, 0);
}

TEST_F(FalseColorWriterTest, WritesTheSameBytesIntoMemory) {
  // Any ByteSink takes the picture: memory gets what the file gets.
  auto picture = [](std::int64_t x, std::int64_t y) { return std::pow(10.0, static_cast<double>(x + 3 * y) / 3.0); };
  (void)write(12, 3, picture, {1.0, 10000.0}, 2);
  MemorySink memory;
  {
    FalseColorSettings settings;
    settings.range = std::make_pair(1.0, 10000.0);
    settings.contours = 2;
    FalseColorStyle style;
    style.contours = 2;
    style.software = "wardtone test";
    FalseColorWriter writer(memory, 12, 3, false_color_map(settings, LuminanceSummary{}), style);
    std::vector<double> row(12);
    for (std::int64_t y = 0; y < 3; ++y) {
      for (std::int64_t x = 0; x < 12; ++x) row[static_cast<std::size_t>(x)] = picture(x, y);
      writer.observe(RenderedRow{y, {}, row, {}, {}});
    }
    writer.finish();
  }
  EXPECT_EQ(memory.bytes(), testing::read_file(path("out.png")));
}

TEST_F(FalseColorWriterTest, MisuseIsRefused) {
  OutputFile output(path("misuse.png"));
  const FalseColorMap map = map_of(1.0, 10.0);
  FalseColorMap reversed = map;
  std::swap(reversed.min, reversed.max);
  FalseColorStyle too_many;
  too_many.contours = max_contours + 1;
  EXPECT_THROW(FalseColorWriter(output, 0, 4, map), std::invalid_argument);
  EXPECT_THROW(FalseColorWriter(output, 4, 4, reversed), InvalidSetting);
  EXPECT_THROW(FalseColorWriter(output, 4, 4, map, too_many), InvalidSetting);
  FalseColorWriter writer(output, 4, 2, map);
  std::vector<double> row(4, 5.0), short_row(3, 5.0);
  EXPECT_THROW(writer.observe(RenderedRow{1, {}, row, {}, {}}), std::logic_error);  // row 0 first
  EXPECT_THROW(writer.observe(RenderedRow{0, {}, short_row, {}, {}}), std::logic_error);
  writer.observe(RenderedRow{0, {}, row, {}, {}});
  EXPECT_THROW(writer.finish(), std::logic_error);  // a row missing
  writer.observe(RenderedRow{1, {}, row, {}, {}});
  EXPECT_THROW(writer.observe(RenderedRow{2, {}, row, {}, {}}), std::logic_error);  // past the picture
  writer.finish();
  EXPECT_THROW(writer.finish(), std::logic_error);
}

}  // namespace
}  // namespace wardtone
