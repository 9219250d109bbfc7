// SPDX-License-Identifier: MIT
#include "wardtone/pipeline/block_statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

#include "support/picture_info.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/core/ward.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

using testing::radiance_like_info;

constexpr std::int64_t width = 37, height = 23;

// Luminances over six decades with a few light sources, so that the sums'
// rounding depends on the order of addition.
std::vector<float> picture_pixels() {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> decade(-2.0, 4.0);
  std::vector<float> pixels;
  for (std::int64_t i = 0; i < width * height; ++i) {
    const double luminance = i % 97 == 0 ? 2e6 : std::pow(10.0, decade(random));
    for (int c = 0; c < 3; ++c) pixels.push_back(static_cast<float>(luminance * (0.8 + 0.2 * c) / 179.0));
  }
  return pixels;
}

std::span<const float> block_of(const std::vector<float>& pixels, std::vector<float>& out, std::int64_t x,
                                std::int64_t y, std::int64_t w, std::int64_t h) {
  out.clear();
  for (std::int64_t r = y; r < y + h; ++r)
    for (std::int64_t c = x; c < x + w; ++c)
      for (int k = 0; k < 3; ++k) out.push_back(pixels[static_cast<std::size_t>((r * width + c) * 3 + k)]);
  return out;
}

// The statistics of bands of `rows` rows, or of blocks `columns` wide, merged
// in the order given.
BlockStatistics gathered(const ToneMapSettings& settings, std::int64_t rows, std::int64_t columns, bool reverse) {
  const std::vector<float> pixels = picture_pixels();
  std::vector<BlockStatistics> parts;
  std::vector<float> block;
  for (std::int64_t y = 0; y < height; y += rows)
    for (std::int64_t x = 0; x < width; x += columns) {
      const std::int64_t h = std::min(rows, height - y), w = std::min(columns, width - x);
      parts.emplace_back(radiance_like_info(width, height), settings);
      parts.back().add_block(x, y, w, block_of(pixels, block, x, y, w, h));
    }
  if (reverse) std::reverse(parts.begin(), parts.end());
  BlockStatistics total(radiance_like_info(width, height), settings);
  for (const BlockStatistics& part : parts) total.merge(part);
  return total;
}

Mapping whole(const ToneMapSettings& settings) {
  MemoryImageReader reader(radiance_like_info(width, height), picture_pixels());
  return analyse(reader, settings);
}

void expect_same_bits(const Mapping& a, const Mapping& b) {
  EXPECT_EQ(a.lwa, b.lwa);
  EXPECT_EQ(a.m, b.m);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.luminance.pixels, b.luminance.pixels);
  EXPECT_EQ(a.luminance.mean, b.luminance.mean);
  EXPECT_EQ(a.luminance.logmean, b.luminance.logmean);
  EXPECT_EQ(a.luminance.half_sum_pixel_fraction, b.luminance.half_sum_pixel_fraction);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(a.to_display[i][j], b.to_display[i][j]);
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(a.description(), b.description());
}

TEST(BlockStatistics, WholeRowBlocksGiveAnalysesMappingBitForBit) {
  ToneMapSettings settings;
  const Mapping expected = whole(settings);
  // The mean, recomputed here in long double: Ward's factor of it.
  long double sum = 0.0L;
  const std::vector<float> pixels = picture_pixels();
  const Vec3 weights = absolute_luminance_weights(expected.info);
  for (std::size_t i = 0; i < pixels.size(); i += 3)
    sum += weights[0] * pixels[i] + weights[1] * pixels[i + 1] + weights[2] * pixels[i + 2];
  const double mean = static_cast<double>(sum / (width * height));
  for (std::int64_t rows : {1, 4, 23}) {
    for (bool reverse : {false, true}) {
      const Mapping mapping = gathered(settings, rows, width, reverse).mapping();
      expect_same_bits(mapping, expected);
      EXPECT_NEAR(mapping.lwa, mean, 1e-9 * mean);
      EXPECT_DOUBLE_EQ(mapping.m, ward_multiplier(mean, 50.0));
    }
  }
}

TEST(BlockStatistics, AnyGroupingOfTheSameBlocksGivesTheSameBits) {
  ToneMapSettings settings;
  settings.adaptation.kind = AdaptationKind::logmean;
  const Mapping forward = gathered(settings, 5, 8, false).mapping();
  const Mapping backward = gathered(settings, 5, 8, true).mapping();
  expect_same_bits(forward, backward);
  // Split rows add up in another order than analyse()'s, so only close.
  const Mapping expected = whole(settings);
  EXPECT_NEAR(forward.lwa, expected.lwa, 1e-12 * expected.lwa);
}

TEST(BlockStatistics, RegionExclusionAndScaleMatchAnalyse) {
  ToneMapSettings settings;
  settings.adaptation.region = Region{3, 2, 20, 15};
  settings.adaptation.exclude_above = 1e5;
  settings.scale = 2.5;
  settings.ldmax = 250.0;
  expect_same_bits(gathered(settings, 3, width, true).mapping(), whole(settings));
}

TEST(BlockStatistics, BytesRebuildTheSameStatistics) {
  ToneMapSettings settings;
  const BlockStatistics original = gathered(settings, 6, 10, false);
  const std::vector<std::uint8_t> bytes = original.to_bytes();
  const BlockStatistics rebuilt = BlockStatistics::from_bytes(radiance_like_info(width, height), settings, bytes);
  EXPECT_EQ(rebuilt.pixels(), width * height);
  expect_same_bits(rebuilt.mapping(), original.mapping());
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.end() - 3);
  EXPECT_THROW(BlockStatistics::from_bytes(radiance_like_info(width, height), settings, cut), std::invalid_argument);
  EXPECT_THROW(LuminanceStatistics::from_bytes({}, width, height, std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8}),
               std::invalid_argument);
}

TEST(BlockStatistics, RefusesOverlapsGapsAndBlocksOutside) {
  ToneMapSettings settings;
  std::vector<float> row(static_cast<std::size_t>(width) * 3, 0.1f);
  BlockStatistics a(radiance_like_info(width, height), settings);
  a.add_block(0, 0, width, row);
  EXPECT_THROW(a.add_block(0, 0, width, row), std::invalid_argument);
  EXPECT_THROW(a.add_block(1, height, width - 1, std::span(row).first(static_cast<std::size_t>(width - 1) * 3)),
               std::invalid_argument);
  EXPECT_THROW(a.add_block(0, 1, width, std::span(row).first(5)), std::invalid_argument);
  BlockStatistics b(radiance_like_info(width, height), settings);
  b.add_block(0, 0, width, row);
  EXPECT_THROW(a.merge(b), std::invalid_argument);
  EXPECT_THROW((void)a.mapping(), std::logic_error);
  BlockStatistics other_size(radiance_like_info(width + 1, height), settings);
  EXPECT_THROW(a.merge(other_size), std::invalid_argument);
}

TEST(BlockStatistics, TheMedianTakesASecondPassOverTheSameBlocks) {
  ToneMapSettings settings;
  settings.adaptation.kind = AdaptationKind::median;
  settings.adaptation.region = Region{2, 1, 30, 20};
  const BlockStatistics first = gathered(settings, 5, 8, true);
  EXPECT_TRUE(first.needs_second_pass());
  EXPECT_THROW((void)first.mapping(), std::logic_error);
  // Each block's second pass on a copy of the merged first pass, as workers
  // would; they travel as bytes and merge in another order.
  const std::vector<float> pixels = picture_pixels();
  std::vector<float> block;
  std::vector<BlockStatistics> parts;
  for (std::int64_t y = 0; y < height; y += 5)
    for (std::int64_t x = 0; x < width; x += 8) {
      BlockStatistics part = first.second_pass();
      const std::int64_t h = std::min<std::int64_t>(5, height - y), w = std::min<std::int64_t>(8, width - x);
      part.add_block(x, y, w, block_of(pixels, block, x, y, w, h));
      parts.push_back(BlockStatistics::from_bytes(radiance_like_info(width, height), settings, part.to_bytes()));
    }
  BlockStatistics second = first.second_pass();
  for (auto part = parts.rbegin(); part != parts.rend(); ++part) second.merge(*part);
  const Mapping mapping = second.mapping();
  const Mapping expected = whole(settings);
  ASSERT_TRUE(mapping.luminance.median && expected.luminance.median);
  EXPECT_EQ(*mapping.luminance.median, *expected.luminance.median);
  EXPECT_EQ(mapping.lwa, expected.lwa);
  EXPECT_EQ(mapping.n, expected.n);
  // The median of the region's luminances, computed here.
  const Vec3 weights = absolute_luminance_weights(expected.info);
  std::vector<float> region;
  for (std::int64_t y = 1; y < 21; ++y)
    for (std::int64_t x = 2; x < 32; ++x) {
      const auto i = static_cast<std::size_t>((y * width + x) * 3);
      region.push_back(static_cast<float>(weights[0] * pixels[i] + weights[1] * pixels[i + 1] +
                                          weights[2] * pixels[i + 2]));
    }
  std::sort(region.begin(), region.end());
  EXPECT_EQ(mapping.lwa, 0.5 * (static_cast<double>(region[299]) + static_cast<double>(region[300])));
  EXPECT_THROW(second.merge(first), std::invalid_argument);
  EXPECT_THROW((void)BlockStatistics(first).mapping(), std::logic_error);
}

TEST(BlockStatistics, RefusesWhatNeedsTheWholePicture) {
  ToneMapSettings calibrated;
  calibrated.calibration = Calibration{Region{0, 0, 4, 4}, 100.0};
  EXPECT_THROW(BlockStatistics(radiance_like_info(width, height), calibrated), Unsupported);
  ToneMapSettings ferwerda;
  ferwerda.method = "ferwerda";
  EXPECT_THROW(BlockStatistics(radiance_like_info(width, height), ferwerda), Unsupported);
  ToneMapSettings outside;
  outside.adaptation.region = Region{30, 0, 20, 5};
  EXPECT_THROW(BlockStatistics(radiance_like_info(width, height), outside), InvalidSetting);
}

}  // namespace
}  // namespace wardtone
