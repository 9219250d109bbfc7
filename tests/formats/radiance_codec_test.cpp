// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "support/radiance_fixture.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {
namespace {

using testing::memory_input;
using testing::reference_decode;

std::vector<float> decode(const std::vector<Rgbe>& pixels) {
  std::vector<float> rgb(pixels.size() * 3);
  decode_rgbe(pixels, rgb);
  return rgb;
}

std::vector<Rgbe> decode_bytes(const std::vector<std::uint8_t>& bytes, std::size_t width,
                               std::size_t* consumed = nullptr) {
  InputFile input = memory_input(bytes);
  std::vector<Rgbe> pixels(width);
  decode_scanline(input, pixels);
  if (consumed) *consumed = static_cast<std::size_t>(input.position());
  return pixels;
}

template <class Error>
std::string decode_error(const std::vector<std::uint8_t>& bytes, std::size_t width) {
  try {
    decode_bytes(bytes, width);
  } catch (const Error& error) {
    EXPECT_EQ(error.subject(), "memory.hdr");
    return error.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

TEST(RadianceCodec, DecodesWithHalfUnitOffset) {
  const std::vector<float> rgb = decode({{128, 64, 32, 129}});
  EXPECT_EQ(rgb[0], 1.00390625f);  // 128.5 / 128
  EXPECT_EQ(rgb[1], 0.50390625f);  // 64.5 / 128
  EXPECT_EQ(rgb[2], 0.25390625f);  // 32.5 / 128
  const std::vector<float> unit = decode({{200, 0, 255, 136}});
  EXPECT_EQ(unit[0], 200.5f);
  EXPECT_EQ(unit[1], 0.5f);
  EXPECT_EQ(unit[2], 255.5f);
}

TEST(RadianceCodec, ZeroExponentIsBlackWhateverTheMantissas) {
  const std::vector<float> rgb = decode({{255, 17, 3, 0}});
  EXPECT_EQ(rgb[0], 0.0f);
  EXPECT_EQ(rgb[1], 0.0f);
  EXPECT_EQ(rgb[2], 0.0f);
}

TEST(RadianceCodec, ExtremeExponentsAreExactAndFinite) {
  const std::vector<float> high = decode({{255, 128, 0, 255}});
  EXPECT_TRUE(std::isfinite(high[0]));
  EXPECT_EQ(static_cast<double>(high[0]), reference_decode(255, 255));  // 255.5 * 2^119
  EXPECT_EQ(static_cast<double>(high[1]), reference_decode(128, 255));
  EXPECT_EQ(static_cast<double>(high[2]), 0.5 * std::pow(2.0, 119));
  // Exponent byte 1 gives float denormals; they must not flush to zero.
  const std::vector<float> low = decode({{0, 1, 255, 1}});
  EXPECT_EQ(static_cast<double>(low[0]), 0.5 * std::pow(2.0, -135));
  EXPECT_GT(low[0], 0.0f);
  EXPECT_EQ(static_cast<double>(low[2]), reference_decode(255, 1));
}

TEST(RadianceCodec, EveryByteDecodesExactly) {
  std::vector<Rgbe> pixels;
  for (int e = 0; e < 256; ++e)
    for (int m = 0; m < 256; m += 5)
      pixels.push_back({static_cast<std::uint8_t>(m), 0, 0, static_cast<std::uint8_t>(e)});
  const std::vector<float> rgb = decode(pixels);
  for (std::size_t i = 0; i < pixels.size(); ++i)
    ASSERT_EQ(static_cast<double>(rgb[3 * i]), reference_decode(pixels[i].r, pixels[i].e)) << i;
}

// decode_rgbe runs eight pixels at a time where the CPU allows: every
// channel of every lane, row lengths with every tail, exponents from 0 (and
// the denormal scales below 10) to 255 mixed within one group and alone.
TEST(RadianceCodec, EveryChannelOfEveryPixelOfRowsOfAnyLengthDecodesExactly) {
  std::mt19937 random(3);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> low_exponent(0, 12);
  for (std::size_t length = 0; length <= 41; ++length) {
    for (int kind = 0; kind < 3; ++kind) {
      std::vector<Rgbe> pixels(length);
      for (Rgbe& pixel : pixels) {
        const int exponent = kind == 0 ? 128 + byte(random) % 16 : kind == 1 ? byte(random) : low_exponent(random);
        pixel = {static_cast<std::uint8_t>(byte(random)), static_cast<std::uint8_t>(byte(random)),
                 static_cast<std::uint8_t>(byte(random)), static_cast<std::uint8_t>(exponent)};
      }
      const std::vector<float> rgb = decode(pixels);
      for (std::size_t i = 0; i < length; ++i) {
        const Rgbe& p = pixels[i];
        ASSERT_EQ(static_cast<double>(rgb[3 * i]), reference_decode(p.r, p.e)) << length << " " << i;
        ASSERT_EQ(static_cast<double>(rgb[3 * i + 1]), reference_decode(p.g, p.e)) << length << " " << i;
        ASSERT_EQ(static_cast<double>(rgb[3 * i + 2]), reference_decode(p.b, p.e)) << length << " " << i;
      }
    }
  }
}

TEST(RadianceCodec, EncodesLikeSetcolr) {
  EXPECT_EQ(encode_rgbe(1.0f, 0.5f, 0.25f), (Rgbe{128, 64, 32, 129}));
  EXPECT_EQ(encode_rgbe(200.9f, 0.9f, 255.9f), (Rgbe{200, 0, 255, 136}));  // truncation, not rounding
  EXPECT_EQ(encode_rgbe(0.0f, 0.0f, 0.0f), (Rgbe{0, 0, 0, 0}));
  EXPECT_EQ(encode_rgbe(-1.0f, -5.0f, 0.0f), (Rgbe{0, 0, 0, 0}));
  EXPECT_EQ(encode_rgbe(1e-33f, 0.0f, 0.0f), (Rgbe{0, 0, 0, 0}));
  // A negative or NaN channel beside positive ones is dropped to 0.
  EXPECT_EQ(encode_rgbe(1.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()), (Rgbe{128, 0, 0, 129}));
}

TEST(RadianceCodec, EncodeSaturatesInsteadOfOverflowing) {
  const float huge = std::numeric_limits<float>::max();
  EXPECT_EQ(encode_rgbe(huge, huge, 0.0f), (Rgbe{255, 255, 0, 255}));
  EXPECT_EQ(encode_rgbe(std::numeric_limits<float>::infinity(), 1.0f, 0.0f), (Rgbe{255, 0, 0, 255}));
  // 2^126 still has an exponent byte (255); 2^127 would need 256 and saturates.
  EXPECT_EQ(encode_rgbe(std::ldexp(1.0f, 126), 0.0f, 0.0f), (Rgbe{128, 0, 0, 255}));
  EXPECT_EQ(encode_rgbe(std::ldexp(1.0f, 127), 0.0f, 0.0f), (Rgbe{255, 0, 0, 255}));
}

TEST(RadianceCodec, RoundTripWithinHalfAMantissaStepOfTheLargestChannel) {
  std::mt19937 random(1234);
  std::uniform_real_distribution<float> fraction(0.0f, 1.0f);
  std::uniform_int_distribution<int> exponent(-60, 100);
  for (int i = 0; i < 20000; ++i) {
    const float scale = std::ldexp(1.0f, exponent(random));
    const float in[3] = {fraction(random) * scale, fraction(random) * scale, fraction(random) * scale};
    const std::vector<float> out = decode({encode_rgbe(in[0], in[1], in[2])});
    const float largest = std::max({in[0], in[1], in[2]});
    for (int c = 0; c < 3; ++c) ASSERT_LE(std::abs(out[c] - in[c]), largest / 256.0f) << in[c] << " -> " << out[c];
  }
}

TEST(RadianceCodec, NewRleScanlineWithRunsAndLiterals) {
  // clang-format off
  const std::vector<std::uint8_t> bytes = {
      2, 2, 0, 8,                     // new RLE, 8 pixels
      128 + 5, 10, 3, 20, 21, 22,     // red: run of 5, 3 literals
      128 + 8, 7,                     // green: one run
      8, 1, 2, 3, 4, 5, 6, 7, 8,      // blue: 8 literals
      128 + 2, 136, 128 + 6, 137};    // exponent: two runs
  // clang-format on
  std::size_t consumed = 0;
  const std::vector<Rgbe> pixels = decode_bytes(bytes, 8, &consumed);
  EXPECT_EQ(consumed, bytes.size());
  const std::uint8_t red[8] = {10, 10, 10, 10, 10, 20, 21, 22};
  for (std::size_t i = 0; i < 8; ++i)
    EXPECT_EQ(pixels[i],
              (Rgbe{red[i], 7, static_cast<std::uint8_t>(i + 1), static_cast<std::uint8_t>(i < 2 ? 136 : 137)}))
        << i;
  const std::vector<float> rgb = decode(pixels);
  EXPECT_EQ(rgb[0], 10.5f);
  EXPECT_EQ(rgb[3 * 7], 45.0f);  // 22.5 * 2
}

TEST(RadianceCodec, OldRleMarkersAndDoubleMarker) {
  // 300 pixels: A + 3 copies, B + (38 + 1 * 256) copies, C.
  const std::vector<std::uint8_t> bytes = {10, 20, 30, 130, 1, 1, 1, 3,               //
                                           40, 50, 60, 131, 1, 1, 1, 38, 1, 1, 1, 1,  //
                                           70, 80, 90, 132};
  std::size_t consumed = 0;
  const std::vector<Rgbe> pixels = decode_bytes(bytes, 300, &consumed);
  EXPECT_EQ(consumed, bytes.size());
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(pixels[i], (Rgbe{10, 20, 30, 130})) << i;
  for (std::size_t i = 4; i < 299; ++i) ASSERT_EQ(pixels[i], (Rgbe{40, 50, 60, 131})) << i;
  EXPECT_EQ(pixels[299], (Rgbe{70, 80, 90, 132}));
}

TEST(RadianceCodec, MarkerShiftResetsAfterALiteral) {
  // A, marker 2, B, marker 2: the second marker follows a literal, so no shift.
  const std::vector<std::uint8_t> bytes = {10, 20, 30, 130, 1, 1, 1, 2, 40, 50, 60, 131, 1, 1, 1, 2};
  const std::vector<Rgbe> pixels = decode_bytes(bytes, 6);
  EXPECT_EQ(pixels[2], (Rgbe{10, 20, 30, 130}));
  EXPECT_EQ(pixels[3], (Rgbe{40, 50, 60, 131}));
  EXPECT_EQ(pixels[5], (Rgbe{40, 50, 60, 131}));
}

TEST(RadianceCodec, FlatScanline) {
  const std::vector<std::uint8_t> bytes = {128, 0, 0, 129, 0, 128, 0, 130, 0, 0, 255, 131};
  std::size_t consumed = 0;
  const std::vector<Rgbe> pixels = decode_bytes(bytes, 3, &consumed);
  EXPECT_EQ(consumed, 12u);
  const std::vector<float> rgb = decode(pixels);
  const std::vector<float> expected = {1.00390625f, 0.00390625f, 0.00390625f,  //
                                       0.0078125f,  2.0078125f,  0.0078125f,   //
                                       0.015625f,   0.015625f,   7.984375f};
  EXPECT_EQ(rgb, expected);
}

TEST(RadianceCodec, TwoTwoWithHighLengthByteIsAFlatPixel) {
  // 2,2,200,130 cannot start new RLE (200 >= 128): it is the first flat pixel.
  std::vector<std::uint8_t> bytes = {2, 2, 200, 130};
  for (int i = 1; i < 8; ++i) bytes.insert(bytes.end(), {static_cast<std::uint8_t>(128 + i), 0, 0, 130});
  const std::vector<Rgbe> pixels = decode_bytes(bytes, 8);
  EXPECT_EQ(pixels[0], (Rgbe{2, 2, 200, 130}));
  EXPECT_EQ(pixels[7], (Rgbe{135, 0, 0, 130}));
}

TEST(RadianceCodec, WideLinesAreNeverNewRle) {
  std::vector<Rgbe> pixels(32768, Rgbe{128, 128, 128, 128});
  std::vector<std::uint8_t> bytes;
  EXPECT_THROW(encode_scanline(pixels, ScanlineEncoding::new_rle, bytes), std::invalid_argument);
  std::vector<Rgbe> narrow(7, Rgbe{128, 128, 128, 128});
  EXPECT_THROW(encode_scanline(narrow, ScanlineEncoding::new_rle, bytes), std::invalid_argument);
  encode_scanline(pixels, ScanlineEncoding::old_rle, bytes);
  EXPECT_EQ(bytes.size(), 12u);  // one pixel, then 32767 = 255 + 127 * 256 in two markers
  EXPECT_EQ(decode_bytes(bytes, 32768)[32767], (Rgbe{128, 128, 128, 128}));
}

TEST(RadianceCodec, NewRleEncoderFindsRunsLikeFwritecolrs) {
  std::vector<Rgbe> pixels(10);
  const std::uint8_t red[10] = {5, 5, 5, 5, 5, 1, 2, 3, 3, 3};
  const std::uint8_t blue[10] = {9, 9, 1, 1, 1, 1, 4, 4, 4, 4};
  for (std::size_t i = 0; i < 10; ++i) pixels[i] = {red[i], 7, blue[i], static_cast<std::uint8_t>(100 + i)};
  std::vector<std::uint8_t> bytes;
  encode_scanline(pixels, ScanlineEncoding::new_rle, bytes);
  const std::vector<std::uint8_t> expected = {
      2,   2,   0,   10,                                       //
      133, 5,   5,   1,   2,   3,   3,   3,                    // red: run of 5; a trailing 3 3 3 stays literal
      138, 7,                                                  // green
      130, 9,   132, 1,   132, 4,                              // blue: 9 9 before a run is a short run
      10,  100, 101, 102, 103, 104, 105, 106, 107, 108, 109};  // exponent: literals
  EXPECT_EQ(bytes, expected);
  EXPECT_EQ(decode_bytes(bytes, 10)[9], pixels[9]);
}

TEST(RadianceCodec, RandomScanlinesRoundTripInEveryEncoding) {
  std::mt19937 random(99);
  std::uniform_int_distribution<int> level(0, 3);
  for (std::size_t width : {1u, 2u, 7u, 8u, 9u, 127u, 128u, 129u, 300u, 1000u}) {
    std::vector<Rgbe> pixels(width);
    // Few distinct values, so that runs of every length occur.
    for (Rgbe& pixel : pixels)
      pixel = encode_rgbe(1.0f + static_cast<float>(level(random)), 0.5f, 0.25f * level(random));
    for (ScanlineEncoding encoding : {ScanlineEncoding::new_rle, ScanlineEncoding::old_rle, ScanlineEncoding::flat}) {
      if (encoding == ScanlineEncoding::new_rle && width < 8) continue;
      std::vector<std::uint8_t> bytes;
      encode_scanline(pixels, encoding, bytes);
      std::size_t consumed = 0;
      const std::vector<Rgbe> decoded = decode_bytes(bytes, width, &consumed);
      EXPECT_EQ(consumed, bytes.size());
      for (std::size_t i = 0; i < width; ++i) ASSERT_EQ(decoded[i], pixels[i]) << width << ' ' << i;
      if (encoding == ScanlineEncoding::flat) {
        EXPECT_EQ(bytes.size(), 4 * width);
      }
    }
  }
}

TEST(RadianceCodec, RefusesPixelsThatWouldReadBackAsSomethingElse) {
  std::vector<std::uint8_t> bytes;
  std::vector<Rgbe> marker_like(3, Rgbe{128, 0, 0, 128});
  marker_like[1] = {1, 1, 1, 5};
  EXPECT_THROW(encode_scanline(marker_like, ScanlineEncoding::flat, bytes), std::invalid_argument);
  std::vector<Rgbe> rle_like(8, Rgbe{128, 0, 0, 128});
  rle_like[0] = {2, 2, 0, 8};
  EXPECT_THROW(encode_scanline(rle_like, ScanlineEncoding::old_rle, bytes), std::invalid_argument);
}

TEST(RadianceCodec, NewRleRunPastTheEndOfTheLine) {
  EXPECT_NE(decode_error<CorruptInput>({2, 2, 0, 8, 128 + 9, 1}, 8).find("RLE run past the end of a line"),
            std::string::npos);
  // A literal that overruns, after a valid run.
  EXPECT_NE(decode_error<CorruptInput>({2, 2, 0, 8, 128 + 4, 1, 5, 1, 2, 3, 4, 5}, 8).find("RLE run past the end"),
            std::string::npos);
}

TEST(RadianceCodec, OldRleRunPastTheEndOfTheLine) {
  EXPECT_NE(decode_error<CorruptInput>({10, 20, 30, 130, 1, 1, 1, 4}, 4).find("RLE run past the end of a line"),
            std::string::npos);
  // A fourth and a fifth consecutive marker: shifts of 24 and 32 bits.
  EXPECT_NE(decode_error<CorruptInput>({10, 20, 30, 130, 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 1}, 9)
                .find("RLE run past the end"),
            std::string::npos);
}

TEST(RadianceCodec, OldRleMarkerWithoutAPixelBeforeIt) {
  EXPECT_NE(decode_error<CorruptInput>({1, 1, 1, 2, 10, 20, 30, 130}, 3).find("no pixel before it"), std::string::npos);
  // Also where the line could have been new RLE.
  std::vector<std::uint8_t> wide = {1, 1, 1, 7};
  for (int i = 0; i < 8; ++i) wide.insert(wide.end(), {10, 20, 30, 130});
  EXPECT_NE(decode_error<CorruptInput>(wide, 8).find("no pixel before it"), std::string::npos);
}

TEST(RadianceCodec, ScanlineLengthMismatch) {
  const std::string message = decode_error<CorruptInput>({2, 2, 0, 9, 128 + 8, 1}, 8);
  EXPECT_NE(message.find("scanline length mismatch"), std::string::npos);
  EXPECT_NE(message.find("9"), std::string::npos);
}

TEST(RadianceCodec, TruncatedScanlines) {
  EXPECT_NE(decode_error<CorruptInput>({2, 2, 0, 8, 128 + 8}, 8).find("ends early"), std::string::npos);
  EXPECT_NE(decode_error<CorruptInput>({2, 2, 0, 8, 8, 1, 2}, 8).find("ends early"), std::string::npos);
  EXPECT_NE(decode_error<CorruptInput>({2, 2}, 8).find("ends early"), std::string::npos);
  EXPECT_NE(decode_error<CorruptInput>({10, 20, 30, 130, 10, 20}, 3).find("ends early"), std::string::npos);
}

}  // namespace
}  // namespace wardtone::radiance
