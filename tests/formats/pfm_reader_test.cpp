// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/shared_data.hpp"
#include "wardtone/core/errors.hpp"
#include "formats/pfm/pfm_detail.hpp"
#include "wardtone/formats/pfm.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone::pfm {
namespace {

namespace fs = std::filesystem;

// A value that names its pixel and channel, exact in binary32: display
// column x, display row y, channel c.
float coordinate_value(std::int64_t x, std::int64_t y, int c) {
  return static_cast<float>(x) + 16.0f * static_cast<float>(y) + 1024.0f * static_cast<float>(c) + 0.25f;
}

void append_float(std::vector<std::uint8_t>& bytes, std::uint32_t bits, bool little_endian) {
  for (int i = 0; i < 4; ++i) {
    const int shift = little_endian ? 8 * i : 8 * (3 - i);
    bytes.push_back(static_cast<std::uint8_t>(bits >> shift));
  }
}

// A PFM file: `header` as given, then the samples of `display` (rows top to
// bottom, `channels` samples per pixel) stored bottom row first.
std::vector<std::uint8_t> make_pfm(const std::string& header, std::int64_t width, std::int64_t height, int channels,
                                   const std::vector<std::uint32_t>& display, bool little_endian) {
  std::vector<std::uint8_t> bytes(header.begin(), header.end());
  const auto row_samples = static_cast<std::size_t>(width * channels);
  for (std::int64_t file_row = 0; file_row < height; ++file_row) {
    const auto display_row = static_cast<std::size_t>(height - 1 - file_row);
    for (std::size_t i = 0; i < row_samples; ++i)
      append_float(bytes, display[display_row * row_samples + i], little_endian);
  }
  return bytes;
}

std::vector<std::uint32_t> coordinate_samples(std::int64_t width, std::int64_t height, int channels) {
  std::vector<std::uint32_t> samples;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      for (int c = 0; c < channels; ++c) samples.push_back(std::bit_cast<std::uint32_t>(coordinate_value(x, y, c)));
  return samples;
}

std::string header_for(const char* magic, std::int64_t width, std::int64_t height, const char* scale) {
  return std::string(magic) + "\n" + std::to_string(width) + " " + std::to_string(height) + "\n" + scale + "\n";
}

// The reader reads `bytes` in place: they must outlive it.
std::unique_ptr<ImageReader> open_memory(const std::vector<std::uint8_t>& bytes,
                                         std::size_t band_bytes = detail::default_band_bytes) {
  return detail::open_reader(InputFile::from_memory("memory.pfm", bytes.data(), bytes.size()), band_bytes);
}

// Every row in display order, as delivered.
std::vector<float> read_all(ImageReader& reader) {
  const auto width = static_cast<std::size_t>(reader.info().width);
  std::vector<float> all;
  std::vector<float> row(width * 3);
  for (std::int64_t y = 0; y < reader.info().height; ++y) {
    reader.read_row(row);
    all.insert(all.end(), row.begin(), row.end());
  }
  return all;
}

std::vector<float> expected_coordinates(std::int64_t width, std::int64_t height, bool grey) {
  std::vector<float> expected;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) expected.push_back(coordinate_value(x, y, grey ? 0 : c));
  return expected;
}

template <class Error>
std::string open_error(const std::vector<std::uint8_t>& bytes) {
  try {
    open_memory(bytes);
  } catch (const Error& error) {
    EXPECT_EQ(error.subject(), "memory.pfm");
    return error.what();
  } catch (const std::exception& other) {
    ADD_FAILURE() << "wrong exception: " << other.what();
    return {};
  }
  ADD_FAILURE() << "no error";
  return {};
}

std::vector<std::uint8_t> bytes_of(const std::string& text) { return {text.begin(), text.end()}; }

TEST(PfmReader, ColourLittleEndianArrivesTopRowFirst) {
  const auto bytes = make_pfm(header_for("PF", 3, 2, "-1.0"), 3, 2, 3, coordinate_samples(3, 2, 3), true);
  auto reader = open_memory(bytes);
  EXPECT_EQ(reader->info().width, 3);
  EXPECT_EQ(reader->info().height, 2);
  EXPECT_EQ(read_all(*reader), expected_coordinates(3, 2, false));
}

TEST(PfmReader, ColourBigEndianArrivesTopRowFirst) {
  const auto bytes = make_pfm(header_for("PF", 3, 2, "1.0"), 3, 2, 3, coordinate_samples(3, 2, 3), false);
  auto reader = open_memory(bytes);
  EXPECT_EQ(read_all(*reader), expected_coordinates(3, 2, false));
}

TEST(PfmReader, GreyIsReplicatedIntoThreeChannelsInBothByteOrders) {
  for (bool little_endian : {true, false}) {
    SCOPED_TRACE(little_endian ? "little-endian" : "big-endian");
    const auto bytes = make_pfm(header_for("Pf", 2, 3, little_endian ? "-1" : "1"), 2, 3, 1,
                                coordinate_samples(2, 3, 1), little_endian);
    auto reader = open_memory(bytes);
    EXPECT_EQ(reader->info().width, 2);
    EXPECT_EQ(reader->info().height, 3);
    EXPECT_EQ(read_all(*reader), expected_coordinates(2, 3, true));
  }
}

TEST(PfmReader, InfoSaysRelativeSrgbPfm) {
  const auto bytes = make_pfm(header_for("PF", 1, 1, "-1.0"), 1, 1, 3, coordinate_samples(1, 1, 3), true);
  auto reader = open_memory(bytes);
  const ImageInfo& info = reader->info();
  EXPECT_EQ(info.format, "pfm");
  EXPECT_FALSE(info.absolute);
  EXPECT_EQ(info.to_absolute, (Vec3{1.0, 1.0, 1.0}));
  EXPECT_EQ(info.primaries.green.x, srgb_primaries.green.x);
  EXPECT_EQ(info.primaries.white.x, srgb_primaries.white.x);
  EXPECT_EQ(info.primaries.white.y, srgb_primaries.white.y);
  EXPECT_TRUE(info.warnings.empty());
}

TEST(PfmReader, BandsOfAnySizeGiveTheSameRowsAndRestartRereads) {
  constexpr std::int64_t width = 5, height = 7;
  const auto bytes =
      make_pfm(header_for("PF", width, height, "-1.0"), width, height, 3, coordinate_samples(width, height, 3), true);
  const std::size_t row_bytes = width * 3 * 4;
  const auto expected = expected_coordinates(width, height, false);
  // Below one row, one row, a non-divisor of the height, and the whole picture.
  for (std::size_t band_bytes : {std::size_t{1}, row_bytes, 3 * row_bytes, 100 * row_bytes}) {
    SCOPED_TRACE("band of " + std::to_string(band_bytes) + " bytes");
    auto reader = open_memory(bytes, band_bytes);
    std::vector<float> row(width * 3);
    reader->read_row(row);
    reader->read_row(row);
    reader->restart();
    EXPECT_EQ(read_all(*reader), expected);
    reader->restart();
    EXPECT_EQ(read_all(*reader), expected);
  }
}

TEST(PfmReader, SpecialValuesArriveBitForBit) {
  const std::vector<std::uint32_t> special = {
      0x7fc00000u,  // quiet NaN
      0x7f800001u,  // signalling NaN with a payload
      0xffc12345u,  // negative NaN with a payload
      0x7f800000u,  // +Inf
      0xff800000u,  // -Inf
      0x80000000u,  // -0
      0x00000001u,  // smallest subnormal
      0x7f7fffffu,  // largest finite
      0xc0490fdbu,  // -pi
  };
  for (bool little_endian : {true, false}) {
    const auto bytes = make_pfm(
        header_for("PF", 3, 3, little_endian ? "-1.0" : "1.0"), 3, 3, 3,
        [&] {
          std::vector<std::uint32_t> all;
          for (int i = 0; i < 3; ++i) all.insert(all.end(), special.begin(), special.end());
          return all;
        }(),
        little_endian);
    auto reader = open_memory(bytes);
    const auto values = read_all(*reader);
    ASSERT_EQ(values.size(), 27u);
    for (std::size_t i = 0; i < values.size(); ++i)
      EXPECT_EQ(std::bit_cast<std::uint32_t>(values[i]), special[i % special.size()]) << "sample " << i;
  }
}

TEST(PfmReader, HeaderFieldsMaySitOnOneLineOrBeSeparatedByRunsOfWhitespace) {
  for (const std::string header :
       {"PF 3 2 -1\n", "PF\n\n3\t 2\r\n  -1.0 ", "PF\n3 2\n-1e0\n", "PF\n3 2\n-1.000000\n"}) {
    SCOPED_TRACE(header);
    const auto bytes = make_pfm(header, 3, 2, 3, coordinate_samples(3, 2, 3), true);
    auto reader = open_memory(bytes);
    EXPECT_EQ(read_all(*reader), expected_coordinates(3, 2, false));
    EXPECT_TRUE(reader->info().warnings.empty());
  }
  const auto plus_bytes = make_pfm("PF\n3 2\n+1.0\n", 3, 2, 3, coordinate_samples(3, 2, 3), false);
  auto plus = open_memory(plus_bytes);
  EXPECT_EQ(read_all(*plus), expected_coordinates(3, 2, false));
}

TEST(PfmReader, OnlyOneWhitespaceByteEndsTheHeader) {
  // First samples whose first stored byte is LF, then space: a reader that
  // skipped whitespace after the scale would shift every sample.
  const std::vector<std::uint32_t> samples = {0x3f80000au, 0x3f800020u, 0x0000000du};
  const auto bytes = make_pfm("Pf\n3 1\n-1.0\n", 3, 1, 1, samples, true);
  auto reader = open_memory(bytes);
  std::vector<float> row(9);
  reader->read_row(row);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(row[0]), 0x3f80000au);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(row[3]), 0x3f800020u);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(row[6]), 0x0000000du);
  EXPECT_TRUE(reader->info().warnings.empty());
}

TEST(PfmReader, CarriageReturnLineFeedIsTakenOnlyWhenTheSizeSaysSo) {
  // The size fits "\r\n": both bytes end the header.
  const std::vector<std::uint32_t> plain = {0x40000000u, 0x40400000u};
  const auto crlf_bytes = make_pfm("Pf\r\n2 1\r\n-1.0\r\n", 2, 1, 1, plain, true);
  auto crlf = open_memory(crlf_bytes);
  std::vector<float> row(6);
  crlf->read_row(row);
  EXPECT_EQ(row[0], 2.0f);
  EXPECT_EQ(row[3], 3.0f);
  ASSERT_EQ(crlf->info().warnings.size(), 1u);
  EXPECT_NE(crlf->info().warnings[0].find("CR LF"), std::string::npos);

  // The size fits "\r" alone: an LF after it is the first sample's first byte.
  const std::vector<std::uint32_t> starts_with_lf = {0x3f80000au, 0x40400000u};
  const auto cr_bytes = make_pfm("Pf\n2 1\n-1.0\r", 2, 1, 1, starts_with_lf, true);
  auto cr = open_memory(cr_bytes);
  cr->read_row(row);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(row[0]), 0x3f80000au);
  EXPECT_EQ(row[3], 3.0f);
  EXPECT_TRUE(cr->info().warnings.empty());
}

TEST(PfmReader, ScaleMagnitudeIsIgnoredWithAWarning) {
  const auto samples = coordinate_samples(3, 2, 3);
  for (const char* scale : {"2.5", "-2.5"}) {
    SCOPED_TRACE(scale);
    const auto bytes = make_pfm(header_for("PF", 3, 2, scale), 3, 2, 3, samples, scale[0] == '-');
    auto reader = open_memory(bytes);
    EXPECT_EQ(read_all(*reader), expected_coordinates(3, 2, false));
    ASSERT_EQ(reader->info().warnings.size(), 1u);
    EXPECT_EQ(reader->info().warnings[0], "PFM scale 2.5 ignored; use --scale to calibrate");
    EXPECT_FALSE(reader->info().absolute);
    EXPECT_EQ(reader->info().to_absolute, (Vec3{1.0, 1.0, 1.0}));
  }
}

TEST(PfmReader, TrailingBytesAreAWarningNotAnError) {
  auto bytes = make_pfm(header_for("PF", 3, 2, "-1.0"), 3, 2, 3, coordinate_samples(3, 2, 3), true);
  bytes.insert(bytes.end(), {'e', 'x', 't', 'r', 'a'});
  auto reader = open_memory(bytes);
  EXPECT_EQ(read_all(*reader), expected_coordinates(3, 2, false));
  ASSERT_EQ(reader->info().warnings.size(), 1u);
  EXPECT_EQ(reader->info().warnings[0], "5 bytes after the last PFM pixel ignored");
}

TEST(PfmReader, TruncatedPixelsAreCorruptInputSayingWhatIsMissing) {
  auto bytes = make_pfm(header_for("PF", 3, 2, "-1.0"), 3, 2, 3, coordinate_samples(3, 2, 3), true);
  bytes.resize(bytes.size() - 5);
  const std::string message = open_error<CorruptInput>(bytes);
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 72 bytes of pixels, found 67"), std::string::npos) << message;
}

TEST(PfmReader, AbsurdDimensionsInATinyFileFailBeforeAnyAllocation) {
  // 120 GB of claimed pixels in a 24-byte file.
  const std::string huge = open_error<CorruptInput>(bytes_of("PF\n100000 100000\n-1.0\n"));
  EXPECT_NE(huge.find("expected 120000000000 bytes of pixels, found 0"), std::string::npos) << huge;
  EXPECT_NE(open_error<LimitExceeded>(bytes_of("PF\n2147483649 1\n-1.0\n")).find("2^31"), std::string::npos);
  EXPECT_NE(open_error<LimitExceeded>(bytes_of("PF\n1 99999999999999999999999\n-1.0\n")).find("2^31"),
            std::string::npos);
  EXPECT_NE(open_error<LimitExceeded>(bytes_of("Pf\n2147483648 2147483648\n-1.0\n")).find("2^40"), std::string::npos);
}

TEST(PfmReader, ZeroOrNonFiniteScaleIsCorruptInput) {
  for (const char* scale : {"0", "0.0", "-0.0", "nan", "-inf", "inf", "1e999", "abc", "1.0x", "--1", "+-1"}) {
    SCOPED_TRACE(scale);
    auto bytes = make_pfm(header_for("Pf", 1, 1, scale), 1, 1, 1, {0x3f800000u}, true);
    EXPECT_NE(open_error<CorruptInput>(bytes).find("scale"), std::string::npos);
  }
}

TEST(PfmReader, BadMagicOrDimensionsAreCorruptInput) {
  EXPECT_NE(open_error<CorruptInput>(bytes_of("P6\n3 2\n255\n")).find("not a PFM file"), std::string::npos);
  EXPECT_NE(open_error<CorruptInput>(bytes_of("pf\n1 1\n-1.0\n0000")).find("not a PFM file"), std::string::npos);
  EXPECT_NE(open_error<CorruptInput>(bytes_of("PF3 2\n-1.0\n")).find("not a PFM file"), std::string::npos);
  EXPECT_NE(open_error<CorruptInput>(bytes_of("")).find("not a PFM file"), std::string::npos);
  EXPECT_NE(open_error<CorruptInput>(bytes_of("PF\n0 2\n-1.0\n")).find("width is 0"), std::string::npos);
  EXPECT_NE(open_error<CorruptInput>(bytes_of("PF\n3 -2\n-1.0\n")).find("height"), std::string::npos);
  EXPECT_NE(open_error<CorruptInput>(bytes_of("PF\n3.0 2\n-1.0\n")).find("width"), std::string::npos);
  EXPECT_NE(open_error<CorruptInput>(bytes_of("PF\n+3 2\n-1.0\n")).find("width"), std::string::npos);
}

TEST(PfmReader, CommentsAreRefused) {
  const std::string message = open_error<CorruptInput>(bytes_of("PF\n# made by hand\n3 2\n-1.0\n"));
  EXPECT_NE(message.find("no comments"), std::string::npos) << message;
}

TEST(PfmReader, TruncatedHeaderIsCorruptInput) {
  for (const char* text : {"PF\n", "PF\n3", "PF\n3 2", "PF\n3 2\n-1.0"}) {
    SCOPED_TRACE(text);
    EXPECT_NE(open_error<CorruptInput>(bytes_of(text)).find("truncated header"), std::string::npos);
  }
  // Binary junk where a field should be is refused without reading on.
  std::string junk = "PF\n" + std::string(100, '7') + " 1\n-1\n";
  EXPECT_NE(open_error<CorruptInput>(bytes_of(junk)).find("not a number"), std::string::npos);
}

TEST(PfmReader, RowsOfTheWrongSizeOrPastTheEndAreRefused) {
  const auto bytes = make_pfm(header_for("PF", 3, 2, "-1.0"), 3, 2, 3, coordinate_samples(3, 2, 3), true);
  auto reader = open_memory(bytes);
  std::vector<float> short_row(8), row(9);
  EXPECT_THROW(reader->read_row(short_row), std::invalid_argument);
  reader->read_row(row);
  reader->read_row(row);
  EXPECT_THROW(reader->read_row(row), std::logic_error);
}

TEST(PfmReader, LooksLikeWantsTheMagicAndAWhitespace) {
  auto looks = [](const std::string& text) {
    return looks_like(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  };
  EXPECT_TRUE(looks("PF\n3 2"));
  EXPECT_TRUE(looks("Pf 1 1"));
  EXPECT_TRUE(looks("PF\r\n"));
  EXPECT_FALSE(looks("PF"));
  EXPECT_FALSE(looks("PF3"));
  EXPECT_FALSE(looks("pf\n"));
  EXPECT_FALSE(looks("P6\n"));
  EXPECT_FALSE(looks("#?RADIANCE\n"));
}

// Reads from a real file, so that the rows come through InputFile's own
// buffer and seeks rather than from memory.
TEST(PfmReader, ReadsFromAFileOnDisk) {
  const fs::path path = fs::temp_directory_path() / ("wardtone-pfm-" + std::to_string(::getpid()) + ".pfm");
  constexpr std::int64_t width = 301, height = 257;  // rows straddle InputFile's 256 KiB buffer
  const auto bytes =
      make_pfm(header_for("PF", width, height, "1.0"), width, height, 3, coordinate_samples(width, height, 3), false);
  {
    std::ofstream file(path, std::ios::binary);
    file.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  const auto expected = expected_coordinates(width, height, false);
  for (std::size_t band_bytes : {std::size_t{1}, std::size_t{100000}, detail::default_band_bytes}) {
    SCOPED_TRACE(band_bytes);
    auto reader = detail::open_reader(InputFile::open(path.string()), band_bytes);
    EXPECT_EQ(read_all(*reader), expected);
    reader->restart();
    EXPECT_EQ(read_all(*reader), expected);
  }
  fs::remove(path);
}

// ---- Shared data (SOURCES.md §4) ----

// An independent decode: the header split by hand, samples byte-swapped by
// hand, rows indexed bottom-up as stored.
struct RawPfm {
  std::int64_t width = 0, height = 0;
  int channels = 0;
  bool little_endian = false;
  std::string scale;
  std::vector<std::uint8_t> bytes;
  std::size_t data_offset = 0;

  // Display coordinates; grey files have one channel.
  float at(std::int64_t x, std::int64_t display_row, int c) const {
    const std::int64_t file_row = height - 1 - display_row;
    const std::size_t index = static_cast<std::size_t>((file_row * width + x) * channels + c);
    const std::uint8_t* p = bytes.data() + data_offset + 4 * index;
    std::uint8_t ordered[4];
    for (int i = 0; i < 4; ++i) ordered[i] = little_endian ? p[3 - i] : p[i];  // most significant first
    const std::uint32_t bits = (std::uint32_t{ordered[0]} << 24) | (std::uint32_t{ordered[1]} << 16) |
                               (std::uint32_t{ordered[2]} << 8) | std::uint32_t{ordered[3]};
    return std::bit_cast<float>(bits);
  }
};

RawPfm read_raw(const fs::path& path) {
  RawPfm raw;
  std::ifstream file(path, std::ios::binary);
  raw.bytes.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  std::vector<std::string> fields;
  std::size_t at = 0;
  while (fields.size() < 4 && at < raw.bytes.size()) {
    while (std::isspace(raw.bytes[at])) ++at;
    std::string field;
    while (!std::isspace(raw.bytes[at])) field.push_back(static_cast<char>(raw.bytes[at++]));
    ++at;  // the one whitespace byte after each field
    fields.push_back(field);
  }
  raw.channels = fields[0] == "PF" ? 3 : 1;
  raw.width = std::stoll(fields[1]);
  raw.height = std::stoll(fields[2]);
  raw.scale = fields[3];
  raw.little_endian = std::stod(fields[3]) < 0;
  raw.data_offset = at;
  return raw;
}

class PfmSharedData : public ::testing::Test {
 protected:
  void SetUp() override {
    auto data = testing::shared_data_dir();
    if (!data || !fs::is_directory(*data / "pfm")) GTEST_SKIP() << "shared data not available";
    folder_ = *data / "pfm";
  }
  std::unique_ptr<ImageReader> open(const char* name) const {
    return open_reader(InputFile::open((folder_ / name).string()));
  }
  // The reader's rows against the independent decode, every sample.
  void expect_matches_raw(const char* name) const {
    SCOPED_TRACE(name);
    const RawPfm raw = read_raw(folder_ / name);
    auto reader = open(name);
    ASSERT_EQ(reader->info().width, raw.width);
    ASSERT_EQ(reader->info().height, raw.height);
    const auto values = read_all(*reader);
    std::size_t i = 0, mismatches = 0;
    for (std::int64_t y = 0; y < raw.height; ++y)
      for (std::int64_t x = 0; x < raw.width; ++x)
        for (int c = 0; c < 3; ++c, ++i)
          if (std::bit_cast<std::uint32_t>(values[i]) !=
              std::bit_cast<std::uint32_t>(raw.at(x, y, raw.channels == 3 ? c : 0)))
            ++mismatches;
    EXPECT_EQ(mismatches, 0u);
  }
  fs::path folder_;
};

TEST_F(PfmSharedData, ReferenceFilesDecodeToTheSameKnownValuesInBothByteOrders) {
  auto little = open("reference_le.pfm");
  auto big = open("reference_be.pfm");
  ASSERT_EQ(little->info().width, 3);
  ASSERT_EQ(little->info().height, 2);
  const auto le_values = read_all(*little);
  const auto be_values = read_all(*big);
  EXPECT_EQ(le_values, be_values);
  // The course's reference picture: top-left (10, 20, 30), bottom-right (700, 800, 900).
  const std::vector<float> expected = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 200, 300, 400, 500, 600, 700, 800, 900};
  EXPECT_EQ(le_values, expected);
  EXPECT_TRUE(little->info().warnings.empty());
  EXPECT_TRUE(big->info().warnings.empty());
  expect_matches_raw("reference_le.pfm");
  expect_matches_raw("reference_be.pfm");
  const RawPfm raw = read_raw(folder_ / "reference_le.pfm");
  EXPECT_EQ(raw.at(0, 0, 0), 10.0f);  // the independent decode agrees on orientation
  EXPECT_EQ(raw.at(2, 1, 2), 900.0f);
}

TEST_F(PfmSharedData, HopperGreyFilesAreIdenticalAndTheScaleIsOnlyReported) {
  auto little = open("hopper_gray_le.pfm");
  auto big = open("hopper_gray_be.pfm");
  ASSERT_EQ(little->info().width, 128);
  ASSERT_EQ(little->info().height, 128);
  ASSERT_EQ(big->info().width, 128);
  const auto le_values = read_all(*little);
  const auto be_values = read_all(*big);
  EXPECT_EQ(le_values, be_values);
  EXPECT_TRUE(little->info().warnings.empty());
  ASSERT_EQ(big->info().warnings.size(), 1u);
  EXPECT_EQ(big->info().warnings[0], "PFM scale 2.5 ignored; use --scale to calibrate");

  float lowest = std::numeric_limits<float>::infinity(), highest = -lowest;
  for (std::size_t i = 0; i < le_values.size(); i += 3) {
    ASSERT_EQ(le_values[i], le_values[i + 1]);
    ASSERT_EQ(le_values[i], le_values[i + 2]);
    lowest = std::min(lowest, le_values[i]);
    highest = std::max(highest, le_values[i]);
  }
  EXPECT_EQ(lowest, 1.0f);
  EXPECT_EQ(highest, 255.0f);
  EXPECT_EQ(le_values[0], 26.0f);               // top-left
  EXPECT_EQ(le_values[127 * 3], 113.0f);        // top-right
  EXPECT_EQ(le_values[127 * 128 * 3], 169.0f);  // bottom-left, the first value stored
  expect_matches_raw("hopper_gray_le.pfm");
  expect_matches_raw("hopper_gray_be.pfm");
}

TEST_F(PfmSharedData, OpenImageIoTestPicturesMatchAnIndependentDecode) {
  auto small = open("oiio_test-1.pfm");
  EXPECT_EQ(small->info().width, 64);
  EXPECT_EQ(small->info().height, 64);
  const auto small_values = read_all(*small);
  const float small_max = *std::max_element(small_values.begin(), small_values.end());
  EXPECT_GT(small_max, 0.018f);
  EXPECT_LT(small_max, 0.020f);
  EXPECT_GE(*std::min_element(small_values.begin(), small_values.end()), 0.0f);
  expect_matches_raw("oiio_test-1.pfm");

  auto large = open("oiio_test-3_be.pfm");
  EXPECT_EQ(large->info().width, 240);
  EXPECT_EQ(large->info().height, 240);
  const auto large_values = read_all(*large);
  EXPECT_EQ(*std::min_element(large_values.begin(), large_values.end()), 0.0f);
  EXPECT_EQ(*std::max_element(large_values.begin(), large_values.end()), 1.0f);
  EXPECT_TRUE(large->info().warnings.empty());
  expect_matches_raw("oiio_test-3_be.pfm");
}

}  // namespace
}  // namespace wardtone::pfm
