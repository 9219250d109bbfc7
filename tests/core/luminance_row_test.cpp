// SPDX-License-Identifier: MIT
// A row's luminance through the AVX2 kernel against the scalar expression,
// bit for bit (NaNs' signs and payloads too), for every row length's tail
// and values that are not finite, beyond float range once weighted, or
// subnormal.
#include "../../src/core/luminance_row.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace wardtone {
namespace {

double scalar_luminance(const Vec3& w, const float* p) {
  return w[0] * static_cast<double>(p[0]) + w[1] * static_cast<double>(p[1]) + w[2] * static_cast<double>(p[2]);
}

TEST(RowLuminance, EveryPathGivesTheScalarBits) {
  const Vec3 weights{0.2126 * 179.0, 0.7152 * 179.0, 0.0722 * 179.0};
  const float specials[] = {0.0f,
                            -0.0f,
                            -1.5f,
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::max(),
                            std::numeric_limits<float>::denorm_min(),
                            1e-30f};
  std::mt19937 random(25);
  std::lognormal_distribution<float> value(0.0f, 4.0f);
  std::uniform_int_distribution<int> pick(0, 99);
  int mismatches = 0;
  for (std::size_t pixels = 0; pixels < 70; ++pixels) {
    std::vector<float> row(3 * pixels);
    for (float& v : row) v = pick(random) < 10 ? specials[random() % std::size(specials)] : value(random);
    std::vector<double> luminance(pixels, -7.0);
    detail::row_luminance(row, weights, luminance);
    for (std::size_t x = 0; x < pixels; ++x) {
      const double expected = scalar_luminance(weights, &row[3 * x]);
      if (std::bit_cast<std::uint64_t>(luminance[x]) != std::bit_cast<std::uint64_t>(expected) && ++mismatches <= 10)
        ADD_FAILURE() << pixels << " pixels, pixel " << x << ": " << luminance[x] << " != " << expected;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(RowLuminance, TheKernelWritesOnlyItsPixels) {
  if (!detail::luminance_kernel_available()) GTEST_SKIP() << "no AVX2 on this CPU";
  const std::vector<float> row(3 * 8, 2.0f);
  std::vector<double> luminance(9, -1.0);
  detail::row_luminance_avx2(row.data(), Vec3{1.0, 2.0, 3.0}, luminance.data(), 8);
  for (std::size_t x = 0; x < 8; ++x) EXPECT_EQ(luminance[x], 12.0);
  EXPECT_EQ(luminance[8], -1.0);
}

}  // namespace
}  // namespace wardtone
