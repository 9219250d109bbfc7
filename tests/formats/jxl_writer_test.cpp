// SPDX-License-Identifier: MIT
// JPEG XL output decoded by libjxl's own djxl (the codes, lossless) and its
// decoder API (the colour encoding in the codestream).
#include <gtest/gtest.h>
#include <jxl/decode.h>
#include <jxl/decode_cxx.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "support/code_pattern.hpp"
#include "support/command.hpp"
#include "support/external_tool.hpp"
#include "wardtone/formats/jxl.hpp"

namespace wardtone {
namespace {

// The colour encoding libjxl's decoder reads from the codestream.
JxlColorEncoding encoded_colour(const std::string& bytes) {
  JxlDecoderPtr decoder = JxlDecoderMake(nullptr);
  EXPECT_EQ(JxlDecoderSubscribeEvents(decoder.get(), JXL_DEC_COLOR_ENCODING), JXL_DEC_SUCCESS);
  JxlDecoderSetInput(decoder.get(), reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  JxlDecoderCloseInput(decoder.get());
  JxlColorEncoding colour{};
  for (;;) {
    const JxlDecoderStatus status = JxlDecoderProcessInput(decoder.get());
    if (status == JXL_DEC_COLOR_ENCODING) {
      EXPECT_EQ(JxlDecoderGetColorAsEncodedProfile(decoder.get(), nullptr, JXL_COLOR_PROFILE_TARGET_ORIGINAL, &colour),
                JXL_DEC_SUCCESS);
      return colour;
    }
    if (status != JXL_DEC_SUCCESS) ADD_FAILURE() << "libjxl decoder status " << status;
    return colour;
  }
}

// PPM as djxl writes it: "P6\nW H\nMAX\n", samples big-endian above 255.
std::vector<std::uint16_t> read_ppm(const std::string& bytes, int& width, int& height, int& max_value) {
  int consumed = 0;
  std::sscanf(bytes.c_str(), "P6 %d %d %d%n", &width, &height, &max_value, &consumed);
  std::size_t at = static_cast<std::size_t>(consumed) + 1;
  std::vector<std::uint16_t> samples(static_cast<std::size_t>(width) * height * 3);
  for (auto& sample : samples) {
    if (max_value > 255) {
      sample = static_cast<std::uint16_t>((static_cast<unsigned char>(bytes[at]) << 8) | static_cast<unsigned char>(bytes[at + 1]));
      at += 2;
    } else {
      sample = static_cast<unsigned char>(bytes[at++]);
    }
  }
  return samples;
}

struct Case {
  int bits;
  TransferFunction::Kind transfer;
  JxlTransferFunction expected_transfer;
};

class JxlRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(JxlRoundTrip, DjxlGivesBackTheCodesWithTheColourEncoding) {
  const auto djxl = testing::find_tool("djxl");
  if (!djxl) GTEST_SKIP() << "no djxl (Debian package: libjxl-tools)";
  const Case c = GetParam();
  const int width = 29, height = 13;
  const std::vector<std::uint16_t> codes = test::code_pattern(width, height, c.bits, 4099, 977);

  MemorySink sink("test.jxl");
  jxl::WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.bits = c.bits;
  settings.encoding.primaries = bt2020_primaries;
  settings.encoding.transfer.kind = c.transfer;
  settings.quality = 100;
  auto writer = jxl::make_writer(sink, settings);
  std::vector<std::uint8_t> narrow(codes.begin(), codes.end());
  for (int y = 0; y < height; ++y) {
    const std::size_t at = static_cast<std::size_t>(y) * width * 3;
    if (c.bits == 8)
      writer->write_row(std::as_bytes(std::span(narrow).subspan(at, width * 3)));
    else
      writer->write_row(std::as_bytes(std::span(codes).subspan(at, width * 3)));
  }
  writer->finish();

  const JxlColorEncoding colour = encoded_colour(sink.bytes());
  EXPECT_EQ(colour.color_space, JXL_COLOR_SPACE_RGB);
  EXPECT_EQ(colour.primaries, JXL_PRIMARIES_2100);
  EXPECT_EQ(colour.white_point, JXL_WHITE_POINT_D65);
  EXPECT_EQ(colour.transfer_function, c.expected_transfer);

  testing::TemporaryDirectory directory;
  testing::write_file(directory / "x.jxl", sink.bytes());
  const testing::ToolResult decoded = testing::run_tool(testing::shell_quoted(*djxl) + " " +
                                                        testing::shell_quoted(directory / "x.jxl") + " " +
                                                        testing::shell_quoted(directory / "x.ppm"));
  ASSERT_EQ(decoded.exit_code, 0) << decoded.output;
  int w = 0, h = 0, max_value = 0;
  const std::vector<std::uint16_t> samples = read_ppm(testing::read_file(directory / "x.ppm"), w, h, max_value);
  ASSERT_EQ(w, width);
  ASSERT_EQ(h, height);
  ASSERT_EQ(max_value, (1 << c.bits) - 1);
  for (std::size_t i = 0; i < codes.size(); ++i) ASSERT_EQ(samples[i], codes[i]) << "sample " << i;
}

INSTANTIATE_TEST_SUITE_P(Encodings, JxlRoundTrip,
                         ::testing::Values(Case{16, TransferFunction::Kind::pq, JXL_TRANSFER_FUNCTION_PQ},
                                           Case{16, TransferFunction::Kind::hlg, JXL_TRANSFER_FUNCTION_HLG},
                                           Case{8, TransferFunction::Kind::srgb, JXL_TRANSFER_FUNCTION_SRGB}));

}  // namespace
}  // namespace wardtone
