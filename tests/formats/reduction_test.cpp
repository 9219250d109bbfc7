// SPDX-License-Identifier: MIT
#include "wardtone/formats/reduction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <span>
#include <stdexcept>
#include <vector>

#include "support/picture_info.hpp"
#include "support/radiance_fixture.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/view.hpp"
#include "wardtone/formats/format_table.hpp"
#include "wardtone/formats/memory_image.hpp"

namespace wardtone {
namespace {

using testing::radiance_like_info;

// Channel values 10 y + x, twice that, and 1: every box mean is easy to
// work out by hand.
std::unique_ptr<ImageReader> ramp(std::int64_t width, std::int64_t height, ImageInfo info) {
  info.width = width;
  info.height = height;
  std::vector<float> pixels;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x) {
      const auto value = static_cast<float>(10 * y + x);
      pixels.insert(pixels.end(), {value, 2.0f * value, 1.0f});
    }
  return std::make_unique<MemoryImageReader>(info, std::move(pixels));
}

std::unique_ptr<ImageReader> ramp(std::int64_t width, std::int64_t height) {
  return ramp(width, height, radiance_like_info(width, height));
}

std::vector<float> first_channel(ImageReader& reader) {
  const ImageInfo& info = reader.info();
  std::vector<float> row(static_cast<std::size_t>(info.width) * 3), values;
  for (std::int64_t y = 0; y < info.height; ++y) {
    reader.read_row(row);
    for (std::int64_t x = 0; x < info.width; ++x) {
      const auto i = static_cast<std::size_t>(x) * 3;
      EXPECT_EQ(row[i + 1], 2.0f * row[i]);
      EXPECT_EQ(row[i + 2], 1.0f);
      values.push_back(row[i]);
    }
  }
  return values;
}

TEST(Reduction, DownsampleIsPfiltsBoxFilter) {
  // pfilt -x /2 -y /2 on 5 x 4: round(2.5) = 3 columns, 2 rows. Columns
  // floor(x * 3 / 5): {0, 1}, {2, 3}, {4}; rows floor(y * 2 / 4): {0, 1}, {2, 3}.
  Reduction reduction;
  reduction.downsample = 2;
  auto reader = reduce(ramp(5, 4), reduction);
  ASSERT_EQ(reader->info().width, 3);
  ASSERT_EQ(reader->info().height, 2);
  const std::vector<float> expected{(0 + 1 + 10 + 11) / 4.0f,  (2 + 3 + 12 + 13) / 4.0f,  (4 + 14) / 2.0f,
                                    (20 + 21 + 30 + 31) / 4.0f, (22 + 23 + 32 + 33) / 4.0f, (24 + 34) / 2.0f};
  EXPECT_EQ(first_channel(*reader), expected);
  // A second pass reads the same.
  reader->restart();
  EXPECT_EQ(first_channel(*reader), expected);
  std::vector<float> row(3 * 3);
  EXPECT_THROW(reader->read_row(row), std::logic_error);
}

// Rows are read in order as the reduced rows need them, in bands of about
// 2^18 pixels, and never past the crop.
class CountingReader final : public ImageReader {
 public:
  explicit CountingReader(std::unique_ptr<ImageReader> inner) : inner_(std::move(inner)) {}
  const ImageInfo& info() const override { return inner_->info(); }
  void read_row(std::span<float> row) override {
    inner_->read_row(row);
    ++rows_read;
  }
  void restart() override {
    inner_->restart();
    rows_read = 0;
  }
  std::int64_t rows_read = 0;

 private:
  std::unique_ptr<ImageReader> inner_;
};

TEST(Reduction, StreamsRowByRow) {
  // 2^18 / 2^16 = 4 rows a band.
  const std::int64_t width = std::int64_t{1} << 16;
  auto counting = std::make_unique<CountingReader>(ramp(width, 30));
  CountingReader& input = *counting;
  Reduction reduction;
  reduction.crop = Region{0, 3, width, 24};
  reduction.downsample = 3;  // width / 3 x 8 from rows 3..26
  auto reader = reduce(std::move(counting), reduction);
  std::vector<float> row(static_cast<std::size_t>(reader->info().width) * 3);
  for (std::int64_t r = 0; r < 8; ++r) {
    reader->read_row(row);
    const std::int64_t needed = 3 + 3 * (r + 1);
    EXPECT_GE(input.rows_read, needed);
    EXPECT_LT(input.rows_read, needed + 4);
    EXPECT_LE(input.rows_read, 27);
  }
  EXPECT_EQ(input.rows_read, 27);
  reader->restart();
  EXPECT_EQ(input.rows_read, 0);
}

TEST(Reduction, CropComesFirstThenTheSize) {
  Reduction reduction;
  reduction.crop = Region{1, 1, 4, 3};  // columns 1..4, rows 1..3
  reduction.resize = std::pair<std::int64_t, std::int64_t>{2, 1};
  auto reader = reduce(ramp(6, 5), reduction);
  ASSERT_EQ(reader->info().width, 2);
  ASSERT_EQ(reader->info().height, 1);
  // Columns {1, 2} and {3, 4} over rows 1, 2, 3.
  const std::vector<float> expected{(11 + 12 + 21 + 22 + 31 + 32) / 6.0f, (13 + 14 + 23 + 24 + 33 + 34) / 6.0f};
  EXPECT_EQ(first_channel(*reader), expected);

  Reduction crop_only;
  crop_only.crop = Region{4, 3, 2, 2};
  auto cropped = reduce(ramp(6, 5), crop_only);
  EXPECT_EQ(first_channel(*cropped), (std::vector<float>{34, 35, 44, 45}));
}

TEST(Reduction, PixelAspectFollowsPfiltsRule) {
  // pfilt writes PIXASPECT = x_c / y_r (output over input size, x over y)
  // unless it lies within 2% of 1, and Radiance multiplies PIXASPECT lines.
  ImageInfo info = radiance_like_info(400, 100);
  info.pixel_aspect = 1.5;
  Reduction halve_width;
  halve_width.resize = std::pair<std::int64_t, std::int64_t>{200, 100};
  EXPECT_DOUBLE_EQ(reduced_info(info, halve_width).pixel_aspect, 1.5 * 0.5);
  Reduction halve_height;
  halve_height.resize = std::pair<std::int64_t, std::int64_t>{400, 50};
  EXPECT_DOUBLE_EQ(reduced_info(info, halve_height).pixel_aspect, 1.5 * 2.0);
  // 1001 x 600 / 2: 501 x 300, x_c / y_r = (501 / 1001) / 0.5 = 1.000999: no line.
  Reduction half;
  half.downsample = 2;
  const ImageInfo odd = reduced_info(radiance_like_info(1001, 600), half);
  EXPECT_EQ(odd.width, 501);
  EXPECT_EQ(odd.height, 300);
  EXPECT_EQ(odd.pixel_aspect, 1.0);
  // 100 x 100 to 100 x 98: 1 / 0.98 = 1.0204, past 2%.
  Reduction squash;
  squash.resize = std::pair<std::int64_t, std::int64_t>{100, 98};
  EXPECT_DOUBLE_EQ(reduced_info(radiance_like_info(100, 100), squash).pixel_aspect, 100.0 / 98.0);
}

TEST(Reduction, ExposureAndUnitsStay) {
  ImageInfo info = radiance_like_info(8, 8);
  info.exposure = 2.0;
  info.colorcorr = {1.0, 0.5, 2.0};
  info.to_absolute = {179.0 / 2.0, 179.0, 179.0 / 4.0};
  Reduction reduction;
  reduction.downsample = 4;
  const ImageInfo reduced = reduced_info(info, reduction);
  EXPECT_EQ(reduced.width, 2);
  EXPECT_EQ(reduced.exposure, 2.0);
  EXPECT_EQ(reduced.colorcorr, info.colorcorr);
  EXPECT_EQ(reduced.to_absolute, info.to_absolute);
  EXPECT_TRUE(reduced.absolute);
}

TEST(Reduction, DataWindowKeepsTheBoxesWhollyInside) {
  ImageInfo info = radiance_like_info(10, 10);
  info.data_window = Region{1, 2, 6, 8};  // columns 1..6, rows 2..9
  Reduction reduction;
  reduction.downsample = 2;  // 5 x 5 boxes {0,1}, {2,3}, ...
  const ImageInfo reduced = reduced_info(info, reduction);
  ASSERT_TRUE(reduced.data_window);
  // Columns: boxes {2,3}, {4,5} lie within 1..6; rows: {2,3} .. {8,9}.
  EXPECT_EQ(reduced.data_window->x, 1);
  EXPECT_EQ(reduced.data_window->width, 2);
  EXPECT_EQ(reduced.data_window->y, 1);
  EXPECT_EQ(reduced.data_window->height, 4);
}

TEST(Reduction, ACropNarrowsTheView) {
  ImageInfo info = radiance_like_info(100, 100);
  info.view = "-vp 1 2 3 -vtv -vh 45 -vv 45";
  Reduction reduction;
  reduction.crop = Region{0, 0, 50, 100};
  const ImageInfo reduced = reduced_info(info, reduction);
  // Appended, so that the position stays and the new angles win.
  EXPECT_EQ(reduced.view.rfind("-vp 1 2 3 -vtv -vh 45 -vv 45 -vtv", 0), 0u) << reduced.view;
  const View view = parse_radiance_view(reduced.view, radiance_default_view());
  EXPECT_NEAR(std::tan(view.horizontal_degrees * std::numbers::pi / 360.0), std::tan(22.5 * std::numbers::pi / 180.0) / 2.0, 1e-12);
  EXPECT_NEAR(view.vertical_degrees, 45.0, 1e-12);
  EXPECT_NEAR(view.shift, -0.5, 1e-15);

  // Without a VIEW line there is none to crop.
  Reduction left;
  left.crop = Region{0, 0, 50, 50};
  EXPECT_EQ(reduced_info(radiance_like_info(100, 50), left).view, "");
}

TEST(Reduction, RefusesWhatItCannotDo) {
  const ImageInfo info = radiance_like_info(10, 10);
  auto subject_of = [&](const Reduction& reduction) {
    try {
      (void)reduced_info(info, reduction);
    } catch (const InvalidSetting& error) {
      return error.subject();
    }
    return std::string("no error");
  };
  Reduction outside;
  outside.crop = Region{5, 5, 6, 1};
  EXPECT_EQ(subject_of(outside), "--crop");
  Reduction larger;
  larger.resize = std::pair<std::int64_t, std::int64_t>{11, 10};
  EXPECT_EQ(subject_of(larger), "--resize");
  Reduction nothing_left;
  nothing_left.downsample = 21;  // round(10 / 21) = 0
  EXPECT_EQ(subject_of(nothing_left), "--downsample");
  ImageInfo fisheye = info;
  fisheye.view = "-vta -vh 180 -vv 180";
  Reduction crop;
  crop.crop = Region{0, 0, 5, 5};
  EXPECT_THROW((void)reduced_info(fisheye, crop), InvalidSetting);
  Reduction shrink;
  shrink.downsample = 2;
  EXPECT_EQ(reduced_info(fisheye, shrink).view, fisheye.view);
}

TEST(Reduction, OpenImageReducesAndTheDeclaredViewIsTheReducedPictures) {
  testing::FloatImage image(8, 6);
  for (std::int64_t y = 0; y < 6; ++y)
    for (std::int64_t x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c) image.at(x, y)[c] = static_cast<float>(x + 1);
  testing::RadianceFileOptions file;
  file.header_lines = {"FORMAT=32-bit_rle_rgbe", "VIEW= -vta -vh 180 -vv 180"};
  const std::vector<std::uint8_t> bytes = testing::radiance_file(image, file);
  ReaderOptions options;
  options.reduction.crop = Region{2, 0, 6, 6};
  // The file's fisheye cannot be cropped...
  EXPECT_THROW(open_image(testing::memory_input(bytes), options), InvalidSetting);
  // ... but a declared view describes the cropped picture.
  options.view = "-vta -vh 180 -vv 180";
  options.reduction.downsample = 3;
  auto reader = open_image(testing::memory_input(bytes), options);
  EXPECT_EQ(reader->info().width, 2);
  EXPECT_EQ(reader->info().height, 2);
  EXPECT_EQ(reader->info().view, "-vta -vh 180 -vv 180");
  // Each reduced pixel is the mean of a 3 x 3 box of the decoded file.
  auto whole = open_image(testing::memory_input(bytes));
  const testing::FloatImage decoded = testing::read_all(*whole);
  auto box_mean = [&](std::int64_t x0, std::int64_t y0) {
    double sum = 0.0;
    for (std::int64_t y = y0; y < y0 + 3; ++y)
      for (std::int64_t x = x0; x < x0 + 3; ++x) sum += decoded.at(x, y)[0];
    return static_cast<float>(sum / 9.0);
  };
  std::vector<float> row(6);
  reader->read_row(row);
  EXPECT_EQ(row[0], box_mean(2, 0));
  EXPECT_EQ(row[3], box_mean(5, 0));
  reader->read_row(row);
  EXPECT_EQ(row[0], box_mean(2, 3));
  EXPECT_EQ(row[3], box_mean(5, 3));
}

}  // namespace
}  // namespace wardtone
