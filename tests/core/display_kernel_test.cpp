// SPDX-License-Identifier: MIT
// The AVX2 and AVX-512 mapping kernels against the scalar mapping, code for
// code.
#include "../../src/core/display_kernel.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "support/display_curves.hpp"
#include "wardtone/core/display.hpp"

namespace wardtone {
namespace {

using test::gamma18;
using test::gamma22;
using test::identity;
using test::inf_f;
using test::linear;
using test::nan_f;
using test::srgb;

TEST(DisplayQuantiserBuckets, EightBitCurvesHaveTheVectorKernelsTableAndSixteenBitOnesDoNot) {
  for (const TransferFunction& transfer : {srgb, gamma22, gamma18, linear}) {
    EXPECT_NE(DisplayQuantiser(transfer, 8).table().single_boundary_buckets, nullptr) << transfer.name();
    EXPECT_EQ(DisplayQuantiser(transfer, 16).table().single_boundary_buckets, nullptr) << transfer.name();
  }
  // Codes so dense near 1 that buckets there hold two boundaries.
  EXPECT_EQ(DisplayQuantiser(TransferFunction{TransferFunction::Kind::gamma, 0.25}, 8).table().single_boundary_buckets,
            nullptr);
}

class VectorQuantiser : public ::testing::TestWithParam<TransferFunction> {
 protected:
  void SetUp() override {
    if (!detail::avx2_kernel_available()) GTEST_SKIP() << "this CPU has no AVX2";
  }
};

TEST_P(VectorQuantiser, MatchesTheScalarSearchAtEveryBoundaryAndEdge) {
  const DisplayQuantiser quantiser(GetParam(), 8);
  const DisplayQuantiser::Table table = quantiser.table();
  ASSERT_NE(table.single_boundary_buckets, nullptr);

  std::vector<double> values;
  auto around = [&](double v, int ulps) {
    for (int i = 0; i < ulps; ++i) v = std::nextafter(v, -1.0);
    for (int i = 0; i <= 2 * ulps; ++i, v = std::nextafter(v, 2.0))
      if (v >= 0.0 && v <= 1.0) values.push_back(v);
  };
  for (std::uint32_t q = 0; q < table.max_code; ++q) around(table.code_starts[q], 3);
  // Every bucket's lower edge, where the high bits the table leaves out change.
  for (std::uint64_t index = table.bucket_base; index <= std::bit_cast<std::uint64_t>(1.0) >> table.bucket_shift;
       ++index)
    around(std::bit_cast<double>(index << table.bucket_shift), 1);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> exponent(-40.0, 0.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 100000; ++i) {
    values.push_back(std::exp2(exponent(random)));
    values.push_back(unit(random));
  }
  for (double v : {0.0, 1.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min()})
    values.push_back(v);

  std::vector<std::uint32_t> codes(values.size());
  detail::clipped_codes_avx2(table, values.data(), codes.data(), values.size());
  int mismatches = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (codes[i] != table.clipped_code(values[i]) && ++mismatches <= 10)
      ADD_FAILURE() << std::hexfloat << values[i] << ": " << codes[i] << " != " << table.clipped_code(values[i]);
  }
  EXPECT_EQ(mismatches, 0) << "of " << values.size();
}

INSTANTIATE_TEST_SUITE_P(EightBitCurves, VectorQuantiser, ::testing::Values(srgb, gamma22, gamma18, linear),
                         [](const ::testing::TestParamInfo<TransferFunction>& curve) {
                           std::string name = curve.param.name();
                           for (char& c : name)
                             if (c == '=' || c == '.') c = '_';
                           return name;
                         });

struct KernelCase {
  ClipMode clip;
  Mat3 matrix;
  std::string name;
  TransferFunction transfer = srgb;
  int bits = 8;
};

void PrintTo(const KernelCase& kernel_case, std::ostream* os) { *os << kernel_case.name; }

class VectorMapping : public ::testing::TestWithParam<KernelCase> {
 protected:
  void SetUp() override {
    if (!detail::avx2_kernel_available()) GTEST_SKIP() << "this CPU has no AVX2";
  }
};

using MappingKernel = std::int64_t (*)(const detail::MappingSettings&, const float*, std::uint8_t*, std::size_t);

// Rows of every length up to 41 (all the tails of groups of four and of
// eight), from values that clip, vanish, are not finite or sit on code
// boundaries, in every lane.
void expect_scalar_codes_and_counts(const KernelCase& kernel, MappingKernel vector_kernel) {
  const DisplayQuantiser quantiser(kernel.transfer, kernel.bits);
  ASSERT_NE(quantiser.table().single_boundary_buckets, nullptr);
  // sRGB's luminance weights, which desaturation needs and the others ignore.
  const detail::MappingSettings settings{kernel.matrix, quantiser.table(), kernel.clip, nullptr,
                                         luminance_weights(srgb_primaries).value()};

  const std::vector<float> specials{0.0f, -0.0f, 1.0f, 0.5f, -1.0f, nan_f, inf_f, -inf_f,
                                    std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::max(),
                                    std::nextafter(1.0f, 0.0f), std::nextafter(1.0f, 2.0f), 0.0031308f, 1e-30f};
  std::mt19937 random(11);
  std::uniform_real_distribution<float> exponent(-30.0f, 4.0f);
  std::uniform_int_distribution<int> pick(0, 9);
  auto sample = [&]() -> float {
    const int choice = pick(random);
    if (choice == 0) return specials[random() % specials.size()];
    if (choice == 1) return static_cast<float>(quantiser.table().code_starts[random() % quantiser.max_code()]);
    const float magnitude = std::exp2(exponent(random));
    return choice == 2 ? -magnitude : magnitude;
  };

  int mismatches = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t pixels = static_cast<std::size_t>(trial % 42);
    std::vector<float> row(3 * pixels);
    // Mostly ordinary rows, so that whole groups take the vector path.
    const bool unusual = trial % 3 == 0;
    for (float& v : row) v = unusual ? sample() : std::exp2(exponent(random));
    std::vector<std::uint8_t> vector_codes(row.size(), 0xAB), scalar_codes(row.size(), 0xCD);
    const std::int64_t vector_clipped = vector_kernel(settings, row.data(), vector_codes.data(), pixels);
    std::int64_t scalar_clipped = 0;
    for (std::size_t p = 0; p < pixels; ++p)
      scalar_clipped += detail::map_pixel<false>(settings, nullptr, &row[3 * p], &scalar_codes[3 * p]);
    EXPECT_EQ(vector_clipped, scalar_clipped) << "trial " << trial;
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (vector_codes[i] != scalar_codes[i] && ++mismatches <= 10)
        ADD_FAILURE() << "trial " << trial << " sample " << i << " (" << row[i] << "): " << int{vector_codes[i]}
                      << " != " << int{scalar_codes[i]};
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST_P(VectorMapping, Avx2EqualsTheScalarMappingCodeForCodeAndCountForCount) {
  expect_scalar_codes_and_counts(GetParam(), detail::map_pixels_avx2);
}

TEST_P(VectorMapping, Avx512EqualsTheScalarMappingCodeForCodeAndCountForCount) {
  if (!detail::avx512_kernel_available()) GTEST_SKIP() << "this CPU has no AVX-512";
  expect_scalar_codes_and_counts(GetParam(), detail::map_pixels_avx512);
}

// A Radiance-to-sRGB matrix times a scale: every channel from every input.
const Mat3 mixing{{{0.0121, -0.0020, -0.0003}, {-0.0011, 0.0108, 0.0002}, {0.0001, -0.0004, 0.0104}}};
// Zero weights: an infinite input must not turn the channels it takes no part in into NaN.
const Mat3 sparse{{{2.0, 0.0, 0.0}, {0.0, 0.0, 1.5}, {0.5, 0.5, 0.0}}};

INSTANTIATE_TEST_SUITE_P(ClipModesAndMatrices, VectorMapping,
                         ::testing::Values(KernelCase{ClipMode::channel, identity, "channel_identity"},
                                           KernelCase{ClipMode::channel, mixing, "channel_mixing"},
                                           KernelCase{ClipMode::channel, sparse, "channel_sparse"},
                                           KernelCase{ClipMode::hue, identity, "hue_identity"},
                                           KernelCase{ClipMode::hue, mixing, "hue_mixing"},
                                           KernelCase{ClipMode::hue, sparse, "hue_sparse"},
                                           KernelCase{ClipMode::desaturate, identity, "desaturate_identity"},
                                           KernelCase{ClipMode::desaturate, mixing, "desaturate_mixing"},
                                           KernelCase{ClipMode::desaturate, sparse, "desaturate_sparse"},
                                           KernelCase{ClipMode::channel, mixing, "channel_mixing_gamma22", gamma22},
                                           KernelCase{ClipMode::hue, mixing, "hue_mixing_linear", linear},
                                           KernelCase{ClipMode::channel, mixing, "channel_mixing_srgb5", srgb, 5},
                                           KernelCase{ClipMode::channel, identity, "channel_identity_gamma18_1", gamma18, 1}),
                         [](const ::testing::TestParamInfo<KernelCase>& kernel_case) { return kernel_case.param.name; });

}  // namespace
}  // namespace wardtone
