// SPDX-License-Identifier: MIT
// --acuity end to end (analyse() then render()): detail finer than the eye
// resolves is blurred where the fovea adapts to dim light, and only there.
#include "pipeline/acuity_filter.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/picture_info.hpp"
#include "wardtone/core/acuity.hpp"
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

// The filter worked out on the whole picture at once: each level's blocks
// averaged from the pixels themselves, read bilinearly between their
// centres and linearly between two levels, the level interpolated between
// the foveal cells (the library's interpolation, which the veil shares).
std::vector<float> whole_picture_filter(const std::vector<float>& pixels, std::int64_t w, std::int64_t h,
                                        const Mapping& mapping) {
  const FovealImage& foveal = *mapping.foveal;
  const double ppd = pixels_per_degree(mapping.view, w, h);
  std::vector<double> cell_levels;
  for (double seen : foveal.seen()) cell_levels.push_back(std::isnan(seen) ? seen : acuity_blur_level(seen, ppd));
  auto block_mean = [&](int level, std::int64_t bx, std::int64_t by, double* out) {
    const std::int64_t size = std::int64_t{1} << level;
    double count = 0.0;
    out[0] = out[1] = out[2] = 0.0;
    for (std::int64_t y = by * size; y < std::min(h, (by + 1) * size); ++y)
      for (std::int64_t x = bx * size; x < std::min(w, (bx + 1) * size); ++x) {
        for (int c = 0; c < 3; ++c) out[c] += pixels[static_cast<std::size_t>(3 * (y * w + x) + c)];
        count += 1.0;
      }
    for (int c = 0; c < 3; ++c) out[c] /= count;
  };
  auto sample = [&](int level, std::int64_t x, std::int64_t y, double* out) {
    if (level == 0) {
      for (int c = 0; c < 3; ++c) out[c] = pixels[static_cast<std::size_t>(3 * (y * w + x) + c)];
      return;
    }
    const double size = static_cast<double>(std::int64_t{1} << level);
    const std::int64_t columns = (w + (std::int64_t{1} << level) - 1) >> level;
    const std::int64_t rows = (h + (std::int64_t{1} << level) - 1) >> level;
    const double u = std::clamp((static_cast<double>(x) + 0.5) / size - 0.5, 0.0, static_cast<double>(columns - 1));
    const double v = std::clamp((static_cast<double>(y) + 0.5) / size - 0.5, 0.0, static_cast<double>(rows - 1));
    const auto i = static_cast<std::int64_t>(u), j = static_cast<std::int64_t>(v);
    const double fu = u - static_cast<double>(i), fv = v - static_cast<double>(j);
    double corner[4][3];
    block_mean(level, i, j, corner[0]);
    block_mean(level, std::min(i + 1, columns - 1), j, corner[1]);
    block_mean(level, i, std::min(j + 1, rows - 1), corner[2]);
    block_mean(level, std::min(i + 1, columns - 1), std::min(j + 1, rows - 1), corner[3]);
    for (int c = 0; c < 3; ++c)
      out[c] =
          (1 - fv) * ((1 - fu) * corner[0][c] + fu * corner[1][c]) + fv * ((1 - fu) * corner[2][c] + fu * corner[3][c]);
  };
  std::vector<float> result(pixels);
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) {
      const double level = std::min(foveal.interpolate(cell_levels, static_cast<double>(x), static_cast<double>(y)),
                                    static_cast<double>(detail::AcuityFilter::max_level));
      if (!(level > 0.0)) continue;
      const int lower = static_cast<int>(level);
      double fine[3], coarse[3];
      sample(lower, x, y, fine);
      if (lower < detail::AcuityFilter::max_level) sample(lower + 1, x, y, coarse);
      for (int c = 0; c < 3; ++c)
        result[static_cast<std::size_t>(3 * (y * w + x) + c)] = static_cast<float>(
            lower < detail::AcuityFilter::max_level ? (1 - (level - lower)) * fine[c] + (level - lower) * coarse[c]
                                                    : fine[c]);
    }
  return result;
}

TEST(Acuity, StripByStripEqualsTheWholePictureWorkedAtOnce) {
  // Sizes about the 64-row strips and the coarsest 64-pixel blocks, read in
  // odd pieces and again after restart(); dim, graded, noisy content, so
  // that every level and every block row tells.
  for (const auto& [w, h] : std::vector<std::pair<std::int64_t, std::int64_t>>{
           {1, 90}, {37, 1}, {37, 63}, {130, 64}, {130, 65}, {97, 200}}) {
    SCOPED_TRACE(fmt::format("{} x {}", w, h));
    std::vector<float> pixels;
    std::uint32_t state = 12345;
    for (std::int64_t y = 0; y < h; ++y)
      for (std::int64_t x = 0; x < w; ++x) {
        state = state * 1664525u + 1013904223u;
        const double noise = 0.5 + static_cast<double>(state >> 8) / 16777216.0;
        const double base = 1e-4 * std::pow(10.0, 2.0 * static_cast<double>(x + y) / static_cast<double>(w + h));
        for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(base * noise * (1.0 + 0.1 * c) / 179.0));
      }
    MemoryImageReader reader(radiance_like_info(w, h), pixels);
    ToneMapSettings s;
    // 200 pixels a degree both ways: at 0.0001 to 0.01 cd/m² (2 to 5 cycles
    // a degree) levels 4 to 6.
    s.gaze.field_of_view = std::make_pair(static_cast<double>(w) / 200.0, static_cast<double>(h) / 200.0);
    s.visibility.acuity = true;
    const Mapping mapping = analyse(reader, s);
    reader.restart();
    const std::vector<float> expected = whole_picture_filter(pixels, w, h, mapping);
    detail::AcuityFilter filter(reader, mapping);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<float> got(pixels.size());
      const std::int64_t piece = pass == 0 ? 7 : h;
      for (std::int64_t y = 0; y < h; y += piece) {
        const std::int64_t rows = std::min(piece, h - y);
        filter.read_rows(
            std::span(got).subspan(static_cast<std::size_t>(3 * y * w), static_cast<std::size_t>(3 * rows * w)));
      }
      std::size_t blurred = 0;
      for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_NEAR(got[i], expected[i], 2e-5 * std::abs(expected[i])) << "sample " << i << " pass " << pass;
        if (got[i] != pixels[i]) ++blurred;
      }
      EXPECT_GT(blurred, got.size() / 2);
      filter.restart();
    }
    std::vector<float> one_more(static_cast<std::size_t>(3 * w));
    for (std::int64_t y = 0; y < h; ++y) filter.read_rows(one_more);
    EXPECT_THROW(filter.read_rows(one_more), std::logic_error);
  }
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
