// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wardtone/core/errors.hpp"
#include "wardtone/formats/ppm.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone::ppm {
namespace {

namespace fs = std::filesystem;

class PpmWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() / ("wardtone-ppm-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  fs::path directory_;
};

// Samples that differ from pixel to pixel and channel to channel, with
// distinct high and low bytes at 16 bits so that a byte-order slip shows.
template <typename Sample>
std::vector<Sample> pattern(std::int64_t width, std::int64_t height, bool equal_channels) {
  std::vector<Sample> samples(static_cast<std::size_t>(width * height * 3));
  std::uint32_t state = 2024;
  for (std::size_t i = 0; i < samples.size(); i += 3) {
    for (std::size_t c = 0; c < 3; ++c) {
      state = state * 1103515245u + 12345u;
      samples[i + c] = static_cast<Sample>(state >> (sizeof(Sample) == 1 ? 24 : 16));
    }
    if (equal_channels) samples[i + 1] = samples[i + 2] = samples[i];
  }
  samples[0] = 0;
  samples[3] = static_cast<Sample>(~Sample{0});
  if (sizeof(Sample) == 2) samples[6] = static_cast<Sample>(0x12ab);
  if (equal_channels) {
    for (std::size_t p : {0, 3, 6}) samples[p + 1] = samples[p + 2] = samples[p];
  }
  return samples;
}

template <typename Sample>
void write_picture(ByteSink& output, const WriterSettings& settings, const std::vector<Sample>& samples) {
  auto writer = make_writer(output, settings);
  EXPECT_EQ(writer->sample_type(), sizeof(Sample) == 2 ? SampleType::uint16 : SampleType::uint8);
  const auto row_samples = static_cast<std::size_t>(settings.width) * 3;
  for (std::int64_t y = 0; y < settings.height; ++y) {
    std::span<const Sample> row(samples.data() + static_cast<std::size_t>(y) * row_samples, row_samples);
    writer->write_row(std::as_bytes(row));
  }
  writer->finish();
}

template <typename Sample>
void write_picture(const std::string& file, const WriterSettings& settings, const std::vector<Sample>& samples) {
  OutputFile output(file);
  write_picture(output, settings, samples);
  output.commit();
}

std::string file_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A Netpbm parse by hand, strict about the layout this writer promises:
// magic, comment lines, "W H", maxval, each ending in LF.
struct ParsedNetpbm {
  std::string magic;
  std::vector<std::string> comments;  // without the "# "
  std::int64_t width = 0, height = 0;
  int maxval = 0;
  std::vector<std::uint16_t> samples;  // as stored, big-endian pairs combined
  std::size_t raster_bytes = 0;
};

ParsedNetpbm parse_netpbm(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ParsedNetpbm parsed;
  std::size_t at = 0;
  auto line = [&] {
    const std::size_t end = bytes.find('\n', at);
    if (end == std::string::npos) throw std::runtime_error("header line without LF");
    std::string text = bytes.substr(at, end - at);
    at = end + 1;
    return text;
  };
  parsed.magic = line();
  std::string text = line();
  while (!text.empty() && text[0] == '#') {
    parsed.comments.push_back(text.size() > 1 && text[1] == ' ' ? text.substr(2) : text.substr(1));
    text = line();
  }
  const std::size_t space = text.find(' ');
  parsed.width = std::stoll(text.substr(0, space));
  parsed.height = std::stoll(text.substr(space + 1));
  parsed.maxval = std::stoi(line());
  const std::size_t channels = parsed.magic == "P6" ? 3 : 1;
  const std::size_t sample_bytes = parsed.maxval > 255 ? 2 : 1;
  parsed.raster_bytes = bytes.size() - at;
  const std::size_t count = static_cast<std::size_t>(parsed.width * parsed.height) * channels;
  if (parsed.raster_bytes != count * sample_bytes)
    throw std::runtime_error("raster size " + std::to_string(parsed.raster_bytes));
  for (std::size_t i = 0; i < count; ++i) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + at + i * sample_bytes);
    parsed.samples.push_back(sample_bytes == 2 ? static_cast<std::uint16_t>((p[0] << 8) | p[1]) : p[0]);
  }
  return parsed;
}

WriterSettings settings_for(std::int64_t width, std::int64_t height, int bits, bool grey, std::string comment = "") {
  WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.bits = bits;
  settings.grey = grey;
  settings.comment = std::move(comment);
  return settings;
}

TEST_F(PpmWriterTest, EightBitRgbRoundTripsEverySample) {
  const auto samples = pattern<std::uint8_t>(7, 5, false);
  write_picture(path("a.ppm"), settings_for(7, 5, 8, false, "wardtone test"), samples);
  const ParsedNetpbm parsed = parse_netpbm(path("a.ppm"));
  EXPECT_EQ(parsed.magic, "P6");
  EXPECT_EQ(parsed.comments, std::vector<std::string>{"wardtone test"});
  EXPECT_EQ(parsed.width, 7);
  EXPECT_EQ(parsed.height, 5);
  EXPECT_EQ(parsed.maxval, 255);
  ASSERT_EQ(parsed.samples.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) ASSERT_EQ(parsed.samples[i], samples[i]) << "sample " << i;
}

TEST_F(PpmWriterTest, SixteenBitRgbIsBigEndianWithMaxval65535) {
  const auto samples = pattern<std::uint16_t>(4, 3, false);
  write_picture(path("a.ppm"), settings_for(4, 3, 16, false), samples);
  const ParsedNetpbm parsed = parse_netpbm(path("a.ppm"));
  EXPECT_EQ(parsed.magic, "P6");
  EXPECT_TRUE(parsed.comments.empty());
  EXPECT_EQ(parsed.maxval, 65535);
  EXPECT_EQ(parsed.raster_bytes, 4u * 3 * 3 * 2);
  ASSERT_EQ(parsed.samples.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) ASSERT_EQ(parsed.samples[i], samples[i]) << "sample " << i;
  EXPECT_EQ(parsed.samples[6], 0x12ab);  // stored as 12 ab, most significant first
}

TEST_F(PpmWriterTest, GreyWritesP5WithTheFirstSampleOfEachTriple) {
  for (int bits : {8, 16}) {
    SCOPED_TRACE(bits);
    const std::string file = path("grey" + std::to_string(bits) + ".pgm");
    std::vector<std::uint16_t> expected;
    if (bits == 8) {
      const auto samples = pattern<std::uint8_t>(6, 4, true);
      write_picture(file, settings_for(6, 4, 8, true), samples);
      for (std::size_t i = 0; i < samples.size(); i += 3) expected.push_back(samples[i]);
    } else {
      auto samples = pattern<std::uint16_t>(6, 4, true);
      samples[1] = 7;  // the writer keeps the first channel, whatever the others hold
      write_picture(file, settings_for(6, 4, 16, true), samples);
      for (std::size_t i = 0; i < samples.size(); i += 3) expected.push_back(samples[i]);
    }
    const ParsedNetpbm parsed = parse_netpbm(file);
    EXPECT_EQ(parsed.magic, "P5");
    EXPECT_EQ(parsed.width, 6);
    EXPECT_EQ(parsed.height, 4);
    EXPECT_EQ(parsed.maxval, bits == 8 ? 255 : 65535);
    EXPECT_EQ(parsed.samples, expected);
  }
}

TEST_F(PpmWriterTest, EveryCommentLineBecomesItsOwnCommentLine) {
  const auto samples = pattern<std::uint8_t>(2, 2, false);
  write_picture(path("a.ppm"), settings_for(2, 2, 8, false, "wardtone 1.0\nLdmax=100\r\n\nm=0.25\rend\n"), samples);
  const ParsedNetpbm parsed = parse_netpbm(path("a.ppm"));
  EXPECT_EQ(parsed.comments, (std::vector<std::string>{"wardtone 1.0", "Ldmax=100", "", "m=0.25", "end"}));
  EXPECT_EQ(parsed.width, 2);
  ASSERT_EQ(parsed.samples.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) EXPECT_EQ(parsed.samples[i], samples[i]);

  // The exact bytes of the header, so that no other reader is needed to trust it.
  std::ifstream in(path("a.ppm"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = "P6\n# wardtone 1.0\n# Ldmax=100\n#\n# m=0.25\n# end\n2 2\n255\n";
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  EXPECT_EQ(bytes.size(), header.size() + 12);
}

TEST_F(PpmWriterTest, WritesTheSameBytesToMemoryAndToAFile) {
  const auto eight = pattern<std::uint8_t>(7, 5, false);
  const auto sixteen = pattern<std::uint16_t>(7, 5, true);
  for (const bool grey : {false, true}) {
    SCOPED_TRACE(grey ? "grey" : "rgb");
    const auto settings8 = settings_for(7, 5, 8, grey, "wardtone test\nsecond line");
    write_picture(path("a8.ppm"), settings8, eight);
    MemorySink memory8;
    write_picture(memory8, settings8, eight);
    EXPECT_EQ(memory8.bytes(), file_bytes(path("a8.ppm")));
    EXPECT_EQ(memory8.bytes().rfind(grey ? "P5\n# wardtone test\n" : "P6\n# wardtone test\n", 0), 0u);

    const auto settings16 = settings_for(7, 5, 16, grey);
    write_picture(path("a16.ppm"), settings16, sixteen);
    MemorySink memory16;
    write_picture(memory16, settings16, sixteen);
    EXPECT_EQ(memory16.bytes(), file_bytes(path("a16.ppm")));
    EXPECT_EQ(memory16.bytes().size(),
              std::string(grey ? "P5\n7 5\n65535\n" : "P6\n7 5\n65535\n").size() + 7 * 5 * (grey ? 1 : 3) * 2);
  }
}

TEST_F(PpmWriterTest, ErrorsNameTheSink) {
  MemorySink memory("picture in memory");
  try {
    make_writer(memory, settings_for(2, 2, 12, false));
    ADD_FAILURE() << "12 bits were accepted";
  } catch (const Unsupported& error) {
    EXPECT_EQ(error.subject(), "picture in memory");
  }
  try {
    make_writer(memory, settings_for(std::int64_t{1} << 32, 1, 8, false));
    ADD_FAILURE() << "2^32 pixels wide was accepted";
  } catch (const LimitExceeded& error) {
    EXPECT_EQ(error.subject(), "picture in memory");
  }
  EXPECT_TRUE(memory.bytes().empty());
}

TEST_F(PpmWriterTest, BadSettingsAreRefused) {
  OutputFile output(path("a.ppm"));
  EXPECT_THROW(make_writer(output, settings_for(0, 2, 8, false)), std::invalid_argument);
  EXPECT_THROW(make_writer(output, settings_for(2, -1, 8, false)), std::invalid_argument);
  EXPECT_THROW(make_writer(output, settings_for(2, 2, 12, false)), Unsupported);
  EXPECT_THROW(make_writer(output, settings_for(std::int64_t{1} << 32, 1, 8, false)), LimitExceeded);
}

TEST_F(PpmWriterTest, RowsMustMatchTheSettings) {
  OutputFile output(path("a.ppm"));
  auto writer = make_writer(output, settings_for(2, 1, 16, false));
  const std::vector<std::uint16_t> short_row(5), row(6);
  EXPECT_THROW(writer->write_row(std::as_bytes(std::span(short_row))), std::invalid_argument);
  EXPECT_THROW(writer->finish(), std::logic_error);  // no rows yet
  writer->write_row(std::as_bytes(std::span(row)));
  EXPECT_THROW(writer->write_row(std::as_bytes(std::span(row))), std::logic_error);
  writer->finish();
  EXPECT_THROW(writer->finish(), std::logic_error);
}

}  // namespace
}  // namespace wardtone::ppm
