// SPDX-License-Identifier: MIT
#include "formats/row_band.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "memory/page_buffer.hpp"

namespace wardtone::formats {
namespace {

using FloatBand = RowBand<std::vector<float>>;
using PageBand = RowBand<memory::PageBuffer<float>>;

constexpr std::size_t float_bytes = sizeof(float);

// A value naming its row and element, exact in binary32.
float value_at(std::int64_t row, std::size_t element) {
  return static_cast<float>(row) * 1000.0f + static_cast<float>(element);
}

template <typename Band>
void decode_rows(Band& band, std::int64_t first, std::int64_t rows, std::size_t row_elements) {
  band.fill(first, rows, [&](std::span<float> out) {
    ASSERT_EQ(out.size(), static_cast<std::size_t>(rows) * row_elements);
    for (std::int64_t r = 0; r < rows; ++r)
      for (std::size_t e = 0; e < row_elements; ++e)
        out[static_cast<std::size_t>(r) * row_elements + e] = value_at(first + r, e);
  });
}

TEST(RowBand, CapacityIsWhatTheBytesHoldClampedToOneRowAndThePicture) {
  const std::size_t row = 6;  // elements
  EXPECT_EQ(FloatBand::for_bytes(0, 10, row).capacity(), 1);
  EXPECT_EQ(FloatBand::for_bytes(row * float_bytes - 1, 10, row).capacity(), 1);
  EXPECT_EQ(FloatBand::for_bytes(row * float_bytes, 10, row).capacity(), 1);
  EXPECT_EQ(FloatBand::for_bytes(4 * row * float_bytes + 3, 10, row).capacity(), 4);
  EXPECT_EQ(FloatBand::for_bytes(10 * row * float_bytes, 10, row).capacity(), 10);
  EXPECT_EQ(FloatBand::for_bytes(std::size_t{1} << 30, 10, row).capacity(), 10);
  // Row bytes are counted in the buffer's elements.
  EXPECT_EQ(RowBand<std::vector<std::uint8_t>>::for_bytes(12, 10, 4).capacity(), 3);

  EXPECT_EQ(FloatBand(-5, 10, row).capacity(), 1);
  EXPECT_EQ(FloatBand(0, 10, row).capacity(), 1);
  EXPECT_EQ(FloatBand(7, 10, row).capacity(), 7);
  EXPECT_EQ(FloatBand(11, 10, row).capacity(), 10);
}

TEST(RowBand, ChunkRowsDropAPartialChunkOnlyFromBandsBetweenAChunkAndThePicture) {
  const std::size_t row = 3;
  const auto bytes = [&](std::size_t rows) { return rows * row * float_bytes; };
  EXPECT_EQ(FloatBand::for_bytes(bytes(23), 100, row, 8).capacity(), 16);
  EXPECT_EQ(FloatBand::for_bytes(bytes(24), 100, row, 8).capacity(), 24);
  EXPECT_EQ(FloatBand::for_bytes(bytes(5), 100, row, 8).capacity(), 5);   // less than a chunk
  EXPECT_EQ(FloatBand::for_bytes(bytes(8), 100, row, 8).capacity(), 8);   // one chunk
  EXPECT_EQ(FloatBand::for_bytes(bytes(30), 20, row, 8).capacity(), 20);  // the whole picture
  EXPECT_EQ(FloatBand::for_bytes(bytes(19), 20, row, 8).capacity(), 16);
  EXPECT_EQ(FloatBand::for_bytes(bytes(23), 100, row, 0).capacity(), 23);  // no chunks
}

TEST(RowBand, HoldsOnlyTheRowsOfItsLastCompleteFill) {
  FloatBand band(4, 20, 2);
  for (std::int64_t y : {-1, 0, 1}) EXPECT_FALSE(band.holds(y)) << y;
  decode_rows(band, 5, 3, 2);
  EXPECT_FALSE(band.holds(4));
  for (std::int64_t y = 5; y < 8; ++y) EXPECT_TRUE(band.holds(y)) << y;
  EXPECT_FALSE(band.holds(8));
  decode_rows(band, 0, 4, 2);
  EXPECT_TRUE(band.holds(0));
  EXPECT_TRUE(band.holds(3));
  EXPECT_FALSE(band.holds(5));
}

TEST(RowBand, AFillThatThrowsLeavesNoValidBand) {
  PageBand band(4, 20, 3);
  decode_rows(band, 0, 4, 3);
  ASSERT_TRUE(band.holds(0));
  EXPECT_THROW(band.fill(4, 4,
                         [](std::span<float> out) {
                           out[0] = 1.0f;
                           throw std::runtime_error("corrupt");
                         }),
               std::runtime_error);
  for (std::int64_t y = 0; y < 8; ++y) EXPECT_FALSE(band.holds(y)) << y;
  // The next fill makes it valid again.
  decode_rows(band, 4, 4, 3);
  EXPECT_TRUE(band.holds(4));
  EXPECT_EQ(band.row(5)[2], value_at(5, 2));
}

// As a reader uses it: each row is taken from the band, filled when the row
// is outside it, so each row is decoded once and every band but the last is
// full.
TEST(RowBand, ServesEveryRowAcrossBandBoundaries) {
  const std::int64_t height = 11;
  const std::size_t row_elements = 5;
  for (std::int64_t capacity = 1; capacity <= height + 1; ++capacity) {
    PageBand band(capacity, height, row_elements);
    int fills = 0;
    for (int pass = 0; pass < 2; ++pass) {
      for (std::int64_t y = 0; y < height; ++y) {
        if (!band.holds(y)) {
          decode_rows(band, y, std::min(band.capacity(), height - y), row_elements);
          ++fills;
        }
        const std::span<const float> row = band.row(y);
        ASSERT_EQ(row.size(), row_elements);
        for (std::size_t e = 0; e < row_elements; ++e) ASSERT_EQ(row[e], value_at(y, e)) << capacity << " " << y;
      }
    }
    const std::int64_t bands = (height + band.capacity() - 1) / band.capacity();
    // A band holding the whole picture serves the second pass as it is.
    EXPECT_EQ(fills, bands == 1 ? 1 : 2 * bands) << capacity;
  }
}

TEST(RowBand, VectorElementsNeverWrittenStayZero) {
  FloatBand band(4, 8, 3);
  for (std::int64_t first : {0, 4}) {
    band.fill(first, 4, [](std::span<float> out) {
      for (std::size_t i = 0; i < out.size(); i += 3) out[i] = 1.0f;
    });
    for (std::int64_t y = first; y < first + 4; ++y) {
      EXPECT_EQ(band.row(y)[1], 0.0f);
      EXPECT_EQ(band.row(y)[2], 0.0f);
    }
  }
}

}  // namespace
}  // namespace wardtone::formats
