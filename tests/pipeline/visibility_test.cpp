// SPDX-License-Identifier: MIT
#include "pipeline/false_color.hpp"
#include "pipeline/visibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/picture_info.hpp"
#include "support/png_decode.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/io/output_file.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

namespace fs = std::filesystem;
using test::decode_png;
using test::DecodedPng;
using testing::radiance_like_info;
using testing::row_codes;

// A grey picture in Radiance units (value = L / 179 on every channel), from
// rows of luminances in cd/m².
MemoryImageReader grey_picture(const std::vector<std::vector<double>>& rows) {
  std::vector<float> pixels;
  for (const auto& row : rows)
    for (double luminance : row)
      for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(luminance / 179.0));
  return MemoryImageReader(radiance_like_info(static_cast<std::int64_t>(rows.front().size()),
                                              static_cast<std::int64_t>(rows.size())),
                           pixels);
}

// Two rows, `low` on the left half and `high` on the right: the step lies
// between columns 3 and 4, so exactly those columns see it.
MemoryImageReader two_level_picture(double low, double high) {
  std::vector<double> row{low, low, low, low, high, high, high, high};
  return grey_picture({row, row});
}

ToneMapSettings fixed_adaptation(double lwa, double ldmax, double lda, int bits) {
  ToneMapSettings settings;
  settings.adaptation.kind = AdaptationKind::fixed;
  settings.adaptation.fixed_luminance = lwa;
  settings.ldmax = ldmax;
  settings.lda = lda;
  settings.encoding.bits = bits;
  return settings;
}

// The linear display values [low, high) that quantise to `code`.
struct CodeInterval {
  double low, high;
};
CodeInterval code_interval(int bits, std::uint32_t code) {
  const TransferFunction srgb;
  const double max_code = std::ldexp(1.0, bits) - 1.0;
  return {srgb.decode((code - 0.5) / max_code), srgb.decode((code + 0.5) / max_code)};
}

// The map's colours back to classes, one letter each: '.' invisible in both,
// 'V' visible in both, 'H' lost by clipping high, 'L' crushed low,
// 'Q' lost by quantisation, 'S' shown but invisible in the world.
char class_letter(const DecodedPng& map, std::uint32_t x, std::uint32_t y) {
  const Rgb8 colour{static_cast<std::uint8_t>(map.sample(x, y, 0)), static_cast<std::uint8_t>(map.sample(x, y, 1)),
                    static_cast<std::uint8_t>(map.sample(x, y, 2))};
  if (colour == visibility_colour_visible_both) return 'V';
  if (colour == visibility_colour_lost_clipped_high) return 'H';
  if (colour == visibility_colour_lost_crushed_low) return 'L';
  if (colour == visibility_colour_lost_quantisation) return 'Q';
  if (colour == visibility_colour_shown_not_in_world) return 'S';
  if (colour.red == colour.green && colour.green == colour.blue) return '.';
  return '?';
}

std::vector<std::string> class_grid(const DecodedPng& map) {
  std::vector<std::string> grid(map.height, std::string(map.width, ' '));
  for (std::uint32_t y = 0; y < map.height; ++y)
    for (std::uint32_t x = 0; x < map.width; ++x) grid[y][x] = class_letter(map, x, y);
  return grid;
}

std::vector<std::string> uniform_grid(std::size_t width, std::size_t height, char letter) {
  return std::vector<std::string>(height, std::string(width, letter));
}

struct Outcome {
  VisibilityFigures figures;
  DecodedPng map;
  std::vector<std::uint16_t> first_row_codes;  // what the display got
  std::vector<std::string> classes;            // from the map
};

class VisibilityTest : public ::testing::Test {
 protected:
  // The real pipeline: analyse, then render with the analyser riding along.
  // `n` replaces Ward's factor, as another operator would.
  Outcome run(MemoryImageReader& reader, const ToneMapSettings& settings, std::optional<double> n = {}) {
    Mapping analysis = analyse(reader, settings);
    if (n) {
      analysis.n = *n;
      analysis.m = *n * analysis.ldmax;
      analysis.to_display = display_matrix(analysis.info, *n);
    }
    const std::string path = (directory_ / "map.png").string();
    Outcome outcome;
    {
      OutputFile map(path);
      VisibilityAnalyser analyser(analysis, &map);
      MemoryImageWriter writer(settings.encoding.bits == 8 ? SampleType::uint8 : SampleType::uint16,
                               reader.info().width, reader.info().height);
      RowObserver* observers[] = {&analyser};
      render(reader, analysis, writer, observers);
      map.commit();
      outcome.figures = analyser.figures();
      outcome.first_row_codes = row_codes(writer, 0);
    }
    outcome.map = decode_png(path);
    outcome.classes = class_grid(outcome.map);
    expect_counts_match(outcome);
    return outcome;
  }

  // Every picture here lies wholly in its data window, so each pixel of the
  // map is counted once.
  static void expect_counts_match(const Outcome& outcome) {
    std::map<char, std::int64_t> letters;
    for (const std::string& row : outcome.classes)
      for (char letter : row) ++letters[letter];
    const VisibilityFigures& f = outcome.figures;
    EXPECT_EQ(f.pixels, static_cast<std::int64_t>(outcome.map.width) * outcome.map.height);
    EXPECT_EQ(f.invisible_both, letters['.']);
    EXPECT_EQ(f.visible_both, letters['V']);
    EXPECT_EQ(f.lost_clipped_high, letters['H']);
    EXPECT_EQ(f.lost_crushed_low, letters['L']);
    EXPECT_EQ(f.lost_quantisation, letters['Q']);
    EXPECT_EQ(f.shown_not_in_world, letters['S']);
    EXPECT_EQ(letters['?'], 0);
  }

  wardtone::testing::TemporaryDirectory directory_;
};

std::vector<std::string> step_at_the_middle(char letter) {
  std::string row = "........";
  row[3] = row[4] = letter;
  return {row, row};
}

TEST_F(VisibilityTest, FlatPictureIsInvisibleEverywhere) {
  auto reader = grey_picture({{20, 20, 20, 20}, {20, 20, 20, 20}, {20, 20, 20, 20}});
  Outcome outcome = run(reader, ToneMapSettings{});
  EXPECT_EQ(outcome.figures.pixels, 12);
  EXPECT_EQ(outcome.figures.invisible_both, 12);
  EXPECT_EQ(outcome.classes, uniform_grid(4, 3, '.'));
}

TEST_F(VisibilityTest, StepOfThreeThresholdsInsideTheDisplayRangeIsVisibleInBoth) {
  // Lwa = Lda = 50: m = 1, n = 0.01, both thresholds 5.24 cd/m²; 40 and 55.7
  // cd/m² show at 0.40 and 0.56, well inside the display's range.
  const double threshold = blackwell_threshold(50.0);
  auto reader = two_level_picture(40.0, 40.0 + 3.0 * threshold);
  Outcome outcome = run(reader, fixed_adaptation(50.0, 100.0, 50.0, 8));
  EXPECT_EQ(outcome.classes, step_at_the_middle('V'));
  EXPECT_EQ(outcome.figures.visible_both, 4);
  EXPECT_DOUBLE_EQ(outcome.figures.world_threshold, threshold);
  EXPECT_DOUBLE_EQ(outcome.figures.display_threshold, threshold);
}

TEST_F(VisibilityTest, StepJustAboveThresholdInAClippedRegionIsLostByClipping) {
  // n = 0.01: 200 and 205.5 cd/m² both show above 1, so both clip to full
  // scale, at any depth and in either clip mode.
  const double threshold = blackwell_threshold(50.0);
  for (int bits : {8, 16}) {
    for (ClipMode clip : {ClipMode::channel, ClipMode::hue}) {
      SCOPED_TRACE(::testing::Message() << bits << " bits, clip " << (clip == ClipMode::hue ? "hue" : "channel"));
      auto reader = two_level_picture(200.0, 200.0 + 1.05 * threshold);
      ToneMapSettings settings = fixed_adaptation(50.0, 100.0, 50.0, bits);
      settings.encoding.clip = clip;
      Outcome outcome = run(reader, settings);
      EXPECT_EQ(outcome.classes, step_at_the_middle('H'));
      EXPECT_EQ(outcome.figures.lost_clipped_high, 4);
    }
  }
}

TEST_F(VisibilityTest, TheSameStepInsideTheDisplayRangeIsKept) {
  // The companion of the clipped step: at 50 cd/m² (shown at 0.5) and 16 bits
  // nothing but clipping could have lost it.
  const double threshold = blackwell_threshold(50.0);
  auto reader = two_level_picture(50.0, 50.0 + 1.05 * threshold);
  Outcome outcome = run(reader, fixed_adaptation(50.0, 100.0, 50.0, 16));
  EXPECT_EQ(outcome.classes, step_at_the_middle('V'));
}

TEST_F(VisibilityTest, VisibleStepWhoseEndsBothShowBlackIsCrushedLow) {
  // A 10,000 cd/m² display seen by a viewer adapted to 1 cd/m²: Lwa = Lda = 1
  // gives m = 1 and both thresholds 0.436 cd/m², while code 0 of 8-bit sRGB
  // covers everything below 10,000 * 0.5 / 255 / 12.92 = 1.52 cd/m².
  const double threshold = blackwell_threshold(1.0);
  const double low = 0.2, high = low + 1.5 * threshold;
  {
    auto reader = two_level_picture(low, high);
    Outcome outcome = run(reader, fixed_adaptation(1.0, 10000.0, 1.0, 8));
    ASSERT_EQ(outcome.first_row_codes[0], 0);
    ASSERT_EQ(outcome.first_row_codes[3 * 7], 0);
    EXPECT_EQ(outcome.classes, step_at_the_middle('L'));
    EXPECT_EQ(outcome.figures.lost_crushed_low, 4);
  }
  {
    // 16 bits resolve the same step (codes 17 and 72).
    auto reader = two_level_picture(low, high);
    Outcome outcome = run(reader, fixed_adaptation(1.0, 10000.0, 1.0, 16));
    EXPECT_EQ(outcome.classes, step_at_the_middle('V'));
  }
}

TEST_F(VisibilityTest, StepInsideOneDisplayCodeIsLostByQuantisationAndKeptAtSixteenBits) {
  // Ldmax 100, Lda 1: the display threshold, 0.436 cd/m² = 0.0044 of full
  // scale, is narrower than an 8-bit sRGB code near white (0.0083). Lwa = 1
  // gives m = 1, so the world luminance is 100 times the linear display value.
  const double threshold = blackwell_threshold(1.0);
  const CodeInterval code = code_interval(8, 231);
  const double middle = (code.low + code.high) / 2.0;
  const double low = 100.0 * (middle - 0.75 * threshold / 100.0);
  const double high = 100.0 * (middle + 0.75 * threshold / 100.0);
  ASSERT_GT(low / 100.0, code.low + 5e-4);
  ASSERT_LT(high / 100.0, code.high - 5e-4);
  ASSERT_GE(high - low, threshold);
  {
    auto reader = two_level_picture(low, high);
    Outcome outcome = run(reader, fixed_adaptation(1.0, 100.0, 1.0, 8));
    ASSERT_EQ(outcome.first_row_codes[0], 231);
    ASSERT_EQ(outcome.first_row_codes[3 * 7], 231);
    EXPECT_EQ(outcome.classes, step_at_the_middle('Q'));
    EXPECT_EQ(outcome.figures.lost_quantisation, 4);
  }
  {
    auto reader = two_level_picture(low, high);
    Outcome outcome = run(reader, fixed_adaptation(1.0, 100.0, 1.0, 16));
    EXPECT_EQ(outcome.classes, step_at_the_middle('V'));
  }
}

TEST_F(VisibilityTest, SubThresholdStepAcrossACodeBoundaryIsShownNotInTheWorld) {
  // The same display: half a threshold across the boundary between codes 231
  // and 232 becomes a whole code, 0.83 cd/m², twice the display threshold
  // (banding). At 16 bits the step stays as small as it is.
  const double threshold = blackwell_threshold(1.0);
  const double boundary = code_interval(8, 231).high;
  const double low = 100.0 * (boundary - 0.25 * threshold / 100.0);
  const double high = 100.0 * (boundary + 0.25 * threshold / 100.0);
  {
    auto reader = two_level_picture(low, high);
    Outcome outcome = run(reader, fixed_adaptation(1.0, 100.0, 1.0, 8));
    ASSERT_EQ(outcome.first_row_codes[0], 231);
    ASSERT_EQ(outcome.first_row_codes[3 * 7], 232);
    EXPECT_EQ(outcome.classes, step_at_the_middle('S'));
    EXPECT_EQ(outcome.figures.shown_not_in_world, 4);
  }
  {
    auto reader = two_level_picture(low, high);
    Outcome outcome = run(reader, fixed_adaptation(1.0, 100.0, 1.0, 16));
    EXPECT_EQ(outcome.classes, uniform_grid(8, 2, '.'));
  }
}

TEST_F(VisibilityTest, LargerFactorThanWardsShowsWhatTheWorldHides) {
  // A dim scene, Lwa = 1: a step of 0.8 world thresholds. Ward's n = 0.12
  // keeps it below the display threshold (12.0 * 0.35 = 4.2 < 5.24 cd/m²);
  // mean-value mapping's n = 1 / (2 Lav) = 0.5 shows it at 17 cd/m².
  const double threshold = blackwell_threshold(1.0);
  const ToneMapSettings settings = fixed_adaptation(1.0, 100.0, 50.0, 16);
  {
    auto reader = two_level_picture(1.0, 1.0 + 0.8 * threshold);
    Outcome outcome = run(reader, settings);
    EXPECT_EQ(outcome.classes, uniform_grid(8, 2, '.'));
  }
  {
    auto reader = two_level_picture(1.0, 1.0 + 0.8 * threshold);
    Outcome outcome = run(reader, settings, 0.5);
    EXPECT_EQ(outcome.classes, step_at_the_middle('S'));
  }
}

TEST_F(VisibilityTest, MapPaintsTheClassesOverTheDimmedPicture) {
  // n = 0.01, thresholds 5.24 cd/m². The top half shows at 0.4 and 0.6; the
  // bottom half (200 and 206 cd/m²) clips to white. Rows 1 and 2 meet across
  // a large visible step; inside the bottom the 6 cd/m² step is lost.
  auto reader = grey_picture({{40, 40, 40, 60, 60, 60},
                              {40, 40, 40, 60, 60, 60},
                              {200, 200, 200, 206, 206, 206},
                              {200, 200, 200, 206, 206, 206}});
  Outcome outcome = run(reader, fixed_adaptation(50.0, 100.0, 50.0, 8));
  EXPECT_EQ(outcome.map.width, 6u);
  EXPECT_EQ(outcome.map.height, 4u);
  EXPECT_EQ(outcome.map.bit_depth, 8);
  EXPECT_EQ(outcome.map.color_type, 2);
  EXPECT_TRUE(outcome.map.srgb_intent.has_value());
  EXPECT_EQ(outcome.classes, (std::vector<std::string>{"..VV..", "VVVVVV", "VVVVVV", "..HH.."}));

  // Unpainted pixels: the displayed luminance dimmed in linear light, as grey.
  const TransferFunction srgb;
  auto dimmed_grey = [&](double display_linear) {
    const double shown = srgb.decode(static_cast<double>(std::lround(srgb.encode(display_linear) * 255.0)) / 255.0);
    return static_cast<std::uint16_t>(std::lround(srgb.encode(visibility_map_dimming * shown) * 255.0));
  };
  EXPECT_EQ(outcome.map.sample(0, 0, 0), dimmed_grey(0.4));
  EXPECT_EQ(outcome.map.sample(5, 0, 1), dimmed_grey(0.6));
  EXPECT_EQ(outcome.map.sample(0, 3, 2), dimmed_grey(1.0));
  EXPECT_EQ(outcome.map.sample(0, 3, 0), 108);  // white dimmed to 0.15

  const VisibilityFigures& f = outcome.figures;
  EXPECT_EQ(f.pixels, 24);
  EXPECT_EQ(f.visible_both, 14);
  EXPECT_EQ(f.lost_clipped_high, 2);
  EXPECT_EQ(f.invisible_both, 8);
  double sum = 0.0;
  for (const auto& [key, value] : visibility_report_fields(f))
    if (key != "visib_pixels" && key.find("threshold") == std::string::npos) sum += value;
  EXPECT_DOUBLE_EQ(sum, 1.0);

  auto description = outcome.map.text_value("Description");
  ASSERT_TRUE(description);
  EXPECT_NE(description->find("lost_clipped_high = rgb(213,94,0)"), std::string::npos);
}

TEST_F(VisibilityTest, PixelsOutsideTheDataWindowTakeNoPart) {
  // Black columns outside the data window would make a visible step with
  // the 40 cd/m² inside; they are neither counted nor compared.
  ImageInfo info = radiance_like_info(4, 3);
  info.data_window = Region{1, 0, 2, 3};
  std::vector<float> pixels;
  for (int y = 0; y < 3; ++y)
    for (double luminance : {0.0, 40.0, 40.0, 0.0})
      for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(luminance / 179.0));
  MemoryImageReader reader(info, pixels);
  ToneMapSettings settings = fixed_adaptation(50.0, 100.0, 50.0, 8);
  Mapping analysis = analyse(reader, settings);
  VisibilityAnalyser analyser(analysis);
  MemoryImageWriter writer(SampleType::uint8, info.width, info.height);
  RowObserver* observers[] = {&analyser};
  render(reader, analysis, writer, observers);
  EXPECT_EQ(analyser.figures().pixels, 6);
  EXPECT_EQ(analyser.figures().invisible_both, 6);
}

TEST_F(VisibilityTest, SinglePixelHasNoStep) {
  auto reader = grey_picture({{5000.0}});
  Outcome outcome = run(reader, fixed_adaptation(50.0, 100.0, 50.0, 8));
  EXPECT_EQ(outcome.figures.pixels, 1);
  EXPECT_EQ(outcome.figures.invisible_both, 1);
}

TEST_F(VisibilityTest, SingleRowComparesAlongTheRow) {
  const double threshold = blackwell_threshold(50.0);
  auto reader = grey_picture({{40, 40, 40 + 3 * threshold, 40 + 3 * threshold, 40 + 3 * threshold}});
  Outcome outcome = run(reader, fixed_adaptation(50.0, 100.0, 50.0, 8));
  EXPECT_EQ(outcome.classes, (std::vector<std::string>{".VV.."}));
}

// Rows fed directly: out-of-gamut colours whose step lies in a channel that
// clipping at 0 removes.
Mapping two_pixel_analysis() {
  Mapping analysis;
  analysis.info = radiance_like_info(2, 1);
  analysis.lwa = 50.0;
  analysis.lda = 50.0;
  analysis.ldmax = 100.0;
  analysis.m = 1.0;
  analysis.n = 0.01;
  return analysis;
}

TEST(Visibility, StepCarriedByAChannelClippedAtZeroIsCrushedLow) {
  // Unclipped luminances 0.2905 and 0.1906 of full scale differ by 10 cd/m²
  // (1.9 thresholds), all in the red channel below 0; once it is clipped the
  // two pixels are the same colour.
  const Mapping analysis = two_pixel_analysis();
  const std::vector<std::uint16_t> codes{0, 179, 179, 0, 179, 179};
  const std::vector<double> luminance{29.05, 19.06};
  const std::vector<float> linear{-0.3f, 0.45f, 0.45f, -0.77f, 0.45f, 0.45f};
  const std::vector<float> stored(6, 0.0f);
  VisibilityAnalyser analyser(analysis);
  analyser.observe(RenderedRow{0, stored, luminance, linear, codes});
  analyser.finish();
  EXPECT_EQ(analyser.figures().lost_crushed_low, 2);
}

TEST(Visibility, RefusesRowsOutOfOrderAndAnEarlyFinish) {
  Mapping analysis = two_pixel_analysis();
  analysis.info = radiance_like_info(2, 2);
  const std::vector<std::uint16_t> codes(6, 0);
  const std::vector<double> luminance(2, 0.0);
  const std::vector<float> linear(6, 0.0f);
  const std::vector<float> stored(6, 0.0f);
  VisibilityAnalyser analyser(analysis);
  EXPECT_THROW(analyser.observe(RenderedRow{1, stored, luminance, linear, codes}), std::logic_error);
  analyser.observe(RenderedRow{0, stored, luminance, linear, codes});
  EXPECT_THROW(analyser.finish(), std::logic_error);
  const std::vector<double> short_luminance(1, 0.0);
  EXPECT_THROW(analyser.observe(RenderedRow{1, stored, short_luminance, linear, codes}), std::invalid_argument);
  const std::vector<std::uint16_t> too_large{256, 0, 0, 0, 0, 0};
  EXPECT_THROW(analyser.observe(RenderedRow{1, stored, luminance, linear, too_large}), std::invalid_argument);
}

TEST(Visibility, ReportFieldsAreFractionsUnderVisibKeys) {
  VisibilityFigures figures;
  figures.pixels = 8;
  figures.visible_both = 1;
  figures.lost_clipped_high = 2;
  figures.lost_crushed_low = 1;
  figures.lost_quantisation = 1;
  figures.shown_not_in_world = 1;
  figures.invisible_both = 2;
  figures.world_threshold = 0.5;
  figures.display_threshold = 5.0;
  const std::vector<std::pair<std::string, double>> expected{
      {"visib_pixels", 8.0},
      {"visib_visible_both", 0.125},
      {"visib_lost_clipped_high", 0.25},
      {"visib_lost_crushed_low", 0.125},
      {"visib_lost_quantisation", 0.125},
      {"visib_shown_not_in_world", 0.125},
      {"visib_invisible_both", 0.25},
      {"visib_world_threshold", 0.5},
      {"visib_display_threshold", 5.0},
  };
  EXPECT_EQ(visibility_report_fields(figures), expected);
  EXPECT_EQ(figures.lost(), 4);
  EXPECT_EQ(VisibilityFigures{}.fraction(0), 0.0);
}

TEST(Visibility, LegendColoursAreDistinctAndCoverEveryClass) {
  for (std::size_t i = 0; i < visibility_legend.size(); ++i) {
    EXPECT_EQ(&visibility_legend_entry(visibility_legend[i].visibility_class), &visibility_legend[i]);
    for (std::size_t j = i + 1; j < visibility_legend.size(); ++j) {
      EXPECT_NE(visibility_legend[i].visibility_class, visibility_legend[j].visibility_class);
      if (visibility_legend[i].painted && visibility_legend[j].painted) {
        EXPECT_FALSE(visibility_legend[i].colour == visibility_legend[j].colour);
      }
    }
    // Painted colours are never grey, so the dimmed picture cannot pass for one.
    const Rgb8& c = visibility_legend[i].colour;
    if (visibility_legend[i].painted) {
      EXPECT_FALSE(c.red == c.green && c.green == c.blue);
    }
  }
}

TEST_F(VisibilityTest, TheMapCarriesItsOwnColourLegend) {
  // A 400-pixel-wide picture: the band below names the six classes, each
  // swatch in its class's colour where the layout puts it.
  std::vector<std::vector<double>> rows(3, std::vector<double>(400, 40.0));
  for (auto& row : rows)
    for (std::size_t x = 200; x < 400; ++x) row[x] = 200.0;
  auto reader = grey_picture(rows);
  const Mapping analysis = analyse(reader, fixed_adaptation(50.0, 100.0, 50.0, 8));
  const std::string path = (directory_ / "legend.png").string();
  {
    OutputFile map(path);
    VisibilityAnalyser analyser(analysis, &map, true);
    MemoryImageWriter writer(SampleType::uint8, 400, 3);
    RowObserver* observers[] = {&analyser};
    render(reader, analysis, writer, observers);
    map.commit();
  }
  std::vector<LegendCategory> categories;
  for (const VisibilityLegendEntry& entry : visibility_legend)
    categories.push_back({{entry.colour.red, entry.colour.green, entry.colour.blue}, entry.label});
  const LegendLayout layout = category_legend_layout(400, categories);
  const DecodedPng png = decode_png(path);
  ASSERT_EQ(png.width, 400u);
  ASSERT_EQ(png.height, 3u + static_cast<std::uint32_t>(layout.height));
  ASSERT_EQ(layout.swatches.size(), visibility_legend.size());
  for (std::size_t i = 0; i < visibility_legend.size(); ++i) {
    const LegendSwatch& swatch = layout.swatches[i];
    const auto x = static_cast<std::uint32_t>((swatch.x0 + swatch.x1) / 2);
    const auto y = static_cast<std::uint32_t>(3 + (swatch.y0 + swatch.y1) / 2);
    const Rgb8 expected = visibility_legend[i].painted ? visibility_legend[i].colour : Rgb8{96, 96, 96};
    EXPECT_EQ(png.sample(x, y, 0), expected.red) << visibility_legend[i].key;
    EXPECT_EQ(png.sample(x, y, 1), expected.green) << visibility_legend[i].key;
    EXPECT_EQ(png.sample(x, y, 2), expected.blue) << visibility_legend[i].key;
    EXPECT_GT(swatch.y1, swatch.y0);
  }
  // The picture's rows are the map itself: the right half clips high (white).
  EXPECT_EQ(class_grid(png)[1][100], '.');
  if (!layout.texts.empty()) {
    EXPECT_EQ(layout.texts.size(), visibility_legend.size());
    EXPECT_EQ(layout.texts.front().text, visibility_legend.front().label);
  }
}

}  // namespace
}  // namespace wardtone
