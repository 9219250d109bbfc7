// SPDX-License-Identifier: MIT
// --view and --units: what the user declares in place of the file's header,
// and the warning that suggests --view for an undeclared fisheye photograph.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "pipeline/visibility.hpp"
#include "support/picture_info.hpp"
#include "support/radiance_fixture.hpp"
#include "support/shared_data.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/formats/reader_adjustments.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

using testing::inscribed_circle_pixels;
using testing::radiance_like_info;

bool has_warning(const Mapping& mapping, const std::string& part) {
  return std::any_of(mapping.warnings.begin(), mapping.warnings.end(),
                     [&](const std::string& warning) { return warning.find(part) != std::string::npos; });
}

// A square "photograph": 100 cd/m² inside the inscribed circle, 0 outside
// (and 900 cd/m² on the pixels of one corner when `lit_corner`).
std::unique_ptr<ImageReader> circle_photo(std::int64_t size, bool lit_corner = false) {
  std::vector<float> pixels;
  const double r = static_cast<double>(size) / 2.0;
  for (std::int64_t y = 0; y < size; ++y)
    for (std::int64_t x = 0; x < size; ++x) {
      const double dx = static_cast<double>(x) + 0.5 - r, dy = static_cast<double>(y) + 0.5 - r;
      double luminance = dx * dx + dy * dy <= r * r ? 100.0 : 0.0;
      if (lit_corner && x == 0 && y == 0) luminance = 900.0;
      for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(luminance / 179.0));
    }
  return std::make_unique<MemoryImageReader>(radiance_like_info(size, size), std::move(pixels));
}

TEST(DeclaredView, AFisheyeViewLeavesTheCornersOutOfEveryStatistic) {
  const std::int64_t size = 64;
  auto plain = circle_photo(size);
  const Mapping undeclared = analyse(*plain, {});
  const double share = static_cast<double>(inscribed_circle_pixels(size)) / static_cast<double>(size * size);
  EXPECT_NEAR(undeclared.lwa, 100.0 * share, 1e-6 * 100.0);
  EXPECT_TRUE(has_warning(undeclared, "--view"));

  ReaderOptions options;
  options.view = "-vta -vh 180 -vv 180";
  auto declared_reader = adjust_reader(circle_photo(size), options);
  const Mapping declared = analyse(*declared_reader, {});
  EXPECT_NEAR(declared.lwa, 100.0, 1e-6 * 100.0);
  EXPECT_EQ(declared.luminance.pixels, inscribed_circle_pixels(size));
  EXPECT_EQ(declared.info.view, "-vta -vh 180 -vv 180");
  EXPECT_FALSE(has_warning(declared, "--view"));

  // The visibility map counts the circle's pixels alone.
  VisibilityAnalyser visibility(declared, nullptr);
  MemoryImageWriter codes(SampleType::uint8, size, size);
  RowObserver* observers[] = {&visibility};
  render(*declared_reader, declared, codes, observers);
  EXPECT_EQ(visibility.figures().pixels, inscribed_circle_pixels(size));
}

// The lit pixels' square is the crop the warning suggests, for a circle
// smaller than the frame: here radius 10 about (30, 20) in 60 x 40, so
// pixel centres 20.5 .. 39.5 across and 10.5 .. 29.5 down.
TEST(DeclaredView, TheWarningSuggestsTheCropAroundASmallCircle) {
  std::vector<float> pixels;
  for (std::int64_t y = 0; y < 40; ++y)
    for (std::int64_t x = 0; x < 60; ++x) {
      const double dx = static_cast<double>(x) + 0.5 - 30.0, dy = static_cast<double>(y) + 0.5 - 20.0;
      for (int c = 0; c < 3; ++c) pixels.push_back(dx * dx + dy * dy <= 100.0 ? 1.0f : 0.0f);
    }
  MemoryImageReader photo(radiance_like_info(60, 40), pixels);
  EXPECT_TRUE(has_warning(analyse(photo, {}), "--crop 20,10,20,20 --view \"-vta -vh 180 -vv 180\""));
  // A circle that fills a square frame needs no crop.
  auto filled = circle_photo(30);
  const Mapping mapping = analyse(*filled, {});
  EXPECT_TRUE(has_warning(mapping, "lens --view \"-vta -vh 180 -vv 180\""));
  EXPECT_FALSE(has_warning(mapping, "--crop"));
}

TEST(DeclaredView, TheWarningNeedsAnAllZeroBorderWithLightInside) {
  auto lit = circle_photo(40, true);
  EXPECT_FALSE(has_warning(analyse(*lit, {}), "--view"));
  // A VIEW line or --fov says what the picture is.
  ToneMapSettings fov;
  fov.gaze.field_of_view = std::pair<double, std::optional<double>>{60.0, std::nullopt};
  auto photo = circle_photo(40);
  EXPECT_FALSE(has_warning(analyse(*photo, fov), "--view"));
  ReaderOptions perspective;
  perspective.view = "-vtv -vh 60 -vv 60";
  auto declared = adjust_reader(circle_photo(40), perspective);
  EXPECT_FALSE(has_warning(analyse(*declared, {}), "--view"));
  // Outside a data window the pixels are black by definition.
  ImageInfo windowed = radiance_like_info(40, 40);
  windowed.data_window = Region{12, 12, 16, 16};  // within the circle
  std::vector<float> lit_window(40 * 40 * 3, 0.0f);
  for (std::int64_t y = 12; y < 28; ++y)
    for (std::int64_t x = 12; x < 28; ++x)
      for (std::size_t c = 0; c < 3; ++c) lit_window[static_cast<std::size_t>(y * 40 + x) * 3 + c] = 1.0f;
  MemoryImageReader window_reader(windowed, lit_window);
  EXPECT_FALSE(has_warning(analyse(window_reader, {}), "--view"));
  // A black picture has its own warning.
  MemoryImageReader black(radiance_like_info(8, 8), std::vector<float>(8 * 8 * 3, 0.0f));
  EXPECT_FALSE(has_warning(analyse(black, {}), "--view"));
}

TEST(DeclaredView, RefusesWhatIsNotAView) {
  for (const std::string text : {"-vta -vh abc", "vta", "", "-vtv -vh 200"}) {
    ReaderOptions options;
    options.view = text;
    try {
      (void)adjust_reader(circle_photo(4), options);
      ADD_FAILURE() << "'" << text << "' was taken";
    } catch (const InvalidSetting& error) {
      EXPECT_EQ(error.subject(), "--view");
      EXPECT_EQ(std::string(error.message()).find("ignored"), std::string::npos) << error.message();
    }
  }
}

TEST(DeclaredUnits, OverrideTheFormatAndTheWarningFollows) {
  ReaderOptions relative;
  relative.absolute = false;
  auto reader = adjust_reader(circle_photo(8), relative);
  EXPECT_FALSE(reader->info().absolute);
  const Mapping mapping = analyse(*reader, {});
  EXPECT_TRUE(has_warning(mapping, "values are relative"));

  ImageInfo pfm_like = radiance_like_info(2, 2);
  pfm_like.absolute = false;
  ReaderOptions absolute;
  absolute.absolute = true;
  auto declared = adjust_reader(std::make_unique<MemoryImageReader>(pfm_like, std::vector<float>(12, 0.5f)), absolute);
  EXPECT_TRUE(declared->info().absolute);
  EXPECT_FALSE(has_warning(analyse(*declared, {}), "values are relative"));
  auto undeclared = std::make_unique<MemoryImageReader>(pfm_like, std::vector<float>(12, 0.5f));
  EXPECT_TRUE(has_warning(analyse(*undeclared, {}), "values are relative"));
}

// ku_sample230lx.hdr (SOURCES.md): a 1296 x 864 camera HDR, its fisheye
// circle centred in the frame with a radius of about 345 pixels, no VIEW
// line. Cropped to the 692 x 692 square around it and declared a 180 degree
// angular fisheye, Lwa is the mean over the circle inscribed in the square.
TEST(DeclaredView, KuSampleLwaBecomesTheCirclesMean) {
  const auto folder = testing::shared_data_dir();
  if (!folder) GTEST_SKIP() << "shared/data is not available";
  const std::string path = (*folder / "radiance_absolute" / "ku_sample230lx.hdr").string();

  auto whole = open_image(InputFile::open(path));
  ASSERT_EQ(whole->info().width, 1296);
  ASSERT_EQ(whole->info().height, 864);
  // Radiance's luminance of RGBE values (SOURCES.md): 179 (0.265 R + 0.670 G + 0.065 B).
  const std::int64_t x0 = 302, y0 = 86, side = 692;
  const double r = static_cast<double>(side) / 2.0;
  double sum = 0.0;
  std::int64_t count = 0;
  std::vector<float> row(1296 * 3);
  for (std::int64_t y = 0; y < 864; ++y) {
    whole->read_row(row);
    if (y < y0 || y >= y0 + side) continue;
    for (std::int64_t x = x0; x < x0 + side; ++x) {
      const double dx = static_cast<double>(x - x0) + 0.5 - r, dy = static_cast<double>(y - y0) + 0.5 - r;
      if (dx * dx + dy * dy > r * r) continue;
      const float* p = &row[static_cast<std::size_t>(x) * 3];
      sum += 179.0 * (0.265 * p[0] + 0.670 * p[1] + 0.065 * p[2]);
      ++count;
    }
  }
  const double circle_mean = sum / static_cast<double>(count);

  ReaderOptions options;
  options.reduction.crop = Region{x0, y0, side, side};
  auto cropped = open_image(InputFile::open(path), options);
  const Mapping square = analyse(*cropped, {});
  EXPECT_TRUE(has_warning(square, "--view"));
  options.view = "-vta -vh 180 -vv 180";
  auto fisheye = open_image(InputFile::open(path), options);
  const Mapping circle = analyse(*fisheye, {});
  EXPECT_FALSE(has_warning(circle, "--view"));
  EXPECT_EQ(circle.luminance.pixels, count);
  // The weights above are Radiance's rounded ones; the library derives its
  // own from the primaries.
  EXPECT_NEAR(circle.lwa, circle_mean, 2e-3 * circle_mean);
  // The square's corners (about 21% of it) are black, so the mean there is
  // about pi / 4 of the circle's.
  EXPECT_LT(square.lwa, 0.8 * circle.lwa);
}

}  // namespace
}  // namespace wardtone
