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
  EXPECT_EQ(false_color_range(settings, summary_of(1.0, 10000.0, 100.0)), std::make_pair(10.0, 1000.0));
  settings.range.reset();
  EXPECT_EQ(false_color_range(settings, summary_of(1.0, 10000.0, 100.0)), std::make_pair(1.0, 10000.0));

  for (auto bad : {std::make_pair(0.0, 10.0), std::make_pair(-1.0, 10.0), std::make_pair(10.0, 1.0),
                   std::make_pair(5.0, 5.0), std::make_pair(not_a_number, 10.0), std::make_pair(1.0, infinity)}) {
    settings.range = bad;
    try {
      false_color_range(settings, summary_of(1.0, 10.0, 3.0));
      ADD_FAILURE() << bad.first << "," << bad.second << " was accepted";
    } catch (const InvalidSetting& error) {
      EXPECT_EQ(error.subject(), "--range");
    }
  }
  settings.range.reset();
  settings.contours = max_contours + 1;
  EXPECT_THROW(false_color_range(settings, summary_of(1.0, 10.0, 3.0)), InvalidSetting);
  settings.contours = -1;
  EXPECT_THROW(false_color_range(settings, summary_of(1.0, 10.0, 3.0)), InvalidSetting);
}

TEST(FalseColorLegend, ValuesAreLogSpacedAndRoundedToTwoDigits) {
  EXPECT_EQ(legend_values(1.0, 10000.0, 5), (std::vector<double>{1, 10, 100, 1000, 10000}));
  EXPECT_EQ(legend_values(1.0, 10000.0, 8), (std::vector<double>{1, 3.7, 14, 52, 190, 720, 2700, 10000}));
  EXPECT_EQ(legend_values(0.05, 20000.0, 8), (std::vector<double>{0.05, 0.32, 2, 13, 79, 500, 3200, 20000}));
  EXPECT_EQ(legend_values(10.0, 1000.0, 8), (std::vector<double>{10, 19, 37, 72, 140, 270, 520, 1000}));
  EXPECT_EQ(legend_values(1.0, 2.0, 2), (std::vector<double>{1, 2}));
}

TEST(FalseColorLegend, NarrowRangesGetTheDigitsThatKeepLabelsApart) {
  // Two digits would give 100, 100, 110, 110, ..
  EXPECT_EQ(legend_values(100.0, 120.0, 8), (std::vector<double>{100, 103, 105, 108, 111, 114, 117, 120}));
}

TEST(FalseColorLegend, EndsAreTheRangeExactly) {
  EXPECT_EQ(legend_values(1.234, 5678.0, 3), (std::vector<double>{1.234, 84, 5678}));
  EXPECT_THROW(legend_values(1.0, 10.0, 1), std::invalid_argument);
  EXPECT_THROW(legend_values(10.0, 1.0, 8), InvalidSetting);
}

TEST(FalseColorLegend, ContourLevelsAreLegendValues) {
  EXPECT_EQ(legend_steps(0), 8);
  EXPECT_EQ(legend_steps(1), 9);
  EXPECT_EQ(legend_steps(2), 10);
  EXPECT_EQ(legend_steps(3), 9);
  EXPECT_EQ(legend_steps(6), 8);
  EXPECT_EQ(legend_steps(7), 9);
  EXPECT_EQ(legend_steps(100), 102);
  EXPECT_EQ(contour_levels(1.0, 10000.0, 0), std::vector<double>{});
  EXPECT_EQ(contour_levels(1.0, 10000.0, 1), std::vector<double>{100});
  EXPECT_EQ(contour_levels(1.0, 10000.0, 3), (std::vector<double>{10, 100, 1000}));
  EXPECT_EQ(legend_values(1.0, 10000.0, 9), (std::vector<double>{1, 3.2, 10, 32, 100, 320, 1000, 3200, 10000}));
  EXPECT_EQ(contour_levels(1.0, 1000.0, 2), (std::vector<double>{10, 100}));
  for (int contours : {1, 2, 3, 4, 5, 9, 20, 100}) {
    const auto levels = contour_levels(0.05, 20000.0, contours);
    const auto values = legend_values(0.05, 20000.0, legend_steps(contours));
    ASSERT_EQ(levels.size(), static_cast<std::size_t>(contours));
    for (double level : levels) {
      EXPECT_GT(level, 0.05);
      EXPECT_LT(level, 20000.0);
      EXPECT_NE(std::find(values.begin(), values.end(), level), values.end()) << level;
    }
  }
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
  const std::vector<double> values = legend_values(1.0, 10000.0, 8);
  const LegendLayout layout = legend_layout(800, values, 1.0, 10000.0);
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
  const std::vector<double> values = legend_values(0.05, 20000.0, 8);
  for (std::int64_t width : {800, 400, 240, 160, 100, 65, 30, 14, 8, 3, 2, 1}) {
    SCOPED_TRACE(width);
    const LegendLayout layout = legend_layout(width, values, 0.05, 20000.0);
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
  EXPECT_TRUE(legend_layout(1, values, 0.05, 20000.0).texts.empty());
}

TEST(FalseColorLegend, BandsWiderThanCairoSurfacesRender) {
  const std::vector<double> values = legend_values(1.0, 10000.0, 8);
  const LegendLayout layout = legend_layout(40000, values, 1.0, 10000.0);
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
                         std::pair<double, double> range, int contours, LegendLayout* layout = nullptr) {
    OutputFile output(path("out.png"));
    FalseColorWriter writer(output, width, height, range, contours, "wardtone test");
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
  const std::vector<double> values = legend_values(range.first, range.second, legend_steps(contours));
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
  const auto range = false_color_range(settings, analysis.luminance);
  ASSERT_EQ(range, std::make_pair(1.0, 10000.0));

  OutputFile output(path("ramp.png"));
  FalseColorWriter false_colour(output, width, height, range, settings.contours, "wardtone test");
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
  EXPECT_NE(png.text_value("Description")->find("from 1 to 10000 cd/m\xc2\xb2"), std::string::npos);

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
  const std::vector<Rgb> expected{viridis_0, viridis_64, viridis_191, viridis_255, viridis_0,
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

TEST_F(FalseColorWriterTest, ContoursFollowVerticalAndHorizontalSteps) {
  // Three levels 10, 100, 1000 over 1 .. 10^4. Rows 0-3 at 5 cd/m², rows 4-7
  // at 50 except a block at 2000 (x 6..9, y 6..7) and a NaN pixel at (2,1).
  constexpr std::int64_t width = 12, height = 8;
  auto picture = [](std::int64_t x, std::int64_t y) {
    if (x == 2 && y == 1) return not_a_number;
    if (y < 4) return 5.0;
    if (y >= 6 && x >= 6 && x <= 9) return 2000.0;
    return 50.0;
  };
  const auto png = write(width, height, picture, {1.0, 10000.0}, 3);
  for (std::int64_t y = 0; y < height; ++y) {
    for (std::int64_t x = 0; x < width; ++x) {
      const double l = picture(x, y);
      const Rgb colour = false_color(l, 1.0, 10000.0);
      // Row 4 is brighter than row 3 across a level; the block's edge
      // pixels are brighter than their neighbours at 50 across two.
      const bool block = y >= 6 && x >= 6 && x <= 9;
      const bool on_contour = y == 4 || (block && (y == 6 || x == 6 || x == 9));
      if (std::isnan(l))
        EXPECT_EQ(pixel(png, x, y), black);
      else
        EXPECT_EQ(pixel(png, x, y), on_contour ? contrasting_colour(colour) : colour) << x << "," << y;
    }
  }
  // The NaN's neighbours at 5 cd/m² draw no line around it.
  EXPECT_EQ(pixel(png, 1, 1), false_color(5.0, 1.0, 10000.0));
  EXPECT_EQ(pixel(png, 2, 0), false_color(5.0, 1.0, 10000.0));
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
    FalseColorWriter writer(memory, 12, 3, {1.0, 10000.0}, 2, "wardtone test");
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
  EXPECT_THROW(FalseColorWriter(output, 0, 4, {1.0, 10.0}), std::invalid_argument);
  EXPECT_THROW(FalseColorWriter(output, 4, 4, {10.0, 1.0}), InvalidSetting);
  EXPECT_THROW(FalseColorWriter(output, 4, 4, {1.0, 10.0}, max_contours + 1), InvalidSetting);
  FalseColorWriter writer(output, 4, 2, {1.0, 10.0});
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
