// SPDX-License-Identifier: MIT
// Mapping a buffer already in memory: the public reader and writer.
#include <gtest/gtest.h>

#include <vector>

#include "wardtone/core/display.hpp"
#include "wardtone/formats/memory_image.hpp"
#include "wardtone/pipeline/tone_map.hpp"

namespace wardtone {
namespace {

ImageInfo in_candelas(std::int64_t width, std::int64_t height) {
  ImageInfo info;
  info.width = width;
  info.height = height;
  info.format = "memory";
  info.primaries = srgb_primaries;
  return info;
}

TEST(MemoryImage, MapsABufferInAFewLines) {
  const std::vector<float> pixels{10.f, 10.f, 10.f, 100.f, 50.f, 20.f, 0.f, 0.f, 0.f, 1000.f, 1000.f, 1000.f};
  MemoryImageReader reader(in_candelas(2, 2), std::span<const float>(pixels));
  const Mapping mapping = analyse(reader, {});
  MemoryImageWriter codes(SampleType::uint8, 2, 2);
  render(reader, mapping, codes);
  EXPECT_TRUE(codes.finished());
  EXPECT_EQ(reader.passes_started(), 2);  // the mean needs one pass, the rendering another
  ASSERT_EQ(codes.bytes().size(), 12u);

  // The library's own pieces, by hand: mean Lwa, Ward's n, the sRGB codes.
  const double lwa = (10.0 + (0.2126 * 100 + 0.7152 * 50 + 0.0722 * 20) + 0.0 + 1000.0) / 4.0;
  EXPECT_NEAR(mapping.lwa, lwa, 1e-3);
  const DisplayMapper by_hand(mapping.to_display, DisplayEncoding{});
  std::vector<std::uint8_t> expected(12);
  by_hand.map_row(pixels, expected);
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(codes.sample(i), expected[i]) << i;
  EXPECT_EQ(codes.sample(11), 255.0);  // 1000 cd/m² clips
  EXPECT_EQ(codes.sample(6), 0.0);
}

TEST(MemoryImage, KeepsAVectorAndRestartsForEveryPass) {
  MemoryImageReader reader(in_candelas(3, 1), std::vector<float>(9, 5.0f));
  std::vector<float> row(9);
  reader.read_row(row);
  EXPECT_EQ(row[8], 5.0f);
  EXPECT_THROW(reader.read_row(row), std::logic_error);
  reader.restart();
  EXPECT_NO_THROW(reader.read_row(row));
  MemoryImageReader moved = std::move(reader);
  moved.restart();
  moved.read_row(row);
  EXPECT_EQ(row[0], 5.0f);
}

TEST(MemoryImage, RefusesBuffersOfTheWrongSize) {
  EXPECT_THROW(MemoryImageReader(in_candelas(2, 2), std::vector<float>(11)), std::invalid_argument);
  EXPECT_THROW(MemoryImageReader(in_candelas(0, 2), std::vector<float>()), std::invalid_argument);
  MemoryImageWriter writer(SampleType::uint16, 2, 1);
  const std::vector<std::uint16_t> row{1, 2, 3, 4, 5, 65535};
  EXPECT_THROW(writer.write_row(std::as_bytes(std::span(row)).first(4)), std::invalid_argument);
  writer.write_row(std::as_bytes(std::span(row)));
  EXPECT_EQ(writer.sample(5), 65535.0);
  EXPECT_THROW(writer.write_row(std::as_bytes(std::span(row))), std::logic_error);
  writer.finish();
  EXPECT_THROW(writer.write_row(std::as_bytes(std::span(row))), std::logic_error);
}

TEST(MemoryImage, FloatWritersGetLinearDisplayValues) {
  const std::vector<float> pixels{50.f, 50.f, 50.f, 500.f, 500.f, 500.f};
  MemoryImageReader reader(in_candelas(2, 1), std::span<const float>(pixels));
  ToneMapSettings settings;
  settings.encoding.transfer.kind = TransferFunction::Kind::linear;
  const Mapping mapping = analyse(reader, settings);
  MemoryImageWriter linear(SampleType::float32, 2, 1);
  const RenderResult result = render(reader, mapping, linear);
  EXPECT_NEAR(linear.sample(0), 50.0 * mapping.n, 1e-6);
  EXPECT_NEAR(linear.sample(3), 500.0 * mapping.n, 1e-5);  // unclipped
  EXPECT_EQ(result.clipped_pixels, linear.sample(3) > 1.0 ? 1 : 0);
}

}  // namespace
}  // namespace wardtone
