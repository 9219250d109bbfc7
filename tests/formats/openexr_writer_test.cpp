// SPDX-License-Identifier: MIT
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfChromaticities.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/append_only_sink.hpp"
#include "support/exr_fixture.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/openexr.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone::openexr {
namespace {

namespace fs = std::filesystem;

class OpenExrWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() / ("wardtone-exr-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  fs::path directory_;
};

std::span<const std::byte> bytes_of(const std::vector<float>& row) { return std::as_bytes(std::span(row)); }

// Writes `rgb` (width * height * 3 floats, top row first) to `output`.
void write_picture(ByteSink& output, std::int64_t width, std::int64_t height, const std::vector<float>& rgb,
                   const WriterSettings& extra = {}) {
  WriterSettings settings = extra;
  settings.width = width;
  settings.height = height;
  auto writer = make_writer(output, settings);
  EXPECT_EQ(writer->sample_type(), SampleType::float32);
  const auto row_floats = static_cast<std::size_t>(width * 3);
  for (std::int64_t y = 0; y < height; ++y) {
    const std::vector<float> row(rgb.begin() + static_cast<std::ptrdiff_t>(y * width * 3),
                                 rgb.begin() + static_cast<std::ptrdiff_t>(y * width * 3 + row_floats));
    writer->write_row(bytes_of(row));
  }
  writer->finish();
}

// Writes `rgb` to `file`.
void write_picture(const std::string& file, std::int64_t width, std::int64_t height, const std::vector<float>& rgb,
                   const WriterSettings& extra = {}) {
  OutputFile output(file, OutputAccess::seekable);
  write_picture(output, width, height, rgb, extra);
  output.commit();
}

// Half keeps 11 significant bits; below 2^-14 its steps are 2^-24.
double half_tolerance(double v) { return std::abs(v) * std::ldexp(1.0, -11) + std::ldexp(1.0, -24); }

TEST_F(OpenExrWriterTest, RoundTripsThroughOpenExrAndTheReader) {
  const std::int64_t width = 5, height = 3;
  std::vector<float> rgb(width * height * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.013f * static_cast<float>(i * i);
  rgb[0] = 1234.5f;  // far above 1
  rgb[4] = 1.0e-5f;  // a half denormal
  rgb[8] = 0.0f;
  rgb[17] = -0.75f;
  WriterSettings settings;
  settings.attributes = {{"software", "wardtone test"}, {"comments", "a round trip"}};
  const std::string file = path("out.exr");
  write_picture(file, width, height, rgb, settings);

  // Independent reading: OpenEXR's RGBA interface, and the header as written.
  Imf::Header header;
  const testing::RgbPicture reference = testing::rgba_reference(file, &header);
  ASSERT_EQ(reference.width, width);
  ASSERT_EQ(reference.height, height);
  EXPECT_EQ(header.compression(), Imf::ZIP_COMPRESSION);
  EXPECT_EQ(header.lineOrder(), Imf::INCREASING_Y);
  EXPECT_FALSE(header.hasTileDescription());
  int channels = 0;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it, ++channels)
    EXPECT_EQ(it.channel().type, Imf::HALF) << it.name();
  EXPECT_EQ(channels, 3);
  EXPECT_NE(header.channels().findChannel("R"), nullptr);
  EXPECT_NE(header.channels().findChannel("G"), nullptr);
  EXPECT_NE(header.channels().findChannel("B"), nullptr);
  ASSERT_TRUE(Imf::hasChromaticities(header));
  const Imf::Chromaticities rec709;  // OpenEXR's default: Rec.709 with D65
  EXPECT_EQ(Imf::chromaticities(header).red, rec709.red);
  EXPECT_EQ(Imf::chromaticities(header).green, rec709.green);
  EXPECT_EQ(Imf::chromaticities(header).blue, rec709.blue);
  EXPECT_EQ(Imf::chromaticities(header).white, rec709.white);
  const auto* software = header.findTypedAttribute<Imf::StringAttribute>("software");
  const auto* comments = header.findTypedAttribute<Imf::StringAttribute>("comments");
  ASSERT_NE(software, nullptr);
  ASSERT_NE(comments, nullptr);
  EXPECT_EQ(software->value(), "wardtone test");
  EXPECT_EQ(comments->value(), "a round trip");

  auto reader = open_reader(InputFile::open(file));
  EXPECT_EQ(reader->info().width, width);
  EXPECT_EQ(reader->info().software, "wardtone test");
  EXPECT_FALSE(reader->info().absolute);
  EXPECT_EQ(reader->info().primaries.green.x, srgb_primaries.green.x);
  EXPECT_EQ(reader->info().primaries.white.x, srgb_primaries.white.x);
  const testing::RgbPicture ours = testing::read_picture(*reader);

  for (std::size_t i = 0; i < rgb.size(); ++i) {
    EXPECT_NEAR(reference.rgb[i], rgb[i], half_tolerance(rgb[i])) << i;
    EXPECT_EQ(ours.rgb[i], reference.rgb[i]) << i;
  }
  EXPECT_GT(reference.rgb[4], 0.0f);     // the tiny value survives as a denormal
  EXPECT_EQ(reference.rgb[0], 1234.0f);  // 1234.5 rounds to even at half precision (step 1)
}

TEST_F(OpenExrWriterTest, FiniteValuesBeyondHalfStayFinite) {
  const std::vector<float> rgb{
      1.0e6f,  -1.0e6f, 65504.0f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
      70000.0f};
  const std::string file = path("range.exr");
  write_picture(file, 2, 1, rgb);
  const testing::RgbPicture back = testing::rgba_reference(file);
  EXPECT_EQ(back.rgb[0], 65504.0f);
  EXPECT_EQ(back.rgb[1], -65504.0f);
  EXPECT_EQ(back.rgb[2], 65504.0f);
  EXPECT_EQ(back.rgb[3], std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(back.rgb[4]));
  EXPECT_EQ(back.rgb[5], 65504.0f);
}

TEST_F(OpenExrWriterTest, RowsAreEncodedAsTheyArrive) {
  const std::int64_t width = 512, height = 64;
  const std::string file = path("stream.exr");
  OutputFile output(file, OutputAccess::seekable);
  auto writer = make_writer(output, WriterSettings{width, height, {}});
  const std::uint64_t after_header = output.tell();
  std::mt19937 random(7);
  std::uniform_real_distribution<float> noise(0.0f, 100.0f);
  std::vector<float> row(static_cast<std::size_t>(width * 3));
  for (int y = 0; y < 48; ++y) {
    for (float& v : row) v = noise(random);
    writer->write_row(bytes_of(row));
  }
  // Three 16-row ZIP blocks of noise are out already; a writer that held
  // the picture until finish() would show only the header.
  const std::uint64_t after_48_rows = output.tell();
  EXPECT_GT(after_48_rows, after_header + 3 * 16 * 512 * 3);
  for (int y = 48; y < height; ++y) writer->write_row(bytes_of(row));
  writer->finish();
  output.commit();
  EXPECT_GT(fs::file_size(file), after_48_rows);
  EXPECT_EQ(testing::rgba_reference(file).height, height);
}

TEST_F(OpenExrWriterTest, ChecksItsUse) {
  const std::string file = path("misuse.exr");
  OutputFile output(file, OutputAccess::seekable);
  EXPECT_THROW(make_writer(output, WriterSettings{0, 4, {}}), std::invalid_argument);
  EXPECT_THROW(make_writer(output, WriterSettings{4, 4, {{"channels", "x"}}}), std::invalid_argument);
  EXPECT_THROW(make_writer(output, WriterSettings{4, 4, {{"", "x"}}}), std::invalid_argument);
  EXPECT_THROW(make_writer(output, WriterSettings{4, 4, {{"a", "x"}, {"a", "y"}}}), std::invalid_argument);

  auto writer = make_writer(output, WriterSettings{4, 2, {}});
  const std::vector<float> row(4 * 3, 0.5f), short_row(4 * 3 - 1, 0.5f);
  EXPECT_THROW(writer->write_row(bytes_of(short_row)), std::invalid_argument);
  writer->write_row(bytes_of(row));
  EXPECT_THROW(writer->finish(), std::logic_error);
  writer->write_row(bytes_of(row));
  EXPECT_THROW(writer->write_row(bytes_of(row)), std::logic_error);
  writer->finish();
  EXPECT_THROW(writer->finish(), std::logic_error);
}

using testing::AppendOnlySink;

// The offset table is written last, at the start: a sink that cannot seek is
// refused before anything is written, with a message naming it.
TEST_F(OpenExrWriterTest, ASinkThatCannotSeekIsRefused) {
  const std::string file = path("sequential.exr");
  {
    OutputFile output(file, OutputAccess::sequential);
    try {
      make_writer(output, WriterSettings{4, 1, {}});
      ADD_FAILURE() << "a sequential OutputFile was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(file), std::string::npos) << error.what();
    }
    EXPECT_EQ(output.tell(), 0u);
  }
  EXPECT_FALSE(fs::exists(file));
  AppendOnlySink sink;
  try {
    make_writer(sink, WriterSettings{4, 1, {}});
    ADD_FAILURE() << "an append-only sink was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("append-only sink"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(sink.bytes().empty());
}

// The same picture to memory and to a file: the same bytes, the offset
// table that OpenEXR seeks back to included. 40 rows: three ZIP blocks, the
// last one short.
TEST_F(OpenExrWriterTest, WritesTheSameBytesToMemoryAndToAFile) {
  const std::int64_t width = 37, height = 40;
  std::mt19937 random(3);
  std::uniform_real_distribution<float> value(0.0f, 50.0f);
  std::vector<float> rgb(static_cast<std::size_t>(width * height * 3));
  for (float& v : rgb) v = value(random);
  const WriterSettings extra{0, 0, {{"software", "wardtone test"}, {"comments", "memory and file"}}};
  const std::string file = path("same.exr");
  write_picture(file, width, height, rgb, extra);
  MemorySink memory("memory.exr");
  write_picture(memory, width, height, rgb, extra);
  EXPECT_GT(memory.bytes().size(), 1000u);
  EXPECT_LE(memory.tell(), memory.bytes().size());
  std::ifstream in(file, std::ios::binary);
  const std::string from_file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(memory.bytes(), from_file);
}

TEST_F(OpenExrWriterTest, ErrorsNameTheSink) {
  MemorySink memory("picture in memory");
  try {
    make_writer(memory, WriterSettings{std::int64_t{1} << 31, 4, {}});
    ADD_FAILURE() << "2^31 pixels wide was accepted";
  } catch (const LimitExceeded& error) {
    EXPECT_EQ(error.subject(), "picture in memory");
  }
}

}  // namespace
}  // namespace wardtone::openexr
