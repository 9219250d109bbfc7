// SPDX-License-Identifier: MIT
// The kept HALF picture's conversion to floats against Imath's own, for
// every one of the 65536 halves and at every tail length of the vector loop.
#include "formats/openexr/exr_half.hpp"

#include <Imath/half.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace wardtone::openexr {
namespace {

float imath_float(std::uint16_t bits) {
  Imath::half h;
  h.setBits(bits);
  return static_cast<float>(h);
}

TEST(ExrHalf, EveryHalfConvertsAsImathConvertsIt) {
  std::vector<std::uint16_t> halves(65536);
  for (std::size_t i = 0; i < halves.size(); ++i) halves[i] = static_cast<std::uint16_t>(i);
  std::vector<float> floats(halves.size());
  halves_to_floats(halves.data(), floats.data(), halves.size());
  int nans = 0;
  for (std::size_t i = 0; i < halves.size(); ++i) {
    const float expected = imath_float(halves[i]);
    if (std::isnan(expected)) {
      ++nans;
      ASSERT_TRUE(std::isnan(floats[i])) << "half 0x" << std::hex << i;
      continue;
    }
    // Bit for bit: signed zeros and denormals included.
    ASSERT_EQ(std::bit_cast<std::uint32_t>(floats[i]), std::bit_cast<std::uint32_t>(expected))
        << "half 0x" << std::hex << i;
  }
  EXPECT_EQ(nans, 2 * 1023);
}

TEST(ExrHalf, EveryTailLengthIsConverted) {
  for (std::size_t count = 0; count <= 19; ++count) {
    std::vector<std::uint16_t> halves(count);
    for (std::size_t i = 0; i < count; ++i) halves[i] = static_cast<std::uint16_t>(0x3c00 + 37 * i);  // 1.0 and up
    std::vector<float> floats(count + 1, -7.0f);
    halves_to_floats(halves.data(), floats.data(), count);
    for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(floats[i], imath_float(halves[i])) << count << " " << i;
    EXPECT_EQ(floats[count], -7.0f) << "wrote past the end at " << count;
  }
}

}  // namespace
}  // namespace wardtone::openexr
