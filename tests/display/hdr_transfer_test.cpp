// SPDX-License-Identifier: MIT
// PQ and HLG code values, computed by hand from BT.2100's formulas
// (METHOD.md §9), and the wide-gamut matrices against published values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/display_quantiser.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/display.hpp"

namespace wardtone {
namespace {

TransferFunction pq_for(double peak) {
  TransferFunction transfer;
  transfer.kind = TransferFunction::Kind::pq;
  transfer.peak = peak;
  return transfer;
}

// One pixel of equal channels at `luminance` cd/m² on a display of `peak`,
// through the whole mapper (identity matrix: the input is display-linear).
std::uint16_t code_of(const DisplayEncoding& encoding, double linear) {
  const Mat3 identity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  DisplayMapper mapper(identity, encoding);
  const std::vector<float> in(3, static_cast<float>(linear));
  std::vector<std::uint16_t> out(3);
  mapper.map_row(in, out);
  EXPECT_EQ(out[0], out[1]);
  EXPECT_EQ(out[1], out[2]);
  return out[0];
}

TEST(PqTransfer, TheWorkedSignalsOfMethod9) {
  EXPECT_NEAR(pq_encode(100.0), 0.5081, 5e-5);
  EXPECT_NEAR(pq_encode(1000.0), 0.7518, 5e-5);
  EXPECT_DOUBLE_EQ(pq_encode(10000.0), 1.0);
  // PQ(0) is c1^m2 = 7.3e-7, below half a code at every depth up to 16 bits.
  EXPECT_NEAR(pq_encode(0.0), std::pow(3424.0 / 4096.0, 2523.0 / 4096.0 * 128.0), 1e-15);
  EXPECT_LT(pq_encode(0.0) * 65535.0, 0.5);
  for (double luminance : {0.01, 1.0, 100.0, 4000.0}) EXPECT_NEAR(pq_decode(pq_encode(luminance)), luminance, 1e-9 * luminance);
}

TEST(PqTransfer, TenBitCodesOfTheIssue) {
  // 100 cd/m² -> 520, 1000 -> 769, 10000 -> 1023 on a 10000 cd/m² display.
  DisplayEncoding encoding;
  encoding.transfer = pq_for(10000.0);
  encoding.bits = 10;
  EXPECT_EQ(code_of(encoding, 100.0 / 10000.0), 520);
  EXPECT_EQ(code_of(encoding, 1000.0 / 10000.0), 769);
  EXPECT_EQ(code_of(encoding, 1.0), 1023);
}

TEST(PqTransfer, StoresLuminanceClippedAtThePeakNotDividedByIt) {
  // On a 1000 cd/m² display 100 cd/m² is linear 0.1 and still code 520;
  // anything at or above the peak is the peak's own code, 769, never 1023.
  DisplayEncoding encoding;
  encoding.transfer = pq_for(1000.0);
  encoding.bits = 10;
  EXPECT_EQ(code_of(encoding, 0.1), 520);
  EXPECT_EQ(code_of(encoding, 1.0), 769);
  EXPECT_EQ(code_of(encoding, 5.0), 769);
  EXPECT_EQ(code_of(encoding, 0.0), 0);
}

TEST(PqTransfer, TheQuantiserMatchesTheDirectFormulaAtEveryDepth) {
  for (int bits : {8, 10, 12, 16}) {
    const TransferFunction transfer = pq_for(1000.0);
    const DisplayQuantiser quantiser(transfer, bits);
    const double max_code = std::ldexp(1.0, bits) - 1.0;
    for (int i = 0; i <= 2000; ++i) {
      const double linear = std::pow(i / 2000.0, 3.0);
      const auto expected = static_cast<std::uint32_t>(std::lround(pq_encode(linear * 1000.0) * max_code));
      ASSERT_EQ(quantiser.code(linear), expected) << bits << " bits, linear " << linear;
    }
  }
}

TEST(HlgTransfer, OetfPiecesMeetAndInvert) {
  // E' = sqrt(3E) up to 1/12 (E' = 0.5), a ln(12E - b) + c above: both give 0.5 there, and 1 at E = 1.
  EXPECT_DOUBLE_EQ(hlg_oetf(1.0 / 12.0), 0.5);
  EXPECT_NEAR(hlg_oetf(1.0), 1.0, 1e-7);
  for (double e : {0.001, 0.05, 0.2, 0.7}) EXPECT_NEAR(hlg_inverse_oetf(hlg_oetf(e)), e, 1e-12);
}

TEST(HlgTransfer, SystemGammaForTheNominalPeak) {
  TransferFunction transfer;
  transfer.kind = TransferFunction::Kind::hlg;
  transfer.peak = 1000.0;
  EXPECT_DOUBLE_EQ(transfer.hlg_system_gamma(), 1.2);
  transfer.peak = 4000.0;
  EXPECT_NEAR(transfer.hlg_system_gamma(), 1.2 + 0.42 * std::log10(4.0), 1e-15);
}

TEST(HlgTransfer, GreyAtTheNominalPeakInvertsTheOotf) {
  // A grey of Ld on a display of nominal peak L_W: Fd = L_W Es^gamma, so
  // Es = (Ld / L_W)^(1/gamma), E' = OETF(Es). At 1000 cd/m² (gamma 1.2),
  // 203 cd/m² (BT.2408's reference white): Es = 0.203^(1/1.2) = 0.26480,
  // E' = a ln(12 Es - b) + c = 0.74988, 10-bit code 767; the peak itself is
  // signal 1 (code 1023).
  DisplayEncoding encoding;
  encoding.transfer.kind = TransferFunction::Kind::hlg;
  encoding.transfer.peak = 1000.0;
  encoding.primaries = bt2020_primaries;
  encoding.bits = 10;
  const double es = std::pow(0.203, 1.0 / 1.2);
  EXPECT_NEAR(es, 0.26480, 1e-5);
  const double signal = 0.17883277 * std::log(12.0 * es - (1.0 - 4.0 * 0.17883277)) +
                        (0.5 - 0.17883277 * std::log(4.0 * 0.17883277));
  EXPECT_NEAR(signal, 0.74988, 1e-5);
  EXPECT_EQ(std::lround(signal * 1023.0), 767);
  EXPECT_EQ(code_of(encoding, 0.203), std::lround(signal * 1023.0));
  EXPECT_EQ(code_of(encoding, 1.0), 1023);
  // 10 cd/m², on the square-root piece: Es = 0.01^(1/1.2) = 0.021544,
  // E' = sqrt(3 Es) = 0.25423, code 260.
  EXPECT_EQ(code_of(encoding, 0.01), 260);
}

TEST(HlgTransfer, ColouredPixelsKeepTheirDisplayLuminance) {
  // The OOTF forward applied to what the inverse gave returns the display light.
  const Vec3 weights = luminance_weights(bt2020_primaries).value();
  const HlgOotf ootf{weights, 1.2};
  const Vec3 display{0.30, 0.12, 0.05};
  const Vec3 scene = ootf.scene_from_display(display);
  const double yd = weights[0] * display[0] + weights[1] * display[1] + weights[2] * display[2];
  EXPECT_NEAR(ootf.display_luminance(scene), yd, 1e-12);
  // Each channel is the display's times one factor: hue is kept.
  EXPECT_NEAR(scene[0] / scene[1], display[0] / display[1], 1e-12);
}

// Published values: SMPTE RP 177 derivations of the normalised primary
// matrices, as listed in ITU-R BT.2087 (BT.2020) and Apple's Display P3
// (CSS Color 4's display-p3 matrix).
TEST(WideGamutMatrices, Bt2020ToXyz) {
  const Mat3 m = rgb_to_xyz(bt2020_primaries).value();
  const Mat3 published{{{0.636958, 0.144617, 0.168881}, {0.262700, 0.677998, 0.059302}, {0.000000, 0.028073, 1.060985}}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[r][c], published[r][c], 2e-6) << r << "," << c;
}

TEST(WideGamutMatrices, DisplayP3ToXyz) {
  const Mat3 m = rgb_to_xyz(display_p3_primaries).value();
  const Mat3 published{{{0.486571, 0.265668, 0.198217}, {0.228975, 0.691739, 0.079287}, {0.000000, 0.045113, 1.043944}}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[r][c], published[r][c], 2e-6) << r << "," << c;
}

TEST(WideGamutMatrices, Bt709ToBt2020) {
  // BT.2087's conversion matrix from BT.709 to BT.2020 linear RGB.
  const Mat3 m = rgb_to_rgb(srgb_primaries, bt2020_primaries).value();
  const Mat3 published{{{0.6274, 0.3293, 0.0433}, {0.0691, 0.9195, 0.0114}, {0.0164, 0.0880, 0.8956}}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[r][c], published[r][c], 5e-5) << r << "," << c;
}

}  // namespace
}  // namespace wardtone
