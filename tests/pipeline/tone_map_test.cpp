// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/tone_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/picture_info.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/formats/memory_image.hpp"

namespace wardtone {
namespace {

using testing::radiance_like_info;
using testing::row_codes;

// A grey picture whose pixels have the given luminances (cd/m²), stored in
// Radiance units (value = L / 179 on every channel).
MemoryImageReader grey_picture(std::int64_t width, std::int64_t height, const std::vector<double>& luminances) {
  std::vector<float> pixels;
  for (double luminance : luminances)
    for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(luminance / 179.0));
  return MemoryImageReader(radiance_like_info(width, height), pixels);
}

TEST(Analyse, MeanAdaptationGivesWardsFactors) {
  auto reader = grey_picture(2, 2, {10.0, 20.0, 30.0, 40.0});
  ToneMapSettings settings;
  Mapping analysis = analyse(reader, settings);
  EXPECT_NEAR(analysis.lwa, 25.0, 1e-5);
  EXPECT_DOUBLE_EQ(analysis.lda, 50.0);
  EXPECT_DOUBLE_EQ(analysis.ldmax, 100.0);
  EXPECT_DOUBLE_EQ(analysis.m, ward_multiplier(analysis.lwa, 50.0));
  EXPECT_DOUBLE_EQ(analysis.n, analysis.m / 100.0);
  EXPECT_EQ(analysis.luminance.pixels, 4);
  EXPECT_EQ(reader.passes_started(), 2);  // one pass read, then restarted for rendering
}

TEST(Analyse, LdaDefaultsToHalfOfLdmaxAndCanBeSet) {
  auto reader = grey_picture(1, 1, {50.0});
  ToneMapSettings settings;
  settings.ldmax = 300.0;
  EXPECT_DOUBLE_EQ(analyse(reader, settings).lda, 150.0);
  settings.lda = 20.0;
  Mapping analysis = analyse(reader, settings);
  EXPECT_DOUBLE_EQ(analysis.lda, 20.0);
  EXPECT_NEAR(analysis.n, ward_multiplier(50.0, 20.0) / 300.0, 1e-9);
}

TEST(Analyse, ScaleMultipliesFileValuesOnTheWayToCandelas) {
  auto reader = grey_picture(1, 2, {10.0, 30.0});
  ToneMapSettings settings;
  settings.scale = 4.0;
  Mapping analysis = analyse(reader, settings);
  EXPECT_NEAR(analysis.lwa, 80.0, 1e-4);
  EXPECT_DOUBLE_EQ(analysis.info.to_absolute[1], 4.0 * 179.0);
}

TEST(Analyse, MedianMakesASecondPass) {
  auto reader = grey_picture(5, 1, {1.0, 1000.0, 3.0, 2.0, 5.0});
  ToneMapSettings settings;
  settings.adaptation.kind = AdaptationKind::median;
  Mapping analysis = analyse(reader, settings);
  EXPECT_NEAR(analysis.lwa, 3.0, 3.0 * 1e-6);
  EXPECT_EQ(reader.passes_started(), 3);
}

TEST(Analyse, FixedAdaptationIgnoresThePicture) {
  auto reader = grey_picture(1, 1, {7.0});
  ToneMapSettings settings;
  settings.adaptation.kind = AdaptationKind::fixed;
  settings.adaptation.fixed_luminance = 1000.0;
  Mapping analysis = analyse(reader, settings);
  EXPECT_DOUBLE_EQ(analysis.lwa, 1000.0);
  EXPECT_NEAR(analysis.m, 0.0732932, 1e-7);
}

TEST(Analyse, RegionOutsideThePictureIsRefused) {
  auto reader = grey_picture(4, 3, std::vector<double>(12, 1.0));
  ToneMapSettings settings;
  settings.adaptation.region = Region{2, 1, 3, 1};
  try {
    analyse(reader, settings);
    FAIL() << "expected InvalidSetting";
  } catch (const InvalidSetting& error) {
    EXPECT_STREQ(error.what(), "--region 2,1,3,1 does not lie inside the 4x3 picture");
  }
}

TEST(Analyse, EveryPixelExcludedIsAnErrorWithAHint) {
  auto reader = grey_picture(2, 1, {500.0, 900.0});
  ToneMapSettings settings;
  settings.adaptation.exclude_above = 100.0;
  try {
    analyse(reader, settings);
    FAIL() << "expected InvalidSetting";
  } catch (const InvalidSetting& error) {
    EXPECT_NE(std::string(error.what()).find("every one of the 2 pixels"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("raise the threshold"), std::string::npos);
  }
}

TEST(Analyse, WarnsWhenLightSourcesDominateTheMean) {
  std::vector<double> luminances(10000, 10.0);
  luminances[17] = 1e7;
  auto reader = grey_picture(100, 100, luminances);
  ToneMapSettings settings;
  Mapping analysis = analyse(reader, settings);
  ASSERT_EQ(analysis.warnings.size(), 1u);
  EXPECT_NE(analysis.warnings[0].find("0.005% of the pixels carry half of the mean"), std::string::npos)
      << analysis.warnings[0];
  EXPECT_NE(analysis.warnings[0].find("--adapt logmean or --exclude-above"), std::string::npos);

  settings.adaptation.kind = AdaptationKind::logmean;
  EXPECT_TRUE(analyse(reader, settings).warnings.empty());
  auto even = grey_picture(100, 100, std::vector<double>(10000, 10.0));
  EXPECT_TRUE(analyse(even, ToneMapSettings{}).warnings.empty());
}

TEST(Analyse, BlackPictureWarnsAndStillMaps) {
  auto reader = grey_picture(2, 2, {0.0, 0.0, 0.0, 0.0});
  Mapping analysis = analyse(reader, ToneMapSettings{});
  EXPECT_DOUBLE_EQ(analysis.lwa, 0.0);
  EXPECT_TRUE(std::isfinite(analysis.n));
  ASSERT_EQ(analysis.warnings.size(), 1u);
  EXPECT_NE(analysis.warnings[0].find("black"), std::string::npos);
}

TEST(Analyse, InvalidPixelsAreReportedInAWarning) {
  ImageInfo info = radiance_like_info(2, 1);
  MemoryImageReader reader(info, {1.0f, 1.0f, 1.0f, std::nanf(""), 0.0f, 0.0f});
  Mapping analysis = analyse(reader, ToneMapSettings{});
  EXPECT_EQ(analysis.luminance.invalid_pixels, 1);
  EXPECT_EQ(analysis.luminance.pixels, 1);
  ASSERT_FALSE(analysis.warnings.empty());
  EXPECT_NE(analysis.warnings[0].find("1 pixels have a non-finite or negative luminance"), std::string::npos);
}

TEST(DisplayMatrix, NeutralRadiancePixelsStayNeutralAndScaleByN) {
  ImageInfo info = radiance_like_info(1, 1);
  Mat3 matrix = display_matrix(info, 0.01);
  Vec3 display = multiply(matrix, Vec3{1.0, 1.0, 1.0});
  for (double channel : display) EXPECT_NEAR(channel, 1.79, 1e-9);
}

TEST(Render, APixelAtTheAdaptationLuminanceLandsWhereWardSays) {
  // Lwa = 50 = Lda: m = 1 and n = 0.01, so the pixel shows at 0.5 linear,
  // sRGB-encoded 0.735357, code round(187.516) = 188.
  auto reader = grey_picture(1, 1, {50.0});
  ToneMapSettings settings;
  Mapping analysis = analyse(reader, settings);
  MemoryImageWriter writer(SampleType::uint8, 1, 1);
  RenderResult result = render(reader, analysis, writer);
  ASSERT_EQ(writer.rows_written(), 1);
  EXPECT_EQ(row_codes(writer, 0), (std::vector<std::uint16_t>{188, 188, 188}));
  EXPECT_EQ(result.clipped_pixels, 0);
  EXPECT_TRUE(writer.finished());
}

TEST(Render, CountsClippedPixelsAndWrites16Bits) {
  auto reader = grey_picture(3, 1, {1.0, 10.0, 1e6});
  ToneMapSettings settings;
  settings.encoding.bits = 16;
  settings.encoding.transfer.kind = TransferFunction::Kind::linear;
  settings.adaptation.kind = AdaptationKind::fixed;
  settings.adaptation.fixed_luminance = 50.0;
  Mapping analysis = analyse(reader, settings);
  MemoryImageWriter writer(SampleType::uint16, 3, 1);
  RenderResult result = render(reader, analysis, writer);
  EXPECT_EQ(result.clipped_pixels, 1);
  auto codes = row_codes(writer, 0);
  ASSERT_EQ(codes.size(), 9u);
  // n = 0.01: 1 cd/m² -> 0.01 * 65535 = 655.35 -> 655; 10 cd/m² -> 6553.5 -> 6554 (float rounding aside).
  EXPECT_NEAR(codes[0], 655, 1);
  EXPECT_NEAR(codes[3], 6554, 1);
  EXPECT_EQ(codes[6], 65535);
}

}  // namespace
}  // namespace wardtone
