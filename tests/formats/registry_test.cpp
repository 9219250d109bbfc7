// SPDX-License-Identifier: MIT
#include "wardtone/formats/registry.hpp"

#include <gtest/gtest.h>

#include <string>

#include "wardtone/core/errors.hpp"

namespace wardtone {
namespace {

std::optional<InputFormat> detect(const std::string& bytes) {
  InputFile input = InputFile::from_memory("memory", bytes.data(), bytes.size());
  return detect_input_format(input);
}

TEST(InputFormatDetection, GoesByContentNotByName) {
  EXPECT_EQ(detect(std::string("v/1\x01\x02\0\0\0", 8)), InputFormat::openexr);
  EXPECT_EQ(detect(std::string("II*\0\x08\0\0\0", 8)), InputFormat::tiff);
  EXPECT_EQ(detect(std::string("MM\0*\0\0\0\x08", 8)), InputFormat::tiff);
  EXPECT_EQ(detect("PF\n3 2\n-1.0\n"), InputFormat::pfm);
  EXPECT_EQ(detect("Pf\n3 2\n1.0\n"), InputFormat::pfm);
  EXPECT_EQ(detect("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n"), InputFormat::radiance);
  EXPECT_EQ(detect("#?RGBE\n\n"), InputFormat::radiance);
  // Radiance files may lack the signature: a header line of text comes first.
  EXPECT_EQ(detect("oconv -f room sculp\nEXPOSURE=2\n\n-Y 1 +X 1\n"), InputFormat::radiance);
  EXPECT_FALSE(detect(std::string("\x89PNG\r\n\x1a\n", 8)).has_value());
  EXPECT_FALSE(detect(std::string("\xff\xd8\xff\xe0", 4)).has_value());
  EXPECT_FALSE(detect("").has_value());
}

TEST(InputFormatDetection, UnknownFilesGetTheListOfFormats) {
  const std::string png("\x89PNG\r\n\x1a\n", 8);
  try {
    open_image(InputFile::from_memory("photo.png", png.data(), png.size()));
    FAIL() << "expected Unsupported";
  } catch (const Unsupported& error) {
    EXPECT_EQ(error.subject(), "photo.png");
    EXPECT_NE(std::string(error.what()).find("OpenEXR, TIFF (LogLuv, LogL, float, half) and PFM"), std::string::npos);
  }
  const std::string empty;
  EXPECT_THROW(open_image(InputFile::from_memory("empty", empty.data(), 0)), CorruptInput);
}

TEST(OutputFormats, ComeFromExtensionsAndNames) {
  EXPECT_EQ(output_format_from_extension("a/b.PNG"), OutputFormat::png);
  EXPECT_EQ(output_format_from_extension("x.jpg"), OutputFormat::jpeg);
  EXPECT_EQ(output_format_from_extension("x.jpeg"), OutputFormat::jpeg);
  EXPECT_EQ(output_format_from_extension("x.tif"), OutputFormat::tiff);
  EXPECT_EQ(output_format_from_extension("x.ppm"), OutputFormat::ppm);
  EXPECT_EQ(output_format_from_extension("x.pgm"), OutputFormat::pgm);
  EXPECT_EQ(output_format_from_extension("x.exr"), OutputFormat::openexr);
  EXPECT_EQ(output_format_from_extension("x.hdr"), OutputFormat::radiance);
  EXPECT_EQ(output_format_from_extension("x.pic"), OutputFormat::radiance);
  EXPECT_FALSE(output_format_from_extension("dir.png/file").has_value());
  EXPECT_FALSE(output_format_from_extension("noextension").has_value());
  EXPECT_EQ(output_format_from_name("openexr"), OutputFormat::openexr);
  EXPECT_TRUE(is_linear_float(OutputFormat::radiance));
  EXPECT_FALSE(is_linear_float(OutputFormat::png));
  EXPECT_EQ(output_access(OutputFormat::tiff), OutputAccess::seekable);
  EXPECT_EQ(output_access(OutputFormat::png), OutputAccess::sequential);
}

}  // namespace
}  // namespace wardtone
