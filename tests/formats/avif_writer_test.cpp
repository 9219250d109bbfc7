// SPDX-License-Identifier: MIT
// AVIF output decoded by libavif's own avifdec: the codes written come back
// (lossless) with the display's CICP.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "support/code_pattern.hpp"
#include "support/command.hpp"
#include "support/external_tool.hpp"
#include "wardtone/formats/avif.hpp"

namespace wardtone {
namespace {

struct Y4m {
  int width = 0, height = 0;
  std::string header;
  std::vector<std::uint16_t> planes[3];  // Y, U, V
};

// YUV4MPEG2 as avifdec writes it: one header line, "FRAME\n", three full
// planes of 16-bit little-endian samples above 8 bits.
Y4m read_y4m(const std::string& bytes, int bits) {
  Y4m y4m;
  const std::size_t end = bytes.find('\n');
  y4m.header = bytes.substr(0, end);
  std::sscanf(y4m.header.c_str(), "YUV4MPEG2 W%d H%d", &y4m.width, &y4m.height);
  std::size_t at = bytes.find('\n', end + 1) + 1;  // past "FRAME..."
  const std::size_t samples = static_cast<std::size_t>(y4m.width) * y4m.height;
  const std::size_t sample_bytes = bits > 8 ? 2 : 1;
  for (auto& plane : y4m.planes) {
    plane.resize(samples);
    for (std::size_t i = 0; i < samples; ++i, at += sample_bytes)
      plane[i] = sample_bytes == 2 ? static_cast<std::uint16_t>(static_cast<unsigned char>(bytes[at]) |
                                                                (static_cast<unsigned char>(bytes[at + 1]) << 8))
                                   : static_cast<unsigned char>(bytes[at]);
  }
  return y4m;
}

class AvifRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(AvifRoundTrip, AvifdecGivesBackTheCodesAndTheCicp) {
  const auto avifdec = testing::find_tool("avifdec");
  if (!avifdec) GTEST_SKIP() << "no avifdec (Debian package: libavif-bin)";
  const int bits = GetParam();
  const int width = 37, height = 11;
  const std::vector<std::uint16_t> codes = test::code_pattern(width, height, bits, 37, 101);

  MemorySink sink("test.avif");
  avif::WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.bits = bits;
  settings.primaries = 9;   // BT.2020
  settings.transfer = 16;   // PQ
  settings.quality = 100;   // lossless
  auto writer = avif::make_writer(sink, settings);
  ASSERT_EQ(writer->sample_type(), SampleType::uint16);
  for (int y = 0; y < height; ++y)
    writer->write_row(std::as_bytes(std::span(codes).subspan(static_cast<std::size_t>(y) * width * 3, width * 3)));
  writer->finish();

  testing::TemporaryDirectory directory;
  testing::write_file(directory / "x.avif", sink.bytes());
  const testing::ToolResult info = testing::run_tool(testing::shell_quoted(*avifdec) + " --info " +
                                                     testing::shell_quoted(directory / "x.avif"));
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("Bit Depth      : " + std::to_string(bits)), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("Color Primaries: 9"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("Transfer Char. : 16"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("Matrix Coeffs. : 0"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("Range          : Full"), std::string::npos) << info.output;

  const testing::ToolResult decoded = testing::run_tool(testing::shell_quoted(*avifdec) + " " +
                                                        testing::shell_quoted(directory / "x.avif") + " " +
                                                        testing::shell_quoted(directory / "x.y4m"));
  ASSERT_EQ(decoded.exit_code, 0) << decoded.output;
  const Y4m y4m = read_y4m(testing::read_file(directory / "x.y4m"), bits);
  ASSERT_EQ(y4m.width, width);
  ASSERT_EQ(y4m.height, height);
  EXPECT_NE(y4m.header.find("C444p" + std::to_string(bits)), std::string::npos) << y4m.header;
  // Identity matrix: Y holds green, U blue, V red.
  for (std::size_t p = 0; p < static_cast<std::size_t>(width) * height; ++p) {
    ASSERT_EQ(y4m.planes[2][p], codes[3 * p]) << "red of pixel " << p;
    ASSERT_EQ(y4m.planes[0][p], codes[3 * p + 1]) << "green of pixel " << p;
    ASSERT_EQ(y4m.planes[1][p], codes[3 * p + 2]) << "blue of pixel " << p;
  }
}

INSTANTIATE_TEST_SUITE_P(Depths, AvifRoundTrip, ::testing::Values(10, 12));

TEST(AvifCli, TheBt2100PqPresetSaysSoInTheFile) {
  const auto avifdec = testing::find_tool("avifdec");
  if (!avifdec) GTEST_SKIP() << "no avifdec (Debian package: libavif-bin)";
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr", "--display",
                                          "bt2100-pq", "--bits", "10", "-o", (directory / "x.avif").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const testing::ToolResult info = testing::run_tool(testing::shell_quoted(*avifdec) + " --info " +
                                                     testing::shell_quoted(directory / "x.avif"));
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("Bit Depth      : 10"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("Color Primaries: 9"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("Transfer Char. : 16"), std::string::npos) << info.output;
}

TEST(AvifCli, SixteenBitsAreRefusedBeforeAnyWork) {
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr", "--display",
                                          "bt2100-pq", "-o", (directory / "x.avif").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("wardtone: error: --bits: avif does not hold 16 bits per sample; give --bits 8, 10 or 12"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(directory.entries().empty());
}

}  // namespace
}  // namespace wardtone
