// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/append_only_sink.hpp"
#include "support/command.hpp"
#include "support/tiff_files.hpp"
#include "wardtone/core/display.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/tiff.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/input_file.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone {
namespace {

namespace fs = std::filesystem;

class TiffWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() / ("wardtone-tiff-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  std::vector<fs::path> files() const {
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(directory_)) found.push_back(entry.path());
    return found;
  }

  fs::path directory_;
};

tiff::WriterSettings settings_for(std::int64_t width, std::int64_t height, int bits) {
  tiff::WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.bits = bits;
  return settings;
}

// Random samples (incompressible, so that strips reach the file at once).
std::vector<std::uint16_t> random_samples(std::size_t count, int bits, std::uint32_t seed) {
  std::mt19937 generator(seed);
  std::uniform_int_distribution<std::uint32_t> sample(0, (1u << bits) - 1);
  std::vector<std::uint16_t> out(count);
  for (auto& value : out) value = static_cast<std::uint16_t>(sample(generator));
  return out;
}

// Rows as the writer takes them: uint8 or host-order uint16.
std::vector<std::byte> row_bytes(const std::vector<std::uint16_t>& samples, std::size_t first, std::size_t count,
                                 int bits) {
  std::vector<std::byte> out(count * static_cast<std::size_t>(bits / 8));
  for (std::size_t i = 0; i < count; ++i) {
    if (bits == 8) {
      out[i] = static_cast<std::byte>(samples[first + i]);
    } else {
      std::memcpy(out.data() + 2 * i, &samples[first + i], 2);
    }
  }
  return out;
}

void write_picture(ByteSink& output, const tiff::WriterSettings& settings, const std::vector<std::uint16_t>& samples) {
  auto writer = tiff::make_writer(output, settings);
  EXPECT_EQ(writer->sample_type(), settings.bits == 16 ? SampleType::uint16 : SampleType::uint8);
  const auto row_samples = static_cast<std::size_t>(settings.width) * 3;
  for (std::int64_t y = 0; y < settings.height; ++y) {
    const auto row = row_bytes(samples, static_cast<std::size_t>(y) * row_samples, row_samples, settings.bits);
    const auto copy = row;
    writer->write_row(row);
    // libtiff's predictor works in place; the caller's row must survive it.
    ASSERT_EQ(row, copy);
  }
  writer->finish();
}

void write_picture(const std::string& file, const tiff::WriterSettings& settings,
                   const std::vector<std::uint16_t>& samples) {
  OutputFile output(file, OutputAccess::seekable);
  write_picture(output, settings, samples);
  output.commit();
}

class TiffWriterRoundTrip : public TiffWriterTest, public ::testing::WithParamInterface<int> {};

// Read back with plain libtiff (support/tiff_files.cpp), not with wardtone's reader.
TEST_P(TiffWriterRoundTrip, EverySampleAndTagReadsBackWithLibtiff) {
  const int bits = GetParam();
  tiff::WriterSettings settings = settings_for(301, 157, bits);
  settings.description = "Ward contrast-based scale factor: Lwa 12.5 cd/m2, Ldmax 100";
  settings.software = "wardtone 1.0.0";
  const auto samples = random_samples(301 * 157 * 3, bits, 7u + static_cast<std::uint32_t>(bits));
  write_picture(path("out.tif"), settings, samples);

  const testing::IntegerTiff file = testing::read_integer_tiff(path("out.tif"));
  EXPECT_EQ(file.width, 301u);
  EXPECT_EQ(file.height, 157u);
  EXPECT_EQ(file.bits, bits);
  EXPECT_EQ(file.samples, 3);
  EXPECT_EQ(file.photometric, PHOTOMETRIC_RGB);
  EXPECT_EQ(file.planar, PLANARCONFIG_CONTIG);
  EXPECT_EQ(file.compression, COMPRESSION_ADOBE_DEFLATE);
  EXPECT_EQ(file.predictor, PREDICTOR_HORIZONTAL);
  EXPECT_FALSE(file.big_tiff);
  ASSERT_TRUE(file.description.has_value());
  EXPECT_EQ(*file.description, settings.description);
  ASSERT_TRUE(file.software.has_value());
  EXPECT_EQ(*file.software, "wardtone 1.0.0");
  ASSERT_EQ(file.white_point.size(), 2u);
  EXPECT_FLOAT_EQ(file.white_point[0], 0.3127f);
  EXPECT_FLOAT_EQ(file.white_point[1], 0.3290f);
  ASSERT_EQ(file.primaries.size(), 6u);
  EXPECT_FLOAT_EQ(file.primaries[2], 0.300f);

  // Strips of at most 64 KiB, and more than one: streamed, not one block.
  const std::size_t row_bytes = 301 * 3 * static_cast<std::size_t>(bits / 8);
  EXPECT_LE(file.rows_per_strip * row_bytes, std::size_t{64} << 10);
  EXPECT_GT(file.rows_per_strip * row_bytes, std::size_t{32} << 10);
  EXPECT_EQ(file.strips, (157 + file.rows_per_strip - 1) / file.rows_per_strip);
  EXPECT_GT(file.strips, 1u);

  ASSERT_EQ(file.samples_data.size(), samples.size());
  std::size_t different = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) different += file.samples_data[i] != samples[i];
  EXPECT_EQ(different, 0u);
}

INSTANTIATE_TEST_SUITE_P(Bits, TiffWriterRoundTrip, ::testing::Values(8, 16));

// TransferFunction: the linear value of each code, in 1/65535.
TEST_F(TiffWriterTest, TransferFunctionTagHoldsTheDecodedCurve) {
  for (const TransferFunction transfer : {TransferFunction{}, TransferFunction{TransferFunction::Kind::gamma, 1.8},
                                          TransferFunction{TransferFunction::Kind::linear, 2.2}}) {
    for (int bits : {8, 16}) {
      SCOPED_TRACE(transfer.name() + ", " + std::to_string(bits) + " bits");
      tiff::WriterSettings settings = settings_for(2, 2, bits);
      settings.transfer = transfer;
      write_picture(path("curve.tif"), settings, std::vector<std::uint16_t>(12, 1));
      const testing::IntegerTiff file = testing::read_integer_tiff(path("curve.tif"));
      const std::size_t codes = std::size_t{1} << bits;
      ASSERT_EQ(file.transfer.size(), codes);
      EXPECT_EQ(file.transfer[0], 0);
      EXPECT_EQ(file.transfer[codes - 1], 65535);
      for (std::size_t code : {codes / 4, codes / 2, codes - 2}) {
        const double linear = transfer.decode(static_cast<double>(code) / static_cast<double>(codes - 1));
        EXPECT_EQ(file.transfer[code], std::lround(linear * 65535.0)) << "code " << code;
      }
      // sRGB's curve at mid-grey is about 0.214 (not the 0.5 of linear).
      if (transfer.kind == TransferFunction::Kind::srgb) {
        EXPECT_NEAR(file.transfer[codes / 2] / 65535.0, 0.2140, 0.002);
      }
      if (transfer.kind == TransferFunction::Kind::linear) {
        EXPECT_NEAR(file.transfer[codes / 2] / 65535.0, 0.5, 0.002);
      }
    }
  }
}

// Strips reach the file while rows are written: the temporary grows before
// finish() (OutputFile passes its buffer on every 256 KiB).
TEST_F(TiffWriterTest, StripsAreStreamedBeforeFinish) {
  const std::int64_t width = 1024, height = 1024;
  OutputFile output(path("big.tif"), OutputAccess::seekable);
  auto writer = tiff::make_writer(output, settings_for(width, height, 16));
  const auto samples = random_samples(static_cast<std::size_t>(width) * 3 * 64, 16, 99);
  const auto row_samples = static_cast<std::size_t>(width) * 3;
  for (std::int64_t y = 0; y < height / 2; ++y) {
    const auto row = row_bytes(samples, static_cast<std::size_t>(y % 64) * row_samples, row_samples, 16);
    writer->write_row(row);
  }
  const auto temporaries = files();
  ASSERT_EQ(temporaries.size(), 1u);
  // Half the picture is 3 MiB of random 16-bit samples.
  EXPECT_GT(fs::file_size(temporaries[0]), std::uintmax_t{2} << 20);
  for (std::int64_t y = height / 2; y < height; ++y) {
    const auto row = row_bytes(samples, static_cast<std::size_t>(y % 64) * row_samples, row_samples, 16);
    writer->write_row(row);
  }
  writer->finish();
  output.commit();
  const testing::IntegerTiff file = testing::read_integer_tiff(path("big.tif"));
  EXPECT_EQ(file.height, 1024u);
  EXPECT_EQ(file.samples_data[(1000 * 1024 + 5) * 3 + 2], samples[((1000 % 64) * 1024 + 5) * 3 + 2]);
}

TEST_F(TiffWriterTest, TheReaderRefusesItsOwnDisplayImages) {
  write_picture(path("display.tif"), settings_for(3, 2, 8), std::vector<std::uint16_t>(18, 200));
  try {
    tiff::open_reader(InputFile::open(path("display.tif")));
    ADD_FAILURE() << "an 8-bit TIFF was accepted";
  } catch (const Unsupported& error) {
    EXPECT_NE(std::string(error.what()).find("8-bit integer TIFF is a display image"), std::string::npos);
  }
}

TEST_F(TiffWriterTest, AbandonedWriterLeavesNoFileAndPrintsNothing) {
  ::testing::internal::CaptureStderr();
  {
    OutputFile output(path("abandoned.tif"), OutputAccess::seekable);
    auto writer = tiff::make_writer(output, settings_for(4, 4, 8));
    const std::vector<std::byte> row(12, std::byte{9});
    writer->write_row(row);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_TRUE(files().empty());
}

using testing::AppendOnlySink;

// libtiff seeks back to write the directory offset: a sink that cannot seek
// is refused before anything is written, with a message naming it.
TEST_F(TiffWriterTest, ASinkThatCannotSeekIsRefused) {
  {
    OutputFile output(path("sequential.tif"), OutputAccess::sequential);
    try {
      tiff::make_writer(output, settings_for(5, 3, 8));
      ADD_FAILURE() << "a sequential OutputFile was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(path("sequential.tif")), std::string::npos) << error.what();
    }
    EXPECT_EQ(output.tell(), 0u);
  }
  AppendOnlySink sink;
  try {
    tiff::make_writer(sink, settings_for(5, 3, 8));
    ADD_FAILURE() << "an append-only sink was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("append-only sink"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(sink.bytes().empty());
  EXPECT_TRUE(files().empty());
}

// The same picture to memory and to a file: the same bytes, directory and
// strip offsets included (libtiff seeks back in both).
TEST_F(TiffWriterTest, WritesTheSameBytesToMemoryAndToAFile) {
  for (const int bits : {8, 16}) {
    SCOPED_TRACE(bits);
    tiff::WriterSettings settings = settings_for(301, 157, bits);
    settings.transfer.kind = TransferFunction::Kind::gamma;
    settings.transfer.gamma = 2.2;
    settings.description = "Ward contrast-based scale factor";
    settings.software = "wardtone 1.0.0";
    const auto samples = random_samples(301 * 157 * 3, bits, 3u + static_cast<std::uint32_t>(bits));
    const std::string file = path("out" + std::to_string(bits) + ".tif");
    write_picture(file, settings, samples);
    MemorySink memory("memory.tif");
    write_picture(memory, settings, samples);
    EXPECT_LE(memory.tell(), memory.bytes().size());  // libtiff ends by rewriting the header's directory offset
    EXPECT_EQ(memory.bytes(), testing::read_file(file));
    // And it is a TIFF that plain libtiff reads.
    testing::write_file(path("copy.tif"), memory.bytes());
    const testing::IntegerTiff copy = testing::read_integer_tiff(path("copy.tif"));
    EXPECT_EQ(copy.width, 301u);
    EXPECT_EQ(copy.bits, bits);
  }
}

TEST_F(TiffWriterTest, ErrorsNameTheSink) {
  MemorySink memory("picture in memory");
  try {
    tiff::make_writer(memory, settings_for(3, 3, 12));
    ADD_FAILURE() << "12 bits were accepted";
  } catch (const Unsupported& error) {
    EXPECT_EQ(error.subject(), "picture in memory");
  }
  try {
    tiff::make_writer(memory, settings_for(std::int64_t{1} << 33, 3, 8));
    ADD_FAILURE() << "2^33 pixels wide was accepted";
  } catch (const LimitExceeded& error) {
    EXPECT_EQ(error.subject(), "picture in memory");
  }
}

TEST_F(TiffWriterTest, MisuseIsRefused) {
  OutputFile output(path("misuse.tif"), OutputAccess::seekable);
  EXPECT_THROW(tiff::make_writer(output, settings_for(0, 3, 8)), std::invalid_argument);
  EXPECT_THROW(tiff::make_writer(output, settings_for(3, 3, 12)), Unsupported);
  EXPECT_THROW(tiff::make_writer(output, settings_for(std::int64_t{1} << 33, 3, 8)), LimitExceeded);
  tiff::WriterSettings bad_text = settings_for(3, 3, 8);
  bad_text.software = std::string("a\0b", 3);
  EXPECT_THROW(tiff::make_writer(output, bad_text), std::invalid_argument);

  auto writer = tiff::make_writer(output, settings_for(3, 2, 16));
  EXPECT_THROW(writer->write_row(std::vector<std::byte>(9)), std::invalid_argument);
  writer->write_row(std::vector<std::byte>(18));
  EXPECT_THROW(writer->finish(), std::logic_error);
  writer->write_row(std::vector<std::byte>(18));
  EXPECT_THROW(writer->write_row(std::vector<std::byte>(18)), std::logic_error);
  writer->finish();
  EXPECT_THROW(writer->finish(), std::logic_error);
}

}  // namespace
}  // namespace wardtone
