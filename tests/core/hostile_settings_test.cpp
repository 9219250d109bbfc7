// SPDX-License-Identifier: MIT
// Hostile settings and headers (issue #18, class 6 and the TIFF Orientation
// item of class 5), through the library: each must give the normal error or
// a warning, never undefined behaviour, a non-finite factor or a report
// value that JSON can only write as null.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "support/picture_info.hpp"
#include "wardtone/config.hpp"
#include "wardtone/core/adaptation.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/fovea.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/pipeline/adaptation_area.hpp"
#include "wardtone/pipeline/tone_map.hpp"
#if WARDTONE_WITH_TIFF
#include "support/tiff_files.hpp"
#include "wardtone/formats/tiff.hpp"
#endif

namespace wardtone {
namespace {

constexpr std::int64_t huge = std::numeric_limits<std::int64_t>::max();

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool any_contains(const std::vector<std::string>& lines, const std::string& part) {
  for (const std::string& line : lines)
    if (contains(line, part)) return true;
  return false;
}

// A grey picture, every channel of every pixel `value` in the file's units.
MemoryImageReader grey(std::int64_t width, std::int64_t height, float value, bool absolute = true) {
  ImageInfo info = testing::radiance_like_info(width, height);
  if (!absolute) {
    info.absolute = false;
    info.to_absolute = {1.0, 1.0, 1.0};
  }
  return MemoryImageReader(info, std::vector<float>(static_cast<std::size_t>(width * height * 3), value));
}

MemoryImageReader grey_values(std::int64_t width, std::int64_t height, const std::vector<float>& values,
                              bool absolute = true) {
  ImageInfo info = testing::radiance_like_info(width, height);
  if (!absolute) {
    info.absolute = false;
    info.to_absolute = {1.0, 1.0, 1.0};
  }
  std::vector<float> pixels;
  for (float value : values)
    for (int c = 0; c < 3; ++c) pixels.push_back(value);
  return MemoryImageReader(info, pixels);
}

// Runs analyse and returns the InvalidSetting it throws; fails the test when
// it throws nothing or something else.
InvalidSetting refusal(ImageReader& reader, const ToneMapSettings& settings) {
  try {
    analyse(reader, settings);
  } catch (const InvalidSetting& error) {
    return error;
  } catch (const std::exception& error) {
    ADD_FAILURE() << "threw something else: " << error.what();
    return InvalidSetting("", "");
  }
  ADD_FAILURE() << "analyse accepted the settings";
  return InvalidSetting("", "");
}

void expect_finite_mapping(const Mapping& mapping) {
  EXPECT_TRUE(std::isfinite(mapping.lwa)) << mapping.lwa;
  EXPECT_TRUE(std::isfinite(mapping.m)) << mapping.m;
  EXPECT_TRUE(std::isfinite(mapping.n) && mapping.n > 0.0) << mapping.n;
}

// --- 1. region and calibration arithmetic ---

TEST(HostileRegion, ValuesNearInt64MaxLieOutsideThePicture) {
  auto reader = grey(4, 3, 1.0f);
  for (const Region& region : {Region{huge, 0, 1, 1}, Region{0, huge, 1, 1}, Region{1, 0, huge, 1},
                               Region{0, 1, 1, huge}, Region{huge, huge, huge, huge}}) {
    ToneMapSettings settings;
    settings.adaptation.region = region;
    const InvalidSetting error = refusal(reader, settings);
    EXPECT_TRUE(contains(error.what(), "--region")) << error.what();
    EXPECT_TRUE(contains(error.what(), "does not lie inside the 4x3 picture")) << error.what();

    ToneMapSettings calibrated;
    calibrated.calibration = Calibration{region, 100.0};
    const InvalidSetting calibration_error = refusal(reader, calibrated);
    EXPECT_TRUE(contains(calibration_error.what(), "--calibrate")) << calibration_error.what();
    EXPECT_TRUE(contains(calibration_error.what(), "does not lie inside the 4x3 picture")) << calibration_error.what();
  }
  // The last pixel still is inside.
  ToneMapSettings settings;
  settings.adaptation.region = Region{3, 2, 1, 1};
  EXPECT_NO_THROW(analyse(reader, settings));
}

TEST(HostileRegion, StatisticsClipAnyRegionToThePicture) {
  const std::vector<double> row{1.0, 2.0, 3.0, 4.0};
  auto pixels_in = [&](const Region& region) {
    AdaptationSettings settings;
    settings.region = region;
    LuminanceStatistics statistics(settings, 4, 1);
    statistics.add_row(0, row);
    return statistics.summary();
  };
  EXPECT_EQ(pixels_in(Region{2, 0, huge, 1}).pixels, 2);  // x 2 and 3
  EXPECT_DOUBLE_EQ(pixels_in(Region{2, 0, huge, huge}).mean, 3.5);
  EXPECT_EQ(pixels_in(Region{huge, 0, huge, 1}).pixels, 0);
  EXPECT_EQ(pixels_in(Region{-huge, 0, huge, 1}).pixels, 0);
  EXPECT_EQ(pixels_in(Region{-2, 0, 3, 1}).pixels, 1);  // x 0 only
}

TEST(HostileRegion, AdaptationAreaIntersectsWithoutOverflow) {
  ImageInfo info = testing::radiance_like_info(4, 4);
  info.data_window = Region{0, 0, 4, 4};
  AdaptationSettings requested;
  requested.region = Region{1, 1, huge, huge};
  const ResolvedArea area = resolve_adaptation_area(requested, info, Gaze{});
  ASSERT_TRUE(area.adaptation.region);
  EXPECT_EQ(area.adaptation.region->x, 1);
  EXPECT_EQ(area.adaptation.region->y, 1);
  EXPECT_EQ(area.adaptation.region->width, 3);
  EXPECT_EQ(area.adaptation.region->height, 3);
}

// --- 2. sums and factors that leave double range ---

TEST(HostileRange, ScaleThatPutsEveryLuminanceOutOfRangeIsRefusedNamingScale) {
  // 1e38 x 4e269 = 4e307 cd/m² a pixel: a few of them summed to infinity,
  // which gave Lwa = inf and a black picture.
  auto reader = grey(8, 8, 1e38f, false);
  ToneMapSettings settings;
  settings.scale = 4e269;
  const InvalidSetting error = refusal(reader, settings);
  EXPECT_EQ(error.subject(), "--scale");
  EXPECT_TRUE(contains(error.message(), "above 1e+288 cd/m²")) << error.what();
}

TEST(HostileRange, LuminancesBeyondWhatASumHoldsAreLeftOutWithAWarning) {
  // Half the pixels at 1e38 x 1e260 = 1e298 cd/m², half at 1e260.
  std::vector<float> values;
  for (int i = 0; i < 8; ++i) values.push_back(i % 2 == 0 ? 1e38f : 1.0f);
  auto reader = grey_values(4, 2, values, false);
  ToneMapSettings settings;
  settings.scale = 1e260;
  const Mapping mapping = analyse(reader, settings);
  expect_finite_mapping(mapping);
  EXPECT_EQ(mapping.luminance.too_large_pixels, 4);
  EXPECT_EQ(mapping.luminance.invalid_pixels, 4);
  EXPECT_EQ(mapping.luminance.pixels, 4);
  EXPECT_NEAR(mapping.lwa / 1e260, 1.0, 1e-6);
  EXPECT_TRUE(any_contains(mapping.warnings, "4 pixels have a luminance above 1e+288 cd/m² after --scale"));
  EXPECT_FALSE(any_contains(mapping.warnings, "non-finite or negative"));
}

TEST(HostileRange, SumsNeverOverflow) {
  LuminanceStatistics statistics({}, 3, 1);
  statistics.add_row(0, std::vector<double>{1.5e308, 1.5e308, 2.0});
  const LuminanceSummary summary = statistics.summary();
  EXPECT_EQ(summary.pixels, 1);
  EXPECT_EQ(summary.too_large_pixels, 2);
  EXPECT_DOUBLE_EQ(summary.mean, 2.0);
  // At the limit itself values are taken, and their sum is finite.
  LuminanceStatistics at_limit({}, 4, 1);
  at_limit.add_row(0, std::vector<double>(4, max_statistic_luminance));
  EXPECT_EQ(at_limit.summary().pixels, 4);
  EXPECT_DOUBLE_EQ(at_limit.summary().mean, max_statistic_luminance);
}

TEST(HostileRange, MedianBeyondFloatRangeIsNotFltMax) {
  AdaptationSettings settings;
  settings.kind = AdaptationKind::median;
  for (double middle : {1e39, 3.3e40, 7e100, 3e287}) {
    LuminanceStatistics statistics(settings, 3, 1);
    const std::vector<double> row{middle / 3.0, middle, middle * 3.0};
    statistics.add_row(0, row);
    statistics.begin_second_pass();
    statistics.add_row_second_pass(0, row);
    const LuminanceSummary summary = statistics.summary();
    ASSERT_TRUE(summary.median);
    EXPECT_NEAR(*summary.median / middle, 1.0, 1.0 / 16000.0) << middle;
  }
  // Radiance values of 1e38 are 1.79e40 cd/m²; the median was FLT_MAX.
  auto reader = grey(3, 3, 1e38f);
  ToneMapSettings median;
  median.adaptation.kind = AdaptationKind::median;
  const Mapping mapping = analyse(reader, median);
  ASSERT_TRUE(mapping.luminance.median);
  EXPECT_GT(mapping.luminance.mean, 1e40);  // every pixel is the mean
  EXPECT_NEAR(*mapping.luminance.median / mapping.luminance.mean, 1.0, 1.0 / 16000.0);
  EXPECT_NEAR(mapping.lwa / mapping.luminance.mean, 1.0, 1.0 / 16000.0);
  expect_finite_mapping(mapping);
}

TEST(HostileRange, HalfSumFractionStaysMeaningfulNearTheLimit) {
  std::vector<double> row(100, 1.0);
  row[7] = 1e287;
  LuminanceStatistics statistics({}, 100, 1);
  statistics.add_row(0, row);
  const LuminanceSummary summary = statistics.summary();
  EXPECT_NEAR(summary.half_sum_pixel_fraction, 0.005, 1e-3);
  EXPECT_TRUE(std::isfinite(summary.mean));
}

TEST(HostileRange, DisplayLuminancesOutsideTheirRangeAreRefused) {
  auto reader = grey(2, 2, 1.0f);
  for (double ldmax : {1e-320, 1e-7, 2e9, std::numeric_limits<double>::infinity()}) {
    ToneMapSettings settings;
    settings.ldmax = ldmax;
    settings.lda = 50.0;
    EXPECT_EQ(refusal(reader, settings).subject(), "--ldmax") << ldmax;
  }
  for (double lda : {1e-320, 1e10}) {
    ToneMapSettings settings;
    settings.lda = lda;
    EXPECT_EQ(refusal(reader, settings).subject(), "--lda") << lda;
  }
  ToneMapSettings edges;
  edges.ldmax = min_display_luminance;
  edges.lda = max_display_luminance;
  expect_finite_mapping(analyse(reader, edges));
  edges.ldmax = max_display_luminance;
  edges.lda = min_display_luminance;
  expect_finite_mapping(analyse(reader, edges));
}

TEST(HostileRange, DenormalOrHugeFactorsAreRefusedNamingTheirOption) {
  auto reader = grey(2, 2, 1.0f);
  ToneMapSettings denormal_scale;
  denormal_scale.scale = 1e-320;
  EXPECT_EQ(refusal(reader, denormal_scale).subject(), "--scale");

  ToneMapSettings fixed;
  fixed.adaptation.kind = AdaptationKind::fixed;
  fixed.adaptation.fixed_luminance = 1e300;
  EXPECT_EQ(refusal(reader, fixed).subject(), "--adapt");
  fixed.adaptation.fixed_luminance = max_statistic_luminance;
  expect_finite_mapping(analyse(reader, fixed));

  // --calibrate ...=1e308 gave a black picture and exit 0.
  ToneMapSettings calibrated;
  calibrated.calibration = Calibration{Region{0, 0, 1, 1}, 1e308};
  EXPECT_EQ(refusal(reader, calibrated).subject(), "--calibrate");
  calibrated.calibration->luminance = 1e-320;
  EXPECT_EQ(refusal(reader, calibrated).subject(), "--calibrate");
  // A legal luminance whose scale still puts the picture out of range.
  auto dim = grey(2, 2, 1e-30f);
  calibrated.calibration->luminance = 1e280;
  const InvalidSetting error = refusal(dim, calibrated);
  EXPECT_TRUE(error.subject() == "--calibrate" || contains(error.what(), "--calibrate")) << error.what();
}

TEST(HostileRange, FoveaBeyondAHemisphereIsRefused) {
  auto reader = grey(9, 9, 1.0f);
  for (double fovea : {720.0, 180.5, 0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    ToneMapSettings settings;
    settings.gaze.fixations = {{4.0, 4.0}};
    settings.gaze.fovea_degrees = fovea;
    EXPECT_EQ(refusal(reader, settings).subject(), "--fovea") << fovea;
    settings.gaze.fixations.clear();  // refused whether or not a point uses it
    EXPECT_EQ(refusal(reader, settings).subject(), "--fovea") << fovea;
  }
  ToneMapSettings widest;
  widest.gaze.fixations = {{4.0, 4.0}};
  widest.gaze.fovea_degrees = 180.0;
  EXPECT_NO_THROW(analyse(reader, widest));
}

TEST(HostileRange, FieldOfViewIsChecked) {
  auto reader = grey(4, 4, 1.0f);
  ToneMapSettings settings;
  settings.gaze.field_of_view = std::pair<double, std::optional<double>>{std::nan(""), std::nullopt};
  EXPECT_EQ(refusal(reader, settings).subject(), "--fov");
  settings.gaze.field_of_view = std::pair<double, std::optional<double>>{40.0, 180.0};
  EXPECT_EQ(refusal(reader, settings).subject(), "--fov");
}

// --- 3. VIEW values ---

TEST(HostileView, UnusableValuesAreIgnoredWithAWarning) {
  std::vector<std::string> problems;
  const View view =
      parse_radiance_view("-vtv -vh nan -vv 1e308 -vs 1e300 -vl -inf", radiance_default_view(), &problems);
  EXPECT_EQ(view.type, View::Type::perspective);
  EXPECT_DOUBLE_EQ(view.horizontal_degrees, 45.0);
  EXPECT_DOUBLE_EQ(view.vertical_degrees, 45.0);
  EXPECT_DOUBLE_EQ(view.shift, 0.0);
  EXPECT_DOUBLE_EQ(view.lift, 0.0);
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_TRUE(any_contains(problems, "VIEW -vh nan")) << problems[0];
  EXPECT_TRUE(any_contains(problems, "VIEW -vv 1e308"));
  EXPECT_TRUE(any_contains(problems, "VIEW -vs 1e300"));
  EXPECT_TRUE(any_contains(problems, "VIEW -vl -inf"));

  // Negative, zero, and angles the final type cannot have.
  problems.clear();
  parse_radiance_view("-vh -10 -vv 0", radiance_default_view(), &problems);
  EXPECT_EQ(problems.size(), 2u);
  problems.clear();
  const View late = parse_radiance_view("-vta -vh 200 -vtv", radiance_default_view(), &problems);
  EXPECT_DOUBLE_EQ(late.horizontal_degrees, 45.0);  // 200 is an angular fisheye's, not a perspective's
  EXPECT_EQ(problems.size(), 1u);
  problems.clear();
  parse_radiance_view("-vth -vh 1e400", radiance_default_view(), &problems);
  EXPECT_TRUE(any_contains(problems, "VIEW -vh 1e400: not a number"));
}

TEST(HostileView, RadiancesOwnLimitsStillPass) {
  for (const char* options : {"-vta -vh 360 -vv 360", "-vth -vh 180 -vv 180", "-vtc -vh 360 -vv 179",
                              "-vts -vh 359 -vv 359", "-vtv -vh 179.9 -vv 0.001 -vs 1000 -vl -1000",
                              "-vtl -vh 1e30 -vv 1e30", "-vtv -vp 1 2 3 -vd 0 1 0 -vh 45 -vv 30"}) {
    std::vector<std::string> problems;
    parse_radiance_view(options, radiance_default_view(), &problems);
    EXPECT_TRUE(problems.empty()) << options << ": " << (problems.empty() ? "" : problems.front());
  }
}

TEST(HostileView, TheRadianceReaderWarnsAndTheMappingKeepsFiniteAngles) {
  const std::string file =
      "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nVIEW= -vtv -vh nan -vv 30\nVIEW= -vs 1e300\n\n-Y 2 +X 2\n" +
      std::string(16, '\x80');
  InputFile input = InputFile::from_memory("view.hdr", file.data(), file.size());
  std::unique_ptr<ImageReader> reader = radiance::open_reader(std::move(input));
  const std::vector<std::string>& warnings = reader->info().warnings;
  EXPECT_TRUE(any_contains(warnings, "VIEW -vh nan")) << (warnings.empty() ? "" : warnings.front());
  EXPECT_TRUE(any_contains(warnings, "VIEW -vs 1e300"));
  ToneMapSettings settings;
  settings.gaze.fixations = {{0.0, 0.0}};
  const Mapping mapping = analyse(*reader, settings);
  EXPECT_DOUBLE_EQ(mapping.view.horizontal_degrees, 45.0);
  EXPECT_DOUBLE_EQ(mapping.view.vertical_degrees, 30.0);
  EXPECT_DOUBLE_EQ(mapping.view.shift, 0.0);
  EXPECT_TRUE(any_contains(mapping.warnings, "VIEW -vh nan"));
}

// --- 4. fixation points ---

TEST(HostileFixation, TheTopLeftCornerIsOnThePicture) {
  auto reader = grey(9, 9, 1.0f);
  ToneMapSettings settings;
  settings.gaze.fixations = {{-0.5, -0.5}};
  const Mapping mapping = analyse(reader, settings);  // was "holds no pixel"
  EXPECT_GT(mapping.fovea_pixels, 0);
  FovealArea area(default_view(9, 9), 9, 9, {{-0.5, -0.5}}, 1.0);
  EXPECT_TRUE(area.contains(0, 0));
}

TEST(HostileFixation, PointsOffThePictureAreRefusedUpFront) {
  auto reader = grey(9, 7, 1.0f);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const FixationPoint& point : {FixationPoint{-0.51, 0.0}, FixationPoint{0.0, -0.51}, FixationPoint{8.5, 0.0},
                                     FixationPoint{0.0, 6.5}, FixationPoint{nan, 0.0}, FixationPoint{1e300, 1e300}}) {
    ToneMapSettings settings;
    settings.gaze.fixations = {{4.0, 3.0}, point};
    const InvalidSetting error = refusal(reader, settings);
    EXPECT_TRUE(contains(error.what(), "fixation point outside the picture")) << error.what();
    EXPECT_TRUE(contains(error.what(), "of the 9x7 picture lies in [-0.5, 8.5) x [-0.5, 6.5)")) << error.what();
    EXPECT_EQ(reader.passes_started(), 1);  // refused before any pixel is read (1: the first pass, not begun)
  }
  ToneMapSettings last;
  last.gaze.fixations = {{8.49, 6.49}};
  EXPECT_NO_THROW(analyse(reader, last));
}

TEST(HostileFixation, AtMostSixtyFourPoints) {
  auto reader = grey(16, 16, 1.0f);
  ToneMapSettings settings;
  for (std::size_t i = 0; i < max_fixation_points; ++i)
    settings.gaze.fixations.push_back({static_cast<double>(i % 16), static_cast<double>(i / 16)});
  EXPECT_EQ(analyse(reader, settings).fixation_lwa.size(), max_fixation_points);
  settings.gaze.fixations.push_back({15.0, 15.0});
  EXPECT_EQ(refusal(reader, settings).subject(), "--fixation");
}

// --- 5. TIFF Orientation outside 1..8 ---

#if WARDTONE_WITH_TIFF
std::vector<std::uint8_t> float_tiff_with_orientation(std::optional<std::uint32_t> orientation) {
  std::vector<std::uint8_t> data(48, 0);
  const float one = 1.0f;
  std::memcpy(data.data() + 12, &one, 4);  // pixel (1, 0), red
  std::vector<testing::RawEntry> entries{{256, 4, {2}}, {257, 4, {2}}, {258, 3, {32, 32, 32}},
                                         {262, 3, {PHOTOMETRIC_RGB}}, {273, 4, {0}, true}};
  if (orientation) entries.push_back({274, 3, {*orientation}});
  for (const testing::RawEntry& entry : std::vector<testing::RawEntry>{
           {277, 3, {3}}, {278, 4, {2}}, {279, 4, {48}}, {339, 3, {3, 3, 3}}})
    entries.push_back(entry);
  return testing::raw_tiff(entries, data);
}

TEST(HostileTiff, AnOrientationOutsideOneToEightIsReadAsOneWithAWarning) {
  for (std::uint32_t value : {0u, 9u, 65535u}) {
    const auto bytes = float_tiff_with_orientation(value);
    auto reader = tiff::open_reader(InputFile::from_memory("odd.tif", bytes.data(), bytes.size()));
    const auto& warnings = reader->info().warnings;
    EXPECT_TRUE(any_contains(warnings, "Orientation " + std::to_string(value) + " is not one of TIFF 6.0's 1 to 8"))
        << value << ": " << (warnings.empty() ? "no warning" : warnings.front());
    // Still read as 1: row 0 on top, column 0 on the left.
    std::vector<float> rows(2 * 2 * 3);
    reader->read_rows(rows);
    EXPECT_EQ(rows[3], 1.0f) << value;
  }
  for (std::optional<std::uint32_t> fine : {std::optional<std::uint32_t>{}, std::optional<std::uint32_t>{1},
                                            std::optional<std::uint32_t>{3}}) {
    const auto bytes = float_tiff_with_orientation(fine);
    auto reader = tiff::open_reader(InputFile::from_memory("fine.tif", bytes.data(), bytes.size()));
    EXPECT_FALSE(any_contains(reader->info().warnings, "Orientation")) << fine.value_or(0);
  }
}
#endif

}  // namespace
}  // namespace wardtone
