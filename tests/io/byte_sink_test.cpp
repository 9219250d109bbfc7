// SPDX-License-Identifier: MIT
#include "support/append_only_sink.hpp"
#include "wardtone/io/byte_sink.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "wardtone/formats/png.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::TemporaryDirectory;

using testing::AppendOnlySink;

std::string message_of_logic_error(void (*action)(ByteSink&), ByteSink& sink) {
  try {
    action(sink);
  } catch (const std::logic_error& error) {
    return error.what();
  }
  return "(nothing thrown)";
}

TEST(ByteSink, SequentialByDefaultAndTellAndSeekNameTheSink) {
  AppendOnlySink sink;
  const ByteSink& base = sink;
  EXPECT_FALSE(base.seekable());
  const std::string tell_message = message_of_logic_error([](ByteSink& s) { (void)s.tell(); }, sink);
  EXPECT_NE(tell_message.find("append-only sink"), std::string::npos) << tell_message;
  const std::string seek_message = message_of_logic_error([](ByteSink& s) { s.seek(0); }, sink);
  EXPECT_NE(seek_message.find("append-only sink"), std::string::npos) << seek_message;
}

TEST(MemorySink, IsNamedMemoryUnlessGivenAName) {
  EXPECT_EQ(MemorySink().name(), "(memory)");
  EXPECT_EQ(MemorySink("thumbnail of room.hdr").name(), "thumbnail of room.hdr");
}

TEST(MemorySink, AppendsAndTellsItsPosition) {
  MemorySink sink;
  ByteSink& base = sink;
  EXPECT_TRUE(base.seekable());
  EXPECT_EQ(base.tell(), 0u);
  base.write("0123", 4);
  base.write("456789", 6);
  EXPECT_EQ(base.tell(), 10u);
  EXPECT_EQ(sink.bytes(), "0123456789");
}

TEST(MemorySink, SeeksBackAndOverwrites) {
  MemorySink sink;
  sink.write("0123456789", 10);
  sink.seek(2);
  EXPECT_EQ(sink.tell(), 2u);
  sink.write("ab", 2);
  EXPECT_EQ(sink.tell(), 4u);
  EXPECT_EQ(sink.bytes(), "01ab456789");
  sink.write("c", 1);  // the next write continues from there
  EXPECT_EQ(sink.bytes(), "01abc56789");
  sink.seek(0);
  sink.write("", 0);
  EXPECT_EQ(sink.tell(), 0u);
  EXPECT_EQ(sink.bytes(), "01abc56789");
  sink.seek(10);
  sink.write("!", 1);
  EXPECT_EQ(sink.bytes(), "01abc56789!");
  EXPECT_EQ(sink.tell(), 11u);
}

TEST(MemorySink, AnOverwriteThatRunsPastTheEndGrowsTheBytes) {
  MemorySink sink;
  sink.write("abcdef", 6);
  sink.seek(4);
  sink.write("XYZW", 4);
  EXPECT_EQ(sink.bytes(), "abcdXYZW");
  EXPECT_EQ(sink.tell(), 8u);
  sink.write("+", 1);
  EXPECT_EQ(sink.bytes(), "abcdXYZW+");
}

TEST(MemorySink, AWritePastTheEndFillsTheGapWithZeros) {
  MemorySink sink;
  sink.write("ab", 2);
  sink.seek(5);
  EXPECT_EQ(sink.bytes(), "ab");  // a seek alone writes nothing
  sink.write("c", 1);
  EXPECT_EQ(sink.bytes(), std::string("ab\0\0\0c", 6));
  EXPECT_EQ(sink.tell(), 6u);
}

// --- writers: the same picture to memory and to a file, byte for byte ---

radiance::WriterSettings radiance_settings(std::int64_t width, std::int64_t height) {
  radiance::WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.exposure = 0.5;
  settings.header_lines = {"SOFTWARE=wardtone test"};
  return settings;
}

std::vector<float> radiance_picture(std::int64_t width, std::int64_t height) {
  std::vector<float> rgb(static_cast<std::size_t>(width * height * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i)
    rgb[i] = (i / 3) % 7 < 3 ? 12.5f : 0.01f * static_cast<float>(i % 1000);  // runs and literals
  return rgb;
}

void write_radiance(ByteSink& sink, const radiance::WriterSettings& settings, const std::vector<float>& rgb) {
  auto writer = radiance::make_writer(sink, settings);
  const auto row_floats = static_cast<std::size_t>(settings.width) * 3;
  for (std::int64_t y = 0; y < settings.height; ++y)
    writer->write_row(std::as_bytes(std::span(rgb).subspan(static_cast<std::size_t>(y) * row_floats, row_floats)));
  writer->finish();
}

TEST(ByteSinkWriters, RadianceWritesTheSameBytesToMemoryAndToAFile) {
  TemporaryDirectory directory;
  // 40 wide: new RLE; 5 wide: flat scanlines.
  for (const std::int64_t width : {std::int64_t{40}, std::int64_t{5}}) {
    const auto settings = radiance_settings(width, 6);
    const auto rgb = radiance_picture(width, 6);
    const auto file = directory / ("picture" + std::to_string(width) + ".hdr");
    {
      OutputFile output(file.string());
      write_radiance(output, settings, rgb);
      output.commit();
    }
    MemorySink memory;
    write_radiance(memory, settings, rgb);
    EXPECT_FALSE(memory.bytes().empty());
    EXPECT_EQ(memory.bytes(), read_file(file)) << "width " << width;
    EXPECT_EQ(memory.bytes().rfind("#?RADIANCE\n", 0), 0u);
  }
}

TEST(ByteSinkWriters, RadianceWritesToASequentialSink) {
  MemorySink memory;
  AppendOnlySink sequential;
  const auto settings = radiance_settings(12, 3);
  const auto rgb = radiance_picture(12, 3);
  write_radiance(memory, settings, rgb);
  EXPECT_NO_THROW(write_radiance(sequential, settings, rgb));
  EXPECT_EQ(sequential.bytes(), memory.bytes());
}

TEST(ByteSinkWriters, PngWritesTheSameBytesToMemoryAndToAFile) {
  TemporaryDirectory directory;
  png::WriterSettings settings;
  settings.width = 19;
  settings.height = 7;
  settings.text = {{"Software", "wardtone test"}};
  std::vector<std::uint8_t> rgb(19 * 7 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 37 % 251);
  const auto write = [&](ByteSink& sink) {
    auto writer = png::make_writer(sink, settings);
    for (std::size_t y = 0; y < 7; ++y) writer->write_row(std::as_bytes(std::span(rgb).subspan(y * 19 * 3, 19 * 3)));
    writer->finish();
  };
  {
    OutputFile output((directory / "picture.png").string());
    write(output);
    output.commit();
  }
  MemorySink memory;
  write(memory);
  EXPECT_FALSE(memory.bytes().empty());
  EXPECT_EQ(memory.bytes(), read_file(directory / "picture.png"));
}

}  // namespace
}  // namespace wardtone
