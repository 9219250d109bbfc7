// SPDX-License-Identifier: MIT
#include "wardtone/formats/format_table.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "wardtone/core/errors.hpp"

namespace wardtone {
namespace {

// The name of the row that detects `bytes`, or "" when none does.
std::string detect(const std::string& bytes) {
  InputFile input = InputFile::from_memory("memory", bytes.data(), bytes.size());
  const FormatRow* row = detect_input_format(input);
  return row ? std::string(row->name) : std::string();
}

// The name of the writing row for `path`'s extension, or "" when none writes it.
std::string for_path(const std::string& path) {
  const FormatRow* row = output_format_for_path(path);
  return row ? std::string(row->name) : std::string();
}

TEST(InputFormatDetection, GoesByContentNotByName) {
  EXPECT_EQ(detect(std::string("v/1\x01\x02\0\0\0", 8)), "exr");
  EXPECT_EQ(detect(std::string("II*\0\x08\0\0\0", 8)), "tiff");
  EXPECT_EQ(detect(std::string("MM\0*\0\0\0\x08", 8)), "tiff");
  EXPECT_EQ(detect("PF\n3 2\n-1.0\n"), "pfm");
  EXPECT_EQ(detect("Pf\n3 2\n1.0\n"), "pfm");
  EXPECT_EQ(detect("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n"), "hdr");
  EXPECT_EQ(detect("#?RGBE\n\n"), "hdr");
  // Radiance files may lack the signature: a header line of text comes first.
  EXPECT_EQ(detect("oconv -f room sculp\nEXPOSURE=2\n\n-Y 1 +X 1\n"), "hdr");
  EXPECT_EQ(detect(std::string("\x89PNG\r\n\x1a\n", 8)), "");
  EXPECT_EQ(detect(std::string("\xff\xd8\xff\xe0", 4)), "");
  EXPECT_EQ(detect(""), "");
}

TEST(InputFormatDetection, UnknownFilesGetTheListOfFormats) {
  const std::string png("\x89PNG\r\n\x1a\n", 8);
  try {
    open_image(InputFile::from_memory("photo.png", png.data(), png.size()));
    FAIL() << "expected Unsupported";
  } catch (const Unsupported& error) {
    EXPECT_EQ(error.subject(), "photo.png");
    EXPECT_NE(error.message().find("OpenEXR, TIFF (LogLuv, LogL, float, half) and PFM"), std::string::npos);
    EXPECT_EQ(std::string(error.what()).rfind("photo.png: ", 0), 0u) << error.what();
  }
  const std::string empty;
  EXPECT_THROW(open_image(InputFile::from_memory("empty", empty.data(), 0)), CorruptInput);
}

TEST(OutputFormats, ComeFromExtensionsAndNames) {
  EXPECT_EQ(for_path("a/b.PNG"), "png");
  EXPECT_EQ(for_path("x.jpg"), "jpeg");
  EXPECT_EQ(for_path("x.jpeg"), "jpeg");
  EXPECT_EQ(for_path("x.tif"), "tiff");
  EXPECT_EQ(for_path("x.ppm"), "ppm");
  EXPECT_EQ(for_path("x.pgm"), "pgm");
  EXPECT_EQ(for_path("x.exr"), "exr");
  EXPECT_EQ(for_path("x.hdr"), "hdr");
  EXPECT_EQ(for_path("x.pic"), "hdr");
  EXPECT_EQ(for_path("dir.png/file"), "");
  EXPECT_EQ(for_path("noextension"), "");
  ASSERT_NE(find_format("openexr"), nullptr);
  EXPECT_EQ(find_format("openexr")->name, "exr");
  ASSERT_NE(find_format("hdr"), nullptr);
  ASSERT_NE(find_format("png"), nullptr);
  ASSERT_NE(find_format("tiff"), nullptr);
  EXPECT_TRUE(find_format("hdr")->linear_float());
  EXPECT_FALSE(find_format("png")->linear_float());
  EXPECT_TRUE(find_format("tiff")->needs_seekable_output);
  EXPECT_FALSE(find_format("png")->needs_seekable_output);
}

TEST(FormatTable, ListsItsRowsInOrder) {
  EXPECT_EQ(output_format_names(), "hdr, exr, tiff, png, jpeg, avif, jxl, ppm, pgm");
  EXPECT_EQ(supported_input_formats(),
            "Radiance RGBE/XYZE (.hdr, .pic), OpenEXR, TIFF (LogLuv, LogL, float, half) and PFM");
  for (const FormatRow* row : format_table()) {
    ASSERT_FALSE(row->aliases.empty()) << row->name;
    EXPECT_EQ(row->aliases.front(), row->name);
    EXPECT_EQ(find_format(row->name), row);
  }
}

TEST(FormatTable, WriterOptionsTakeTheRowsDefaultsAndRange) {
  const FormatRow* png = find_format("png");
  ASSERT_NE(png, nullptr);
  WriterRequest request;
  EXPECT_EQ(format_option(*png, request, "png-level"), 1);
  request.options["png-level"] = 9;
  EXPECT_EQ(format_option(*png, request, "png-level"), 9);
  request.options["png-level"] = 10;
  try {
    (void)format_option(*png, request, "png-level");
    FAIL() << "expected InvalidSetting";
  } catch (const InvalidSetting& error) {
    EXPECT_EQ(error.subject(), "--png-level");
    EXPECT_EQ(error.message(), "must be 0..9, not 10");
  }
  EXPECT_THROW((void)format_option(*png, request, "quality"), std::logic_error);
  const FormatRow* jpeg = find_format("jpg");
  ASSERT_NE(jpeg, nullptr);
  EXPECT_EQ(format_option(*jpeg, WriterRequest{}, "quality"), 92);

  // A row that only reads has no writer to make.
  const FormatRow* pfm = find_format("pfm");
  ASSERT_NE(pfm, nullptr);
  EXPECT_FALSE(pfm->writes());
  MemorySink sink;
  EXPECT_THROW((void)make_image_writer(sink, *pfm, WriterRequest{}), Unsupported);
}

}  // namespace
}  // namespace wardtone
