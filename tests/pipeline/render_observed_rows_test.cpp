// SPDX-License-Identifier: MIT
// What the rendering pass hands its observers: the display's rows (linear
// and codes) only when an observer reads them, the same rows to every
// observer, and the same display image whatever the observers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "wardtone/formats/memory_image.hpp"
#include "wardtone/pipeline/row_observer.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

class RowRecorder final : public RowObserver {
 public:
  explicit RowRecorder(bool reads_codes) : reads_codes_(reads_codes) {}
  void observe(const RenderedRow& row) override {
    luminance.insert(luminance.end(), row.luminance.begin(), row.luminance.end());
    linear_size += row.display_linear.size();
    codes.insert(codes.end(), row.codes.begin(), row.codes.end());
  }
  bool needs_display_codes() const override { return reads_codes_; }
  void finish() override {}

  std::vector<double> luminance;
  std::size_t linear_size = 0;
  std::vector<std::uint16_t> codes;

 private:
  bool reads_codes_ = false;
};

constexpr std::int64_t width = 7, height = 5;

std::vector<float> picture() {
  std::vector<float> pixels;
  for (std::int64_t i = 0; i < width * height; ++i) {
    const auto level = static_cast<float>(std::pow(10.0, -1.0 + 0.15 * static_cast<double>(i)));
    pixels.insert(pixels.end(), {0.8f * level, level, 1.2f * level});
  }
  return pixels;
}

// Renders to 8-bit codes with `observers`; returns the display image.
std::vector<std::byte> render_with(const std::vector<RowObserver*>& observers) {
  ImageInfo info;
  info.width = width;
  info.height = height;
  info.absolute = true;
  const std::vector<float> pixels = picture();
  MemoryImageReader reader(info, pixels);
  const Mapping mapping = analyse(reader, {});
  MemoryImageWriter writer(SampleType::uint8, width, height);
  render(reader, mapping, writer, observers);
  return {writer.bytes().begin(), writer.bytes().end()};
}

TEST(RenderObservedRows, LuminanceAloneLeavesTheDisplayRowsOut) {
  RowRecorder luminance_only(false);
  const std::vector<std::byte> image = render_with({&luminance_only});
  ASSERT_EQ(luminance_only.luminance.size(), static_cast<std::size_t>(width * height));
  EXPECT_GT(*std::min_element(luminance_only.luminance.begin(), luminance_only.luminance.end()), 0.0);
  EXPECT_EQ(luminance_only.linear_size, 0u);
  EXPECT_TRUE(luminance_only.codes.empty());
  EXPECT_EQ(image, render_with({}));
}

TEST(RenderObservedRows, AnObserverOfCodesGetsThemAndTheOthersTheSameLuminance) {
  RowRecorder luminance_only(false), display(true);
  const std::vector<std::byte> image = render_with({&luminance_only, &display});
  EXPECT_EQ(display.linear_size, static_cast<std::size_t>(width * height * 3));
  ASSERT_EQ(display.codes.size(), image.size());
  for (std::size_t i = 0; i < image.size(); ++i)
    ASSERT_EQ(display.codes[i], static_cast<std::uint16_t>(image[i])) << "sample " << i;
  EXPECT_EQ(display.luminance, luminance_only.luminance);
  EXPECT_EQ(image, render_with({}));
}

}  // namespace
}  // namespace wardtone
