// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/radiance_fixture.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {
namespace {

using testing::append;
using testing::bytes_of;
using testing::memory_input;
using testing::radiance_file;
using testing::RadianceFileOptions;
using testing::RgbeImage;

RgbeImage small_image() {
  RgbeImage image(3, 2);
  for (Rgbe& pixel : image.pixels) pixel = {128, 64, 32, 129};
  return image;
}

std::vector<std::uint8_t> file_with(std::vector<std::string> header_lines, std::string signature = "#?RADIANCE") {
  RadianceFileOptions options;
  options.header_lines = std::move(header_lines);
  options.signature = std::move(signature);
  return radiance_file(small_image(), options);
}

Header header_of(const std::vector<std::uint8_t>& bytes) {
  InputFile input = memory_input(bytes);
  return read_header(input);
}

bool same(const Primaries& a, const Primaries& b) {
  return a.red.x == b.red.x && a.red.y == b.red.y && a.green.x == b.green.x && a.green.y == b.green.y &&
         a.blue.x == b.blue.x && a.blue.y == b.blue.y && a.white.x == b.white.x && a.white.y == b.white.y;
}

// The message of the expected exception; fails the test when there is none.
template <class Error>
std::string error_of(const std::vector<std::uint8_t>& bytes) {
  try {
    header_of(bytes);
  } catch (const Error& error) {
    EXPECT_EQ(error.subject(), "memory.hdr");
    return error.what();
  }
  ADD_FAILURE() << "no error of the expected type";
  return {};
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(RadianceHeader, StandardHeader) {
  const std::vector<std::uint8_t> bytes = file_with({"FORMAT=32-bit_rle_rgbe"});
  const Header header = header_of(bytes);
  EXPECT_FALSE(header.xyze);
  EXPECT_EQ(header.order, Order::minus_y_plus_x);
  EXPECT_EQ(header.width, 3);
  EXPECT_EQ(header.height, 2);
  EXPECT_EQ(header.data_offset, std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n").size());
  EXPECT_EQ(header.info.width, 3);
  EXPECT_EQ(header.info.height, 2);
  EXPECT_EQ(header.info.format, "radiance-rgbe");
  EXPECT_TRUE(header.info.absolute);
  EXPECT_TRUE(same(header.info.primaries, radiance_primaries));
  EXPECT_EQ(header.info.exposure, 1.0);
  for (double factor : header.info.to_absolute) EXPECT_EQ(factor, 179.0);
  EXPECT_TRUE(header.info.warnings.empty());
}

TEST(RadianceHeader, ExposureIsCumulative) {
  const Header header = header_of(file_with({"EXPOSURE=2", "FORMAT=32-bit_rle_rgbe", "EXPOSURE=2.5e-1"}));
  EXPECT_DOUBLE_EQ(header.info.exposure, 0.5);
  for (double factor : header.info.to_absolute) EXPECT_DOUBLE_EQ(factor, 358.0);
}

TEST(RadianceHeader, ExposureAfterFormatIsApplied) {
  const Header header = header_of(file_with({"FORMAT=32-bit_rle_rgbe", "pfilt -1 -e 1.5", "EXPOSURE=1.500000e+00"}));
  EXPECT_DOUBLE_EQ(header.info.exposure, 1.5);
  EXPECT_DOUBLE_EQ(header.info.to_absolute[1], 179.0 / 1.5);
}

TEST(RadianceHeader, ColorcorrIsCumulativePerChannel) {
  const Header header = header_of(file_with({"COLORCORR=1 2 4", "EXPOSURE=2", "COLORCORR= 0.5 0.5 2"}));
  EXPECT_DOUBLE_EQ(header.info.colorcorr[0], 0.5);
  EXPECT_DOUBLE_EQ(header.info.colorcorr[1], 1.0);
  EXPECT_DOUBLE_EQ(header.info.colorcorr[2], 8.0);
  EXPECT_DOUBLE_EQ(header.info.to_absolute[0], 179.0 / (2 * 0.5));
  EXPECT_DOUBLE_EQ(header.info.to_absolute[1], 179.0 / (2 * 1.0));
  EXPECT_DOUBLE_EQ(header.info.to_absolute[2], 179.0 / (2 * 8.0));
}

TEST(RadianceHeader, NestedTabLinesAreIgnored) {
  const Header header = header_of(
      file_with({"pcompos a.hdr b.hdr", "\tEXPOSURE=4", "\tFORMAT=32-bit_rle_xyze", "\tPRIMARIES=0 0 0 0 0 0 0 0",
                 "\tVIEW= -vta", "\tCOLORCORR=2 2 2", "\tFORMAT=junk", "FORMAT=32-bit_rle_rgbe"}));
  EXPECT_EQ(header.info.exposure, 1.0);
  EXPECT_EQ(header.info.colorcorr[0], 1.0);
  EXPECT_FALSE(header.xyze);
  EXPECT_TRUE(header.info.view.empty());
  EXPECT_TRUE(header.info.warnings.empty());
  EXPECT_EQ(header.info.to_absolute[0], 179.0);
}

TEST(RadianceHeader, XyzeUsesXyzPrimariesAndNo179) {
  const Header header = header_of(file_with({"FORMAT=32-bit_rle_xyze", "EXPOSURE=2"}));
  EXPECT_TRUE(header.xyze);
  EXPECT_EQ(header.info.format, "radiance-xyze");
  EXPECT_TRUE(same(header.info.primaries, xyz_primaries));
  for (double factor : header.info.to_absolute) EXPECT_DOUBLE_EQ(factor, 0.5);
  EXPECT_TRUE(header.info.warnings.empty());
}

TEST(RadianceHeader, XyzeIgnoresPrimariesWithAWarning) {
  const Header header = header_of(
      file_with({"PRIMARIES= 0.6400 0.3300 0.3000 0.6000 0.1500 0.0600 0.3127 0.3290", "FORMAT=32-bit_rle_xyze"}));
  EXPECT_TRUE(same(header.info.primaries, xyz_primaries));
  ASSERT_EQ(header.info.warnings.size(), 1u);
  EXPECT_CONTAINS(header.info.warnings[0], "PRIMARIES=");
  EXPECT_CONTAINS(header.info.warnings[0], "XYZE");
}

TEST(RadianceHeader, UsablePrimariesAreUsed) {
  const Header header = header_of(
      file_with({"PRIMARIES= 0.6400 0.3300 0.3000 0.6000 0.1500 0.0600 0.3127 0.3290", "FORMAT=32-bit_rle_rgbe"}));
  EXPECT_TRUE(same(header.info.primaries, srgb_primaries));
  EXPECT_TRUE(header.info.warnings.empty());
}

TEST(RadianceHeader, UnusablePrimariesFallBackWithAWarning) {
  for (const char* line :
       {"PRIMARIES=0 0 0 0 0 0 0 0", "PRIMARIES=0.64 0.33 0.29 0.60 0.15 0.06 0.3333", "PRIMARIES=a b c d e f g h"}) {
    const Header header = header_of(file_with({line, "FORMAT=32-bit_rle_rgbe"}));
    EXPECT_TRUE(same(header.info.primaries, radiance_primaries)) << line;
    ASSERT_EQ(header.info.warnings.size(), 1u) << line;
    EXPECT_CONTAINS(header.info.warnings[0], line);
  }
}

TEST(RadianceHeader, NoSignatureAndNoFormat) {
  const Header header = header_of(file_with({"oconv room sculp", "EXPOSURE=2.828427e+00"}, ""));
  EXPECT_FALSE(header.xyze);
  EXPECT_EQ(header.info.format, "radiance-rgbe");
  EXPECT_DOUBLE_EQ(header.info.exposure, 2.828427);
  EXPECT_EQ(header.width, 3);
}

TEST(RadianceHeader, RgbeSignatureAndCrlfLines) {
  EXPECT_EQ(header_of(file_with({"FORMAT=32-bit_rle_rgbe"}, "#?RGBE")).width, 3);
  std::vector<std::uint8_t> bytes = bytes_of("#?RADIANCE\r\nEXPOSURE=4\r\nFORMAT=32-bit_rle_rgbe\r\n\r\n-Y 1 +X 1\r\n");
  bytes.insert(bytes.end(), {128, 0, 0, 129});
  const Header header = header_of(bytes);
  EXPECT_EQ(header.info.exposure, 4.0);
  EXPECT_EQ(header.width, 1);
}

TEST(RadianceHeader, ViewLinesAreAppendedAndSoftwareKept) {
  const Header header = header_of(
      file_with({"VIEW= -vtv -vh 45", "SOFTWARE= RADIANCE 5.4a", "FORMAT=32-bit_rle_rgbe", "VIEW=  -vv 30 "}));
  EXPECT_EQ(header.info.view, "-vtv -vh 45 -vv 30");
  EXPECT_EQ(header.info.software, "RADIANCE 5.4a");
}

TEST(RadianceHeader, PixaspectIsCumulative) {
  const Header header = header_of(file_with({"PIXASPECT=0.5", "PIXASPECT=0.500000"}));
  EXPECT_DOUBLE_EQ(header.info.pixel_aspect, 0.25);
  const Header bad = header_of(file_with({"PIXASPECT=0"}));
  EXPECT_EQ(bad.info.pixel_aspect, 1.0);
  EXPECT_EQ(bad.info.warnings.size(), 1u);
}

TEST(RadianceHeader, PaddedResolutionLines) {
  for (const char* line :
       {"-Y 2      +X 3     ", "-Y       2 +X      3", "-Y\t2\t+X\t3\t", "  -Y 2 +X 3", "-Y 02 +X 003"}) {
    RadianceFileOptions options;
    options.resolution_line = line;
    const Header header = header_of(radiance_file(small_image(), options));
    EXPECT_EQ(header.width, 3) << line;
    EXPECT_EQ(header.height, 2) << line;
    EXPECT_EQ(header.order, Order::minus_y_plus_x) << line;
  }
}

TEST(RadianceHeader, AllEightOrders) {
  const std::pair<const char*, Order> cases[] = {
      {"-Y 2 +X 3", Order::minus_y_plus_x}, {"-Y 2 -X 3", Order::minus_y_minus_x}, {"+Y 2 +X 3", Order::plus_y_plus_x},
      {"+Y 2 -X 3", Order::plus_y_minus_x}, {"+X 3 +Y 2", Order::plus_x_plus_y},   {"+X 3 -Y 2", Order::plus_x_minus_y},
      {"-X 3 +Y 2", Order::minus_x_plus_y}, {"-X 3 -Y 2", Order::minus_x_minus_y},
  };
  for (const auto& [line, order] : cases) {
    RadianceFileOptions options;
    options.order = order;
    const std::vector<std::uint8_t> bytes = radiance_file(small_image(), options);
    const Header header = header_of(bytes);
    EXPECT_EQ(header.order, order) << line;
    EXPECT_EQ(header.width, 3) << line;  // display sizes, whichever axis is slow
    EXPECT_EQ(header.height, 2) << line;
    const std::string text(bytes.begin(), bytes.end());
    EXPECT_NE(text.find(std::string("\n\n") + line + "\n"), std::string::npos) << line;
  }
}

// --- Refused headers -------------------------------------------------------

TEST(RadianceHeaderErrors, TruncatedHeader) {
  EXPECT_CONTAINS(error_of<CorruptInput>(bytes_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n")), "truncated header");
  EXPECT_CONTAINS(error_of<CorruptInput>(bytes_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe")), "truncated header");
  EXPECT_CONTAINS(error_of<CorruptInput>(bytes_of("")), "truncated header");
  EXPECT_CONTAINS(error_of<CorruptInput>(bytes_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n")), "truncated header");
}

TEST(RadianceHeaderErrors, BadSignature) {
  const std::string message = error_of<CorruptInput>(file_with({"FORMAT=32-bit_rle_rgbe"}, "#?RADIANCEX"));
  EXPECT_CONTAINS(message, "bad signature '#?RADIANCEX'");
  EXPECT_CONTAINS(error_of<CorruptInput>(file_with({}, "#?PFM")), "bad signature");
}

TEST(RadianceHeaderErrors, UnknownFormat) {
  const std::string message = error_of<Unsupported>(file_with({"FORMAT=32-bit_rle_foo"}));
  EXPECT_CONTAINS(message, "unknown FORMAT '32-bit_rle_foo'");
}

TEST(RadianceHeaderErrors, BadResolutionLines) {
  for (const char* line : {"-Y4 +X8888888A'8", "-Y 2 +X", "-Y 2 +Y 3", "Y 2 X 3", "-Y 2 +X 3 junk", "-Y 2 +X 3.0",
                           "-Y 2 +X 2147483648", "-Y 99999999999999999999 +X 3", "-Y +2 +X 3", "-Z 2 +X 3", ""}) {
    RadianceFileOptions options;
    options.resolution_line = line;
    const std::string message = error_of<CorruptInput>(radiance_file(small_image(), options));
    EXPECT_CONTAINS(message, "bad resolution line '" + std::string(line) + "'");
  }
}

TEST(RadianceHeaderErrors, ZeroAndNegativeResolution) {
  for (const char* line : {"-Y 0 +X 3", "-Y 2 +X 0", "-Y -2 +X 3", "+X -3 -Y 2"}) {
    RadianceFileOptions options;
    options.resolution_line = line;
    EXPECT_CONTAINS(error_of<CorruptInput>(radiance_file(small_image(), options)), "bad resolution line");
  }
}

TEST(RadianceHeaderErrors, BinaryResolutionLineIsQuotedOnOneLine) {
  std::vector<std::uint8_t> bytes = bytes_of("#?RADIANCE\n\n-Y 2 \x01\x7f\xff +X 3\n");
  const std::string message = error_of<CorruptInput>(bytes);
  EXPECT_CONTAINS(message, "'-Y 2 \\x01\\x7f\\xff +X 3'");
  EXPECT_EQ(message.find('\x01'), std::string::npos);
  const std::string long_line = "-Y 2 +X " + std::string(500, '7');
  const std::string long_message = error_of<CorruptInput>(bytes_of("#?RADIANCE\n\n" + long_line + "\n"));
  EXPECT_LT(long_message.size(), 200u);
}

TEST(RadianceHeaderErrors, ClaimsMorePixelsThanTheFileHolds) {
  const std::string message =
      error_of<CorruptInput>(bytes_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 40000 +X 40000\n"));
  EXPECT_CONTAINS(message, "40000 x 40000");
  EXPECT_CONTAINS(message, "480000");  // 40000 lines of at least 12 bytes
  // One pixel short of a flat 2 x 2 picture.
  std::vector<std::uint8_t> short_file = bytes_of("#?RADIANCE\n\n-Y 2 +X 2\n");
  short_file.insert(short_file.end(), 12, 128);
  EXPECT_CONTAINS(error_of<CorruptInput>(short_file), "needs at least 16 bytes");
}

TEST(RadianceHeaderErrors, TheSizeCheckAllowsTheSmallestValidEncoding) {
  // 300 pixels in 12 bytes: a pixel and markers for 43 + 1 * 256 copies.
  std::vector<std::uint8_t> bytes = bytes_of("#?RADIANCE\n\n-Y 2 +X 300\n");
  for (int line = 0; line < 2; ++line) bytes.insert(bytes.end(), {128, 64, 32, 129, 1, 1, 1, 43, 1, 1, 1, 1});
  std::unique_ptr<ImageReader> reader = open_reader(memory_input(bytes));
  std::vector<float> row(900);
  reader->read_row(row);
  reader->read_row(row);
  EXPECT_EQ(row[899], 0.25390625f);
  bytes.pop_back();
  EXPECT_CONTAINS(error_of<CorruptInput>(bytes), "needs at least 24 bytes");
}

TEST(RadianceHeaderErrors, SizeLimits) {
  // 2^24 + 1 pixels per side, even with data enough for old RLE.
  std::vector<std::uint8_t> wide = bytes_of("#?RADIANCE\n\n-Y 1 +X 16777217\n");
  wide.insert(wide.end(), {128, 0, 0, 129, 1, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1, 1});
  EXPECT_CONTAINS(error_of<LimitExceeded>(wide), "16777217 x 1");
  EXPECT_CONTAINS(error_of<LimitExceeded>(bytes_of("#?RADIANCE\n\n-Y 16777216 +X 16777216\n")), "2^40");
}

// Old-RLE markers repeat a pixel 255 << 8k times in 4 bytes each: 12 bytes
// a scanline make 16384 pixels, so 196 KB could claim 268 Mpx.
std::vector<std::uint8_t> old_rle_runs(int width, int height) {
  std::vector<std::uint8_t> bytes = bytes_of("#?RADIANCE\n\n-Y " + std::to_string(height) + " +X " +
                                             std::to_string(width) + "\n");
  const int copies = width - 1;
  for (int line = 0; line < height; ++line)
    bytes.insert(bytes.end(), {128, 64, 32, 129, 1, 1, 1, static_cast<std::uint8_t>(copies & 0xff), 1, 1, 1,
                               static_cast<std::uint8_t>(copies >> 8)});
  return bytes;
}

TEST(RadianceHeaderErrors, RunLengthBombsAreRefusedBeforeDecoding) {
  const std::string message = error_of<LimitExceeded>(old_rle_runs(16384, 16384));
  EXPECT_CONTAINS(message, "a 16384 x 16384 picture cannot come from 196608 bytes of pixel data");
  EXPECT_CONTAINS(message, "more than 64 pixels a byte");
}

TEST(RadianceHeaderErrors, SixtyFourPixelsAByteIsTheMost) {
  // 768 pixels in 12 bytes: exactly 64 a byte.
  const std::vector<std::uint8_t> bytes = old_rle_runs(768, 2);  // memory_input does not copy
  std::unique_ptr<ImageReader> reader = open_reader(memory_input(bytes));
  std::vector<float> row(768 * 3);
  reader->read_row(row);
  reader->read_row(row);
  EXPECT_EQ(row[767 * 3 + 2], 0.25390625f);
  // 769 in the same 12 bytes: one too many.
  EXPECT_CONTAINS(error_of<LimitExceeded>(old_rle_runs(769, 2)), "more than 64 pixels a byte");
}

TEST(RadianceHeaderErrors, BadExposure) {
  for (const char* line : {"EXPOSURE=0", "EXPOSURE=-1", "EXPOSURE=nan", "EXPOSURE=inf", "EXPOSURE=0.0e+00"}) {
    const std::string message = error_of<CorruptInput>(file_with({"FORMAT=32-bit_rle_rgbe", line}));
    EXPECT_CONTAINS(message, "EXPOSURE must be a positive finite number");
    EXPECT_CONTAINS(message, line);
  }
  EXPECT_CONTAINS(error_of<CorruptInput>(file_with({"EXPOSURE=two"})), "bad EXPOSURE line 'EXPOSURE=two'");
  EXPECT_CONTAINS(error_of<CorruptInput>(file_with({"EXPOSURE="})), "bad EXPOSURE line");
}

TEST(RadianceHeaderErrors, ExposuresMultiplyingBeyondDoubles) {
  EXPECT_CONTAINS(error_of<CorruptInput>(file_with({"EXPOSURE=1e200", "EXPOSURE=1e200"})), "unusable factor");
  EXPECT_CONTAINS(error_of<CorruptInput>(file_with({"EXPOSURE=1e-200", "COLORCORR=1 1 1e-200"})), "unusable factor");
}

TEST(RadianceHeaderErrors, BadColorcorr) {
  EXPECT_CONTAINS(error_of<CorruptInput>(file_with({"COLORCORR=1 0 1"})), "COLORCORR must be a positive finite number");
  EXPECT_CONTAINS(error_of<CorruptInput>(file_with({"COLORCORR=1 1"})), "bad COLORCORR line");
}

TEST(RadianceHeaderErrors, OversizedOrBinaryHeaders) {
  EXPECT_CONTAINS(error_of<CorruptInput>(bytes_of("#?RADIANCE\nX=" + std::string(70000, 'a') + "\n\n-Y 1 +X 1\n")),
                  "longer than 64 KiB");
  std::string many_lines = "#?RADIANCE\n";
  while (many_lines.size() < (1u << 20) + 100) many_lines += "a comment line of some length\n";
  EXPECT_CONTAINS(error_of<CorruptInput>(bytes_of(many_lines + "\n-Y 1 +X 1\n")), "header longer than 1 MiB");
  std::vector<std::uint8_t> binary = bytes_of("#?RADIANCE\nFORMAT=32-bit");
  binary.push_back(0);
  append(binary, "_rle_rgbe\n\n-Y 1 +X 1\n");
  EXPECT_CONTAINS(error_of<CorruptInput>(binary), "NUL byte at offset 24");
}

}  // namespace
}  // namespace wardtone::radiance
