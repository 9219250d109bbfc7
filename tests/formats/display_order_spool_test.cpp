// SPDX-License-Identifier: MIT
#include "formats/display_order_spool.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wardtone/core/errors.hpp"

namespace wardtone::formats {
namespace {

constexpr std::int64_t width = 7, height = 5;

// Pixel (x, y) as two bytes, so that a piece put in the wrong place shows.
std::vector<unsigned char> column_piece(std::int64_t x, std::int64_t y, std::int64_t count) {
  std::vector<unsigned char> bytes;
  for (std::int64_t i = 0; i < count; ++i) {
    bytes.push_back(static_cast<unsigned char>(x + i));
    bytes.push_back(static_cast<unsigned char>(100 + y));
  }
  return bytes;
}

// Puts the picture in by blocks of three columns, last block first and rows
// bottom-up, as a transposing reader might, then reads it back in bands.
std::vector<unsigned char> round_trip(std::size_t memory_bytes, bool* in_memory) {
  DisplayOrderSpool spool("pictures/x.hdr", width, height, 2, memory_bytes);
  *in_memory = spool.in_memory();
  for (std::int64_t x0 = 6; x0 >= 0; x0 -= 3) {
    const std::int64_t first = std::max<std::int64_t>(x0 - 2, 0);
    for (std::int64_t y = height - 1; y >= 0; --y) spool.put(first, y, column_piece(first, y, x0 - first + 1));
  }
  std::vector<unsigned char> all(static_cast<std::size_t>(width * height * 2));
  const std::size_t row_bytes = width * 2;
  spool.get(0, std::span(all).first(2 * row_bytes));
  spool.get(2, std::span(all).subspan(2 * row_bytes));
  return all;
}

TEST(DisplayOrderSpool, MemoryAndTemporaryFileHoldTheSamePixelsInDisplayOrder) {
  std::vector<unsigned char> expected;
  for (std::int64_t y = 0; y < height; ++y) {
    const auto row = column_piece(0, y, width);
    expected.insert(expected.end(), row.begin(), row.end());
  }
  bool in_memory = false;
  EXPECT_EQ(round_trip(width * height * 2, &in_memory), expected);
  EXPECT_TRUE(in_memory);
  EXPECT_EQ(round_trip(width * height * 2 - 1, &in_memory), expected);
  EXPECT_FALSE(in_memory);
}

TEST(DisplayOrderSpool, ATemporaryFolderThatIsMissingIsAnIoErrorNamingTheInput) {
  const char* saved = std::getenv("TMPDIR");
  const std::string kept = saved ? saved : "";
  ::setenv("TMPDIR", "/nonexistent/wardtone-test", 1);
  try {
    DisplayOrderSpool spool("pictures/x.hdr", width, height, 2, 0);
    ADD_FAILURE() << "a temporary was made";
  } catch (const IoError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(
                  "pictures/x.hdr: cannot create a temporary file to put the picture in display order: ", 0),
              0u)
        << error.what();
  }
  if (saved)
    ::setenv("TMPDIR", kept.c_str(), 1);
  else
    ::unsetenv("TMPDIR");
}

}  // namespace
}  // namespace wardtone::formats
