// SPDX-License-Identifier: MIT
#include "wardtone/core/display.hpp"

#include "core/display_quantiser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <random>
#include <stdexcept>
#include <vector>

#include "support/display_curves.hpp"

namespace wardtone {
namespace {

using test::gamma18;
using test::gamma22;
using test::identity;
using test::inf;
using test::inf_f;
using test::linear;
using test::nan;
using test::nan_f;
using test::srgb;

// The definition the mapper must reproduce, written out independently.
std::uint32_t reference_code(const TransferFunction& transfer, int bits, double v) {
  double max_code = std::ldexp(1.0, bits) - 1.0;
  return static_cast<std::uint32_t>(std::lround(transfer.encode(v) * max_code));
}

TEST(DisplayTransfer, SrgbKnownPoints) {
  EXPECT_EQ(srgb.encode(0.0), 0.0);
  EXPECT_NEAR(srgb.encode(1.0), 1.0, 1e-15);
  EXPECT_NEAR(srgb.encode(0.5), 0.735357, 1e-6);
  EXPECT_NEAR(srgb.encode(0.18), 0.461356, 1e-6);
  // The linear toe.
  EXPECT_DOUBLE_EQ(srgb.encode(0.001), 0.01292);
  EXPECT_DOUBLE_EQ(srgb.decode(0.01292), 0.001);
}

TEST(DisplayTransfer, SrgbIsContinuousAtTheBreakpoints) {
  double below = std::nextafter(0.0031308, 0.0);
  double above = std::nextafter(0.0031308, 1.0);
  EXPECT_NEAR(srgb.encode(below), 0.0404499, 1e-7);
  EXPECT_NEAR(srgb.encode(above), srgb.encode(below), 1e-7);
  // The standard's rounded decode breakpoint (0.04045, not 12.92 * 0.0031308)
  // leaves a step of about 2.3e-9 there; far below any code's width.
  EXPECT_NEAR(srgb.decode(std::nextafter(0.04045, 1.0)), srgb.decode(std::nextafter(0.04045, 0.0)), 3e-9);
}

TEST(DisplayTransfer, DecodeInvertsEncode) {
  for (const TransferFunction& transfer : {srgb, gamma22, gamma18, linear}) {
    for (int i = 0; i <= 1000; ++i) {
      double v = i / 1000.0;
      EXPECT_NEAR(transfer.decode(transfer.encode(v)), v, 1e-13) << transfer.name() << " at " << v;
      EXPECT_NEAR(transfer.encode(transfer.decode(v)), v, 1e-13) << transfer.name() << " at " << v;
    }
  }
}

TEST(DisplayTransfer, GammaAndLinear) {
  EXPECT_NEAR(gamma22.encode(0.5), 0.7297400528, 1e-10);
  EXPECT_NEAR(gamma22.decode(0.5), 0.2176376408, 1e-10);
  EXPECT_NEAR(gamma18.encode(0.18), std::exp(std::log(0.18) / 1.8), 1e-15);
  EXPECT_EQ(gamma22.encode(0.0), 0.0);
  EXPECT_EQ(gamma22.encode(1.0), 1.0);
  EXPECT_EQ(linear.encode(0.3), 0.3);
  EXPECT_EQ(linear.decode(0.3), 0.3);
}

TEST(DisplayTransfer, Names) {
  EXPECT_EQ(srgb.name(), "srgb");
  EXPECT_EQ(gamma22.name(), "gamma=2.2");
  EXPECT_EQ(gamma18.name(), "gamma=1.8");
  EXPECT_EQ((TransferFunction{TransferFunction::Kind::gamma, 2.0}).name(), "gamma=2");
  EXPECT_EQ((TransferFunction{TransferFunction::Kind::gamma, 0.1 + 0.2}).name(), "gamma=0.30000000000000004");
  EXPECT_EQ(linear.name(), "linear");
}

struct QuantiserCase {
  TransferFunction transfer;
  int bits;
};

void PrintTo(const QuantiserCase& c, std::ostream* os) { *os << c.transfer.name() << ", " << c.bits << " bits"; }

class DisplayQuantiserExactness : public ::testing::TestWithParam<QuantiserCase> {};

TEST_P(DisplayQuantiserExactness, MatchesTheDirectFormula) {
  // Plain references, not a structured binding: clang before 16 refuses to
  // capture structured bindings in the lambdas below (allowed since C++20).
  const TransferFunction& transfer = GetParam().transfer;
  const int bits = GetParam().bits;
  DisplayQuantiser quantiser(transfer, bits);
  const std::uint32_t max_code = (1u << bits) - 1;
  ASSERT_EQ(quantiser.max_code(), max_code);

  std::int64_t mismatches = 0;
  auto check = [&](double v) {
    std::uint32_t expected = reference_code(transfer, bits, v);
    std::uint32_t actual = quantiser.code(v);
    if (actual != expected && ++mismatches <= 10)
      ADD_FAILURE() << transfer.name() << " " << bits << " bits at " << std::hexfloat << v << std::defaultfloat << ": "
                    << actual << " != " << expected;
  };

  // Every code boundary, found here by stepping ulp by ulp from the inverse
  // curve's estimate, and the doubles on either side of it.
  for (std::uint32_t q = 0; q < max_code; ++q) {
    auto above_q = [&](double v) { return reference_code(transfer, bits, v) > q; };
    double boundary = transfer.decode((q + 0.5) / max_code);
    int steps = 0;
    for (; !above_q(boundary) && steps < 1000; ++steps) boundary = std::nextafter(boundary, 2.0);
    for (; above_q(std::nextafter(boundary, -1.0)) && steps < 1000; ++steps) boundary = std::nextafter(boundary, -1.0);
    ASSERT_LT(steps, 1000) << "no boundary found near code " << q;
    double v = boundary;
    for (int i = 0; i < 2; ++i) v = std::nextafter(v, -1.0);
    for (int i = 0; i < 5; ++i, v = std::nextafter(v, 2.0)) check(v);
  }

  // A million values: half uniform on 0..1, half uniform in log (where power
  // curves put most of their codes).
  std::mt19937_64 random(20240601u + static_cast<unsigned>(bits));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> exponent(-30.0, 0.0);
  for (int i = 0; i < 500000; ++i) {
    check(unit(random));
    check(std::exp2(exponent(random)));
  }
  for (double v : {0.0, 1.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
                   std::nextafter(1.0, 0.0), 0.5, 0.0031308, std::nextafter(0.0031308, 0.0)})
    check(v);
  EXPECT_EQ(mismatches, 0);
}

INSTANTIATE_TEST_SUITE_P(AllCurves, DisplayQuantiserExactness,
                         ::testing::Values(QuantiserCase{srgb, 8}, QuantiserCase{srgb, 16}, QuantiserCase{gamma22, 8},
                                           QuantiserCase{gamma22, 16}, QuantiserCase{gamma18, 8},
                                           QuantiserCase{gamma18, 16}, QuantiserCase{linear, 8},
                                           QuantiserCase{linear, 16}, QuantiserCase{srgb, 10}, QuantiserCase{srgb, 1}),
                         [](const ::testing::TestParamInfo<QuantiserCase>& case_info) {
                           std::string name = case_info.param.transfer.kind == TransferFunction::Kind::srgb ? "srgb"
                                              : case_info.param.transfer.kind == TransferFunction::Kind::linear
                                                  ? "linear"
                                              : case_info.param.transfer.gamma == 2.2 ? "gamma22"
                                                                                      : "gamma18";
                           return name + "_" + std::to_string(case_info.param.bits) + "bits";
                         });

TEST(DisplayQuantiser, ExtremeGammasStayExact) {
  // Steep curves put their first boundaries far below the index's range
  // (2^-680 for gamma 40 at 16 bits) and flat ones near 1.
  for (double gamma : {40.0, 0.05}) {
    for (int bits : {8, 16}) {
      TransferFunction transfer{TransferFunction::Kind::gamma, gamma};
      DisplayQuantiser quantiser(transfer, bits);
      std::mt19937_64 random(7);
      std::uniform_real_distribution<double> exponent(-1000.0, 0.0);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      int mismatches = 0;
      for (int i = 0; i < 100000; ++i) {
        for (double v : {std::exp2(exponent(random)), unit(random)})
          if (quantiser.code(v) != reference_code(transfer, bits, v)) ++mismatches;
      }
      EXPECT_EQ(mismatches, 0) << "gamma " << gamma << ", " << bits << " bits";
    }
  }
}

TEST(DisplayQuantiser, OutOfRangeInputs) {
  DisplayQuantiser quantiser(srgb, 8);
  EXPECT_EQ(quantiser.code(nan), 0u);
  EXPECT_EQ(quantiser.code(-1.0), 0u);
  EXPECT_EQ(quantiser.code(-0.0), 0u);
  EXPECT_EQ(quantiser.code(-inf), 0u);
  EXPECT_EQ(quantiser.code(2.0), 255u);
  EXPECT_EQ(quantiser.code(inf), 255u);
  EXPECT_EQ(quantiser.code(1.0), 255u);
}

TEST(DisplayQuantiser, RejectsUnusableSettings) {
  EXPECT_THROW(DisplayQuantiser(srgb, 0), std::invalid_argument);
  EXPECT_THROW(DisplayQuantiser(srgb, 17), std::invalid_argument);
  for (double gamma : {0.0, -2.2, nan, inf})
    EXPECT_THROW(DisplayQuantiser(TransferFunction{TransferFunction::Kind::gamma, gamma}, 8), std::invalid_argument)
        << gamma;
  // The gamma field is ignored for the other kinds.
  EXPECT_NO_THROW(DisplayQuantiser(TransferFunction{TransferFunction::Kind::srgb, 0.0}, 8));
}

std::vector<std::uint8_t> map8(const DisplayMapper& mapper, const std::vector<float>& in,
                               std::int64_t* clipped = nullptr) {
  std::vector<std::uint8_t> out(in.size());
  std::int64_t count = mapper.map_row(in, out);
  if (clipped != nullptr) *clipped = count;
  return out;
}

std::uint8_t srgb8(double v) { return static_cast<std::uint8_t>(reference_code(srgb, 8, v)); }

TEST(DisplayMapper, ChannelClipClampsEachChannel) {
  DisplayMapper mapper(identity, DisplayEncoding{srgb, 8, ClipMode::channel});
  std::int64_t clipped = -1;
  auto out = map8(mapper, {0.5f, 2.0f, -1.0f, 0.18f, 1.0f, 0.0f}, &clipped);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{srgb8(0.5), 255, 0, srgb8(0.18), 255, 0}));
  EXPECT_EQ(srgb8(0.5), 188);
  EXPECT_EQ(clipped, 1);  // exactly 1.0 is not clipped
}

TEST(DisplayMapper, MatrixIsAppliedInDoublePrecision) {
  // n = 0.01 (Lwa = 50 cd/m²) and a channel mix.
  Mat3 matrix{{{0.01, 0.0, 0.0}, {0.005, 0.005, 0.0}, {0.0, 0.0, 0.02}}};
  DisplayMapper mapper(matrix, DisplayEncoding{linear, 16, ClipMode::channel});
  std::vector<float> in{50.0f, 30.0f, 10.0f};
  std::vector<std::uint16_t> out(3);
  EXPECT_EQ(mapper.map_row(in, out), 0);
  EXPECT_EQ(out, (std::vector<std::uint16_t>{static_cast<std::uint16_t>(std::lround(0.5 * 65535)),
                                             static_cast<std::uint16_t>(std::lround(0.4 * 65535)),
                                             static_cast<std::uint16_t>(std::lround(0.2 * 65535))}));
}

TEST(DisplayMapper, HueClipKeepsChannelRatios) {
  DisplayMapper mapper(identity, DisplayEncoding{srgb, 8, ClipMode::hue});
  std::int64_t clipped = -1;
  auto out = map8(mapper, {2.0f, 1.0f, 0.5f, 4.0f, -1.0f, 2.0f, 0.9f, 0.5f, 0.1f}, &clipped);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{255, srgb8(0.5), srgb8(0.25),  // (2,1,0.5) / 2
                                            255, 0, srgb8(0.5),            // negative to 0 first
                                            srgb8(0.9), srgb8(0.5), srgb8(0.1)}));
  EXPECT_EQ(clipped, 2);
  // The channel mode would have lost the ratios.
  DisplayMapper channel(identity, DisplayEncoding{srgb, 8, ClipMode::channel});
  EXPECT_EQ(map8(channel, {2.0f, 1.0f, 0.5f}), (std::vector<std::uint8_t>{255, 255, srgb8(0.5)}));
}

// One pixel through a mapper with the given matrix.
std::vector<std::uint8_t> map_pixel(const Mat3& matrix, ClipMode clip, Vec3 rgb, std::int64_t* clipped) {
  DisplayMapper mapper(matrix, DisplayEncoding{srgb, 8, clip});
  std::vector<float> in{static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2])};
  return map8(mapper, in, clipped);
}

TEST(DisplayMapper, NonFiniteInputsStayInTheirOwnChannel) {
  // A zero weight takes no part, so 0 x NaN and 0 x Inf do not spread: a
  // NaN channel alone goes black, an infinite one alone to full scale (hue
  // mode divides by the infinite maximum, leaving the finite channels 0).
  const std::uint8_t half = srgb8(0.5);
  for (ClipMode clip : {ClipMode::channel, ClipMode::hue}) {
    DisplayMapper mapper(identity, DisplayEncoding{srgb, 8, clip});
    std::int64_t clipped = -1;
    auto out = map8(mapper, {nan_f, 0.5f, 0.5f, inf_f, 0.5f, 0.5f, -inf_f, 0.5f, 0.5f}, &clipped);
    const std::uint8_t beside_inf = clip == ClipMode::hue ? 0 : half;
    EXPECT_EQ(out, (std::vector<std::uint8_t>{0, half, half, 255, beside_inf, beside_inf, 0, half, half}));
    EXPECT_EQ(clipped, 1);  // +Inf counts, NaN does not
  }
}

// Results that overflow to infinity or cancel to NaN in the matrix, with
// finite values beside them: the clipping rules per channel.
constexpr float huge = 1e30f;                                           // times 1e300 overflows double
const Mat3 overflow_red{{{1e300, 0, 0}, {-1e300, 0, 0}, {0, 0, 1}}};    // (+Inf, -Inf, b)
const Mat3 cancel_red{{{1e300, -1e300, 0}, {0, 0, 1}, {0, 0, 0.5}}};    // (NaN, b, b/2)
const Mat3 overflow_and_bright{{{1e300, 0, 0}, {0, 0, 1}, {0, 0, 4}}};  // (+Inf, b, 4b)
const Mat3 two_overflows{{{1e300, 0, 0}, {1e300, 0, 0}, {0, 0, 1}}};    // (+Inf, +Inf, b)
const Mat3 negative_overflow{{{-1e300, 0, 0}, {0, 1, 0}, {0, 0, 1}}};   // (-Inf, g, b)

TEST(DisplayMapper, NonFiniteResultsInChannelMode) {
  std::int64_t clipped = -1;
  EXPECT_EQ(map_pixel(overflow_red, ClipMode::channel, {huge, 0, 0.5}, &clipped),
            (std::vector<std::uint8_t>{255, 0, srgb8(0.5)}));
  EXPECT_EQ(clipped, 1);
  EXPECT_EQ(map_pixel(cancel_red, ClipMode::channel, {huge, huge, 0.5}, &clipped),
            (std::vector<std::uint8_t>{0, srgb8(0.5), srgb8(0.25)}));
  EXPECT_EQ(clipped, 0);  // NaN is not counted
  EXPECT_EQ(map_pixel(overflow_and_bright, ClipMode::channel, {huge, 0, 0.5}, &clipped),
            (std::vector<std::uint8_t>{255, srgb8(0.5), 255}));
  EXPECT_EQ(clipped, 1);
}

TEST(DisplayMapper, NonFiniteResultsInHueMode) {
  std::int64_t clipped = -1;
  // The infinite channel dominates: the finite ones go to 0.
  EXPECT_EQ(map_pixel(overflow_and_bright, ClipMode::hue, {huge, 0, 0.5}, &clipped),
            (std::vector<std::uint8_t>{255, 0, 0}));
  EXPECT_EQ(clipped, 1);
  EXPECT_EQ(map_pixel(two_overflows, ClipMode::hue, {huge, 0, 0.5}, &clipped),
            (std::vector<std::uint8_t>{255, 255, 0}));
  EXPECT_EQ(clipped, 1);
  // -Inf and NaN go to 0 before the division.
  EXPECT_EQ(map_pixel(negative_overflow, ClipMode::hue, {huge, 4, 1}, &clipped),
            (std::vector<std::uint8_t>{0, 255, srgb8(0.25)}));
  EXPECT_EQ(clipped, 1);
  EXPECT_EQ(map_pixel(cancel_red, ClipMode::hue, {huge, huge, 4}, &clipped),
            (std::vector<std::uint8_t>{0, 255, srgb8(0.5)}));
  EXPECT_EQ(clipped, 1);
  EXPECT_EQ(map_pixel(cancel_red, ClipMode::hue, {huge, huge, 0.5}, &clipped),
            (std::vector<std::uint8_t>{0, srgb8(0.5), srgb8(0.25)}));
  EXPECT_EQ(clipped, 0);
}

TEST(DisplayMapper, SixteenBitCodes) {
  for (ClipMode clip : {ClipMode::channel, ClipMode::hue}) {
    DisplayMapper mapper(identity, DisplayEncoding{srgb, 16, clip});
    std::vector<float> in{0.5f, 0.18f, 1.0f, 0.001f, 0.0f, 0.75f};
    std::vector<std::uint16_t> out(in.size());
    EXPECT_EQ(mapper.map_row(in, out), 0);
    std::vector<std::uint16_t> expected;
    for (float v : in) expected.push_back(static_cast<std::uint16_t>(reference_code(srgb, 16, v)));
    EXPECT_EQ(out, expected);
    EXPECT_EQ(out[2], 65535);
    EXPECT_EQ(out[0], 48192);  // round(0.735357 * 65535)
  }
}

TEST(DisplayMapper, CountsEveryClippedPixelInALongRow) {
  DisplayMapper mapper(identity, DisplayEncoding{gamma22, 8, ClipMode::channel});
  std::vector<float> in;
  int expected = 0;
  for (int i = 0; i < 1000; ++i) {
    float v = static_cast<float>(i) / 500.0f;  // 0 .. 2
    in.insert(in.end(), {0.1f, v, 0.2f});
    if (v > 1.0f) ++expected;
  }
  std::int64_t clipped = 0;
  auto out = map8(mapper, in, &clipped);
  EXPECT_EQ(clipped, expected);
  for (std::size_t i = 0; i < in.size(); ++i)
    ASSERT_EQ(out[i], reference_code(gamma22, 8, std::min(static_cast<double>(in[i]), 1.0))) << i;
}

TEST(DisplayMapper, RejectsMismatchedRows) {
  DisplayMapper mapper8(identity, DisplayEncoding{srgb, 8, ClipMode::channel});
  std::vector<float> in(6, 0.5f);
  std::vector<std::uint8_t> short_out(3);
  EXPECT_THROW(mapper8.map_row(in, short_out), std::invalid_argument);
  std::vector<float> partial(4, 0.5f);
  std::vector<std::uint8_t> partial_out(4);
  EXPECT_THROW(mapper8.map_row(partial, partial_out), std::invalid_argument);

  DisplayMapper mapper16(identity, DisplayEncoding{srgb, 16, ClipMode::channel});
  std::vector<std::uint8_t> narrow(6);
  EXPECT_THROW(mapper16.map_row(in, narrow), std::invalid_argument);
  // 8-bit codes fit a 16-bit row.
  std::vector<std::uint16_t> wide(6);
  EXPECT_NO_THROW(mapper8.map_row(in, wide));
  EXPECT_EQ(wide[0], 188);
}

}  // namespace
}  // namespace wardtone
