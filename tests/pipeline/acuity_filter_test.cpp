// SPDX-License-Identifier: MIT
// --acuity end to end (analyse() then render()): detail finer than the eye
// resolves is blurred where the fovea adapts to dim light, and only there.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "support/picture_info.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

using testing::radiance_like_info;

constexpr std::int64_t width = 512, height = 200;  // 200 rows: four strips, the last partial

// A fine checkerboard, ±50 % about 0.001 cd/m² on the left half and about
// 100 cd/m² on the right.
double checkerboard(std::int64_t x, std::int64_t y) {
  const double base = x < width / 2 ? 0.001 : 100.0;
  return base * ((x + y) % 2 == 0 ? 0.5 : 1.5);
}

MemoryImageReader checkerboard_picture() {
  std::vector<float> pixels;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(checkerboard(x, y) / 179.0));
  return MemoryImageReader(radiance_like_info(width, height), pixels);
}

ToneMapSettings settings(double field_degrees, bool acuity) {
  ToneMapSettings s;
  s.gaze.field_of_view = std::make_pair(field_degrees, std::optional<double>{});
  s.visibility.acuity = acuity;
  return s;
}

// The linear display values (float32 samples) of the first channel.
std::vector<float> display_values(MemoryImageReader& reader, const Mapping& mapping) {
  MemoryImageWriter writer(SampleType::float32, width, height);
  render(reader, mapping, writer);
  reader.restart();
  std::vector<float> values(static_cast<std::size_t>(width * height));
  const std::byte* bytes = writer.bytes().data();
  for (std::size_t i = 0; i < values.size(); ++i) std::memcpy(&values[i], bytes + 12 * i, sizeof(float));
  return values;
}

struct Spread {
  double mean = 0.0, relative_deviation = 0.0;
};

Spread spread(const std::vector<float>& values, std::int64_t x0, std::int64_t x1, std::int64_t y0, std::int64_t y1) {
  double sum = 0.0, squares = 0.0, count = 0.0;
  for (std::int64_t y = y0; y < y1; ++y)
    for (std::int64_t x = x0; x < x1; ++x) {
      const double v = values[static_cast<std::size_t>(y * width + x)];
      sum += v;
      squares += v * v;
      count += 1.0;
    }
  const double mean = sum / count;
  return {mean, std::sqrt(std::max(0.0, squares / count - mean * mean)) / mean};
}

TEST(Acuity, BlursTheDimCheckerboardToItsMeanAndKeepsTheBrightOne) {
  auto reader = checkerboard_picture();
  // 10 degrees across 512 pixels: 51 pixels per degree, so at 0.001 cd/m²
  // (3 cycles per degree) a half cycle spans 8.5 pixels, at 100 under one.
  const Mapping plain = analyse(reader, settings(10.0, false));
  const Mapping blurred = analyse(reader, settings(10.0, true));
  EXPECT_EQ(plain.n, blurred.n);  // the statistics see the picture as it is
  const std::vector<float> before = display_values(reader, plain);
  const std::vector<float> after = display_values(reader, blurred);
  // Away from the boundary (the pyramid reaches 2 blocks of 16 pixels) and
  // from the cells whose level blends the two halves.
  const Spread dim_before = spread(before, 0, 200, 0, height), dim_after = spread(after, 0, 200, 0, height);
  EXPECT_NEAR(dim_before.relative_deviation, 0.5, 1e-3);
  EXPECT_LT(dim_after.relative_deviation, 1e-3);
  EXPECT_NEAR(dim_after.mean, dim_before.mean, 1e-3 * dim_before.mean);
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 320; x < width; ++x)
      ASSERT_EQ(after[static_cast<std::size_t>(y * width + x)], before[static_cast<std::size_t>(y * width + x)])
          << x << "," << y;
}

TEST(Acuity, ChangesNothingWherePixelsAreCoarserThanTheEyeResolves) {
  auto reader = checkerboard_picture();
  // 170 degrees across 512 pixels: 3 pixels per degree, coarser than the
  // 3 cycles per degree of 0.001 cd/m².
  const std::vector<float> before = display_values(reader, analyse(reader, settings(170.0, false)));
  const std::vector<float> after = display_values(reader, analyse(reader, settings(170.0, true)));
  EXPECT_EQ(after, before);
}

TEST(Acuity, TheSameValuesOnOneThreadAndOnSeveral) {
  auto reader = checkerboard_picture();
  const Mapping mapping = analyse(reader, settings(10.0, true));
  const std::vector<float> several = display_values(reader, mapping);
  std::vector<float> one;
  {
    tbb::task_arena single(1);
    single.execute([&] { one = display_values(reader, mapping); });
  }
  EXPECT_EQ(one, several);
}

TEST(Acuity, NeedsTheFovealSamples) {
  auto reader = checkerboard_picture();
  Mapping mapping = analyse(reader, settings(10.0, true));
  mapping.foveal.reset();
  MemoryImageWriter writer(SampleType::uint8, width, height);
  try {
    render(reader, mapping, writer);
    FAIL() << "rendered without foveal samples";
  } catch (const InvalidSetting& error) {
    EXPECT_NE(std::string(error.what()).find("--acuity"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace wardtone
