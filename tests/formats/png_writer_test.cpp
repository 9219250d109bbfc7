// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "support/png_decode.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/png.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone {
namespace {

namespace fs = std::filesystem;
using test::decode_png;
using test::DecodedPng;

class PngWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() / ("wardtone-png-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  std::vector<fs::path> files() const {
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(directory_)) found.push_back(entry.path().filename());
    return found;
  }

  fs::path directory_;
};

png::WriterSettings settings_for(std::int64_t width, std::int64_t height, int bits,
                                 TransferFunction transfer = TransferFunction{}) {
  png::WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.bits = bits;
  settings.transfer = transfer;
  return settings;
}

// Samples that differ from pixel to pixel and channel to channel, with
// distinct high and low bytes at 16 bits so that a byte-order slip shows.
template <typename Sample>
std::vector<Sample> pattern(std::int64_t width, std::int64_t height) {
  std::vector<Sample> samples(static_cast<std::size_t>(width * height * 3));
  std::uint32_t state = 12345;
  for (auto& s : samples) {
    state = state * 1103515245u + 12345u;
    s = static_cast<Sample>(state >> (sizeof(Sample) == 1 ? 24 : 16));
  }
  if (sizeof(Sample) == 2) {
    samples[0] = 0x0000;
    samples[1] = 0xffff;
    samples[2] = 0x1234;
  } else {
    samples[0] = 0;
    samples[1] = 255;
    samples[2] = 0x12;
  }
  return samples;
}

template <typename Sample>
void write_picture(OutputFile& output, const png::WriterSettings& settings, const std::vector<Sample>& samples) {
  auto writer = png::make_writer(output, settings);
  ASSERT_EQ(writer->sample_type(), sizeof(Sample) == 1 ? SampleType::uint8 : SampleType::uint16);
  const std::size_t row_samples = static_cast<std::size_t>(settings.width) * 3;
  for (std::int64_t y = 0; y < settings.height; ++y) {
    std::span<const Sample> row(samples.data() + static_cast<std::size_t>(y) * row_samples, row_samples);
    writer->write_row(std::as_bytes(row));
  }
  writer->finish();
  output.commit();
}

void expect_samples(const DecodedPng& png, const std::vector<std::uint16_t>& expected) {
  ASSERT_EQ(png.samples.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(png.samples[i], expected[i]) << "sample " << i;
}

void expect_srgb_chromaticities(const DecodedPng& png) {
  ASSERT_TRUE(png.chromaticities);
  const auto& c = *png.chromaticities;
  EXPECT_EQ(c.white_x, 31270);
  EXPECT_EQ(c.white_y, 32900);
  EXPECT_EQ(c.red_x, 64000);
  EXPECT_EQ(c.red_y, 33000);
  EXPECT_EQ(c.green_x, 30000);
  EXPECT_EQ(c.green_y, 60000);
  EXPECT_EQ(c.blue_x, 15000);
  EXPECT_EQ(c.blue_y, 6000);
}

// Colour chunks must precede the image data to mean anything.
void expect_before_idat(const DecodedPng& png, const std::string& chunk) {
  auto at = std::find(png.chunk_names.begin(), png.chunk_names.end(), chunk);
  auto idat = std::find(png.chunk_names.begin(), png.chunk_names.end(), "IDAT");
  ASSERT_NE(at, png.chunk_names.end()) << chunk;
  EXPECT_LT(at, idat) << chunk;
}

TEST_F(PngWriterTest, EightBitRoundTripWithSrgbChunks) {
  const std::int64_t width = 7, height = 5;
  auto samples = pattern<std::uint8_t>(width, height);
  {
    OutputFile output(path("eight.png"));
    write_picture(output, settings_for(width, height, 8), samples);
  }
  DecodedPng png = decode_png(path("eight.png"));
  EXPECT_EQ(png.width, 7u);
  EXPECT_EQ(png.height, 5u);
  EXPECT_EQ(png.bit_depth, 8);
  EXPECT_EQ(png.color_type, 2);
  EXPECT_EQ(png.channels, 3);
  EXPECT_EQ(png.interlace, 0);
  expect_samples(png, std::vector<std::uint16_t>(samples.begin(), samples.end()));

  ASSERT_TRUE(png.srgb_intent);
  EXPECT_EQ(*png.srgb_intent, 0);  // perceptual
  ASSERT_TRUE(png.gamma);
  EXPECT_EQ(*png.gamma, 45455);
  expect_srgb_chromaticities(png);
  EXPECT_EQ(png.chunk_names.front(), "IHDR");
  EXPECT_EQ(png.chunk_names.back(), "IEND");
  expect_before_idat(png, "sRGB");
  expect_before_idat(png, "gAMA");
  expect_before_idat(png, "cHRM");
  EXPECT_EQ(files(), std::vector<fs::path>{"eight.png"});
}

TEST_F(PngWriterTest, SixteenBitRoundTrip) {
  const std::int64_t width = 9, height = 4;
  auto samples = pattern<std::uint16_t>(width, height);
  {
    OutputFile output(path("sixteen.png"));
    write_picture(output, settings_for(width, height, 16), samples);
  }
  DecodedPng png = decode_png(path("sixteen.png"));
  EXPECT_EQ(png.width, 9u);
  EXPECT_EQ(png.height, 4u);
  EXPECT_EQ(png.bit_depth, 16);
  EXPECT_EQ(png.color_type, 2);
  expect_samples(png, samples);
  EXPECT_EQ(png.sample(0, 0, 2), 0x1234);
  EXPECT_TRUE(png.srgb_intent);
}

// The filter works in 64-byte blocks from a row's right end: 50 pixels of
// 16 bits are 300 bytes, several blocks and a remainder, 6 bytes a pixel.
TEST_F(PngWriterTest, SixteenBitRowsAcrossSeveralFilterBlocksRoundTrip) {
  const std::int64_t width = 50, height = 3;
  const auto samples = pattern<std::uint16_t>(width, height);
  {
    OutputFile output(path("blocks.png"));
    write_picture(output, settings_for(width, height, 16), samples);
  }
  expect_samples(decode_png(path("blocks.png")), samples);
}

// A row longer than a strip (90,000 pixels, 270,000 bytes) makes strips of
// one row, a batch bounded by bytes, not rows.
TEST_F(PngWriterTest, RowsLongerThanAStripRoundTrip) {
  const std::int64_t width = 90000, height = 3;
  const auto samples = pattern<std::uint8_t>(width, height);
  {
    OutputFile output(path("wide.png"));
    write_picture(output, settings_for(width, height, 8), samples);
  }
  const DecodedPng png = decode_png(path("wide.png"));
  expect_samples(png, std::vector<std::uint16_t>(samples.begin(), samples.end()));
  EXPECT_EQ(std::count(png.chunk_names.begin(), png.chunk_names.end(), "IDAT"), 4);  // a strip a row, the trailer
}

TEST_F(PngWriterTest, CallerRowIsNotModifiedBySwapping) {
  auto samples = pattern<std::uint16_t>(3, 1);
  auto copy = samples;
  OutputFile output(path("row.png"));
  write_picture(output, settings_for(3, 1, 16), samples);
  EXPECT_EQ(samples, copy);
}

TEST_F(PngWriterTest, GammaTransferWritesGamaWithoutSrgb) {
  auto samples = pattern<std::uint8_t>(2, 2);
  for (auto [gamma, expected] : {std::pair{2.2, 45455}, std::pair{1.8, 55556}, std::pair{1.0, 100000}}) {
    std::string name = "gamma" + std::to_string(expected) + ".png";
    {
      OutputFile output(path(name));
      write_picture(output, settings_for(2, 2, 8, TransferFunction{TransferFunction::Kind::gamma, gamma}), samples);
    }
    DecodedPng png = decode_png(path(name));
    EXPECT_FALSE(png.srgb_intent) << gamma;
    EXPECT_FALSE(png.has_chunk("sRGB")) << gamma;
    ASSERT_TRUE(png.gamma) << gamma;
    EXPECT_EQ(*png.gamma, expected);
    expect_srgb_chromaticities(png);
    expect_before_idat(png, "gAMA");
  }
}

TEST_F(PngWriterTest, LinearTransferWritesUnitGama) {
  auto samples = pattern<std::uint16_t>(3, 2);
  {
    OutputFile output(path("linear.png"));
    write_picture(output, settings_for(3, 2, 16, TransferFunction{TransferFunction::Kind::linear, 2.2}), samples);
  }
  DecodedPng png = decode_png(path("linear.png"));
  EXPECT_FALSE(png.has_chunk("sRGB"));
  ASSERT_TRUE(png.gamma);
  EXPECT_EQ(*png.gamma, 100000);
  expect_srgb_chromaticities(png);
  expect_samples(png, samples);
}

TEST_F(PngWriterTest, TextChunksRoundTrip) {
  auto settings = settings_for(2, 1, 8);
  settings.text = {{"Software", "wardtone 1.0.0"},
                   {"Comment", "Ward 1994\nLwa=50 cd/m2"},
                   {"Source", "caf\xc3\xa9.hdr"}};  // UTF-8: goes to iTXt
  {
    OutputFile output(path("text.png"));
    write_picture(output, settings, pattern<std::uint8_t>(2, 1));
  }
  DecodedPng png = decode_png(path("text.png"));
  ASSERT_EQ(png.text.size(), 3u);
  EXPECT_EQ(png.text[0].chunk, "tEXt");
  EXPECT_EQ(png.text[0].key, "Software");
  EXPECT_EQ(png.text[0].value, "wardtone 1.0.0");
  EXPECT_EQ(png.text[1].chunk, "tEXt");
  EXPECT_EQ(png.text_value("Comment"), "Ward 1994\nLwa=50 cd/m2");
  EXPECT_EQ(png.text[2].chunk, "iTXt");
  EXPECT_EQ(png.text_value("Source"), "caf\xc3\xa9.hdr");
  EXPECT_TRUE(png.has_chunk("tEXt"));
  EXPECT_TRUE(png.has_chunk("iTXt"));
  EXPECT_FALSE(png.text_value("Title"));
}

TEST_F(PngWriterTest, RejectsInvalidTextKeys) {
  OutputFile output(path("bad-key.png"));
  for (std::string key : {std::string(), std::string(" lead"), std::string("trail "), std::string("two  spaces"),
                          std::string(80, 'k'), std::string("tab\tkey")}) {
    auto settings = settings_for(1, 1, 8);
    settings.text = {{key, "value"}};
    EXPECT_THROW(png::make_writer(output, settings), std::invalid_argument) << "[" << key << "]";
  }
  auto settings = settings_for(1, 1, 8);
  settings.text = {{"Comment", std::string("nul\0inside", 10)}};
  EXPECT_THROW(png::make_writer(output, settings), std::invalid_argument);
}

TEST_F(PngWriterTest, FinishWithMissingRowsThrows) {
  OutputFile output(path("short.png"));
  auto writer = png::make_writer(output, settings_for(2, 3, 8));
  std::vector<std::uint8_t> row(6, 100);
  writer->write_row(std::as_bytes(std::span(row)));
  writer->write_row(std::as_bytes(std::span(row)));
  EXPECT_THROW(writer->finish(), std::logic_error);
  writer->write_row(std::as_bytes(std::span(row)));
  EXPECT_THROW(writer->write_row(std::as_bytes(std::span(row))), std::logic_error);  // one too many
  EXPECT_NO_THROW(writer->finish());
  EXPECT_THROW(writer->finish(), std::logic_error);
}

TEST_F(PngWriterTest, RejectsRowsOfTheWrongSize) {
  OutputFile output(path("size.png"));
  auto writer = png::make_writer(output, settings_for(2, 1, 16));
  std::vector<std::uint8_t> eight_bit_row(6);
  EXPECT_THROW(writer->write_row(std::as_bytes(std::span(eight_bit_row))), std::invalid_argument);
  std::vector<std::uint16_t> row(6);
  EXPECT_NO_THROW(writer->write_row(std::as_bytes(std::span(row))));
}

TEST_F(PngWriterTest, RejectsUnusableSettings) {
  OutputFile output(path("settings.png"));
  EXPECT_THROW(png::make_writer(output, settings_for(0, 1, 8)), std::invalid_argument);
  EXPECT_THROW(png::make_writer(output, settings_for(1, -1, 8)), std::invalid_argument);
  EXPECT_THROW(png::make_writer(output, settings_for(std::int64_t{1} << 31, 1, 8)), LimitExceeded);
  // A row is compressed in one zlib call and one IDAT chunk: at most 1 GiB
  // of filtered bytes, refused before anything is allocated.
  EXPECT_THROW(png::make_writer(output, settings_for(std::int64_t{1} << 29, 1, 8)), LimitExceeded);
  EXPECT_THROW(png::make_writer(output, settings_for(std::int64_t{1} << 28, 1, 16)), LimitExceeded);
  EXPECT_THROW(png::make_writer(output, settings_for(1, 1, 12)), Unsupported);
  auto settings = settings_for(1, 1, 8);
  settings.compression_level = 10;
  EXPECT_THROW(png::make_writer(output, settings), std::invalid_argument);
  EXPECT_THROW(png::make_writer(output, settings_for(1, 1, 8, TransferFunction{TransferFunction::Kind::gamma, 0.0})),
               std::invalid_argument);
}

TEST_F(PngWriterTest, NothingRemainsWithoutCommit) {
  {
    OutputFile output(path("abandoned.png"));
    auto writer = png::make_writer(output, settings_for(4, 2, 8));
    std::vector<std::uint8_t> row(12, 7);
    writer->write_row(std::as_bytes(std::span(row)));
    writer->write_row(std::as_bytes(std::span(row)));
    writer->finish();
    EXPECT_EQ(files().size(), 1u);  // the temporary, while the output lives
  }
  EXPECT_TRUE(files().empty());
}

TEST_F(PngWriterTest, ExistingFileSurvivesAnAbandonedWrite) {
  { std::ofstream(path("keep.png")) << "previous"; }
  {
    OutputFile output(path("keep.png"));
    auto writer = png::make_writer(output, settings_for(1, 2, 8));
    std::vector<std::uint8_t> row(3, 1);
    writer->write_row(std::as_bytes(std::span(row)));
  }
  std::ifstream file(path("keep.png"));
  std::string content((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "previous");
  EXPECT_EQ(files(), std::vector<fs::path>{"keep.png"});
}

TEST_F(PngWriterTest, CompressionLevelIsApplied) {
  // A smooth ramp compresses well; level 0 stores it.
  const std::int64_t width = 256, height = 64;
  std::vector<std::uint8_t> samples;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      samples.insert(samples.end(), {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y), 128});
  for (int level : {0, 9}) {
    auto settings = settings_for(width, height, 8);
    settings.compression_level = level;
    OutputFile output(path("level" + std::to_string(level) + ".png"));
    write_picture(output, settings, samples);
  }
  auto stored = fs::file_size(path("level0.png"));
  auto compressed = fs::file_size(path("level9.png"));
  EXPECT_GT(stored, static_cast<std::uintmax_t>(width * height * 3));
  EXPECT_LT(compressed * 10, stored);
  expect_samples(decode_png(path("level0.png")), std::vector<std::uint16_t>(samples.begin(), samples.end()));
  expect_samples(decode_png(path("level9.png")), std::vector<std::uint16_t>(samples.begin(), samples.end()));
}

// Strips are compressed apart and joined into one zlib stream: several
// batches of them, noise that does not compress (stored blocks at level 1)
// beside a smooth ramp, at every kind of level. libpng checks every CRC and
// zlib the Adler-32 of the joined stream.
TEST_F(PngWriterTest, EveryLevelJoinsItsStripsIntoOneValidStream) {
  const std::int64_t width = 1000, height = 700;  // about 87 rows per strip: 9 strips
  std::vector<std::uint8_t> samples = pattern<std::uint8_t>(width, height);
  for (std::size_t i = samples.size() / 2; i < samples.size(); ++i)
    samples[i] = static_cast<std::uint8_t>((i / 3) % width / 4);
  const std::vector<std::uint16_t> expected(samples.begin(), samples.end());
  for (int level : {0, 1, 2, 6, 9}) {
    auto settings = settings_for(width, height, 8);
    settings.compression_level = level;
    const std::string name = path("level" + std::to_string(level) + ".png");
    {
      OutputFile output(name);
      write_picture(output, settings, samples);
    }
    const DecodedPng png = decode_png(name);
    expect_samples(png, expected);
    // One chunk per strip and the trailer's.
    EXPECT_EQ(std::count(png.chunk_names.begin(), png.chunk_names.end(), "IDAT"), 10) << "level " << level;
    if (level > 0) {
      EXPECT_LT(fs::file_size(name), samples.size() * 3 / 4) << "level " << level;
    }
  }
}

std::string file_bytes(const std::string& name) {
  std::ifstream file(name, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

// A batch of strips compresses while the next takes rows, and how many
// strips a batch holds follows the thread count: the bytes do not. Noise
// (stored blocks) and a ramp, 8 and 16 bits, rows of 1000 and of 90,000
// pixels (one strip a row, whose batches do not overlap).
TEST_F(PngWriterTest, TheBytesDoNotDependOnTheThreadCount) {
  struct Case {
    std::int64_t width, height;
    int bits;
  };
  for (const Case& picture : {Case{1000, 700, 8}, Case{1000, 300, 16}, Case{90'000, 5, 8}}) {
    const std::int64_t width = picture.width, height = picture.height;
    const int bits = picture.bits;
    SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height) + " at " + std::to_string(bits) + " bits");
    std::string first;
    for (const int threads : {1, 2, 3, 8}) {
      const std::string name = path("threads" + std::to_string(threads) + ".png");
      tbb::task_arena(threads).execute([&] {
        OutputFile output(name);
        if (bits == 8) {
          std::vector<std::uint8_t> samples = pattern<std::uint8_t>(width, height);
          for (std::size_t i = samples.size() / 2; i < samples.size(); ++i)
            samples[i] = static_cast<std::uint8_t>((i / 3) % 1000 / 4);
          write_picture(output, settings_for(width, height, bits), samples);
        } else {
          write_picture(output, settings_for(width, height, bits), pattern<std::uint16_t>(width, height));
        }
      });
      const std::string bytes = file_bytes(name);
      if (threads == 1) {
        first = bytes;
        const DecodedPng png = decode_png(name);
        EXPECT_GT(std::count(png.chunk_names.begin(), png.chunk_names.end(), "IDAT"), 3);
      }
      EXPECT_EQ(bytes, first) << threads << " threads";
    }
  }
}

std::span<const std::byte> picture_rows(const std::vector<std::uint8_t>& samples, std::int64_t width,
                                        std::int64_t first, std::int64_t count) {
  return std::as_bytes(std::span(samples).subspan(static_cast<std::size_t>(first * width * 3),
                                                  static_cast<std::size_t>(count * width * 3)));
}

// On two threads a batch is 4 strips of 87 rows: a writer given up with a
// batch compressing (after 400 rows, and after 699, the second batch and
// part of the third) waits for it, and nothing is written.
TEST_F(PngWriterTest, AWriterGivenUpWhileABatchCompressesLeavesNothing) {
  const std::int64_t width = 1000, height = 700;
  const std::vector<std::uint8_t> samples = pattern<std::uint8_t>(width, height);
  const tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  for (const std::int64_t rows : {std::int64_t{400}, std::int64_t{699}}) {
    tbb::task_arena(2).execute([&] {
      OutputFile output(path("given_up.png"));
      auto writer = png::make_writer(output, settings_for(width, height, 8));
      writer->write_rows(picture_rows(samples, width, 0, rows), static_cast<std::size_t>(rows));
    });
    EXPECT_TRUE(files().empty()) << rows << " rows";
  }
}

// A batch started inside one arena is waited for in it: rows written from
// an arena of one thread (which has no other to run the batch) and then
// from outside it, and a writer given up outside it, finish with the bytes
// of a picture written in one go.
TEST_F(PngWriterTest, BatchesStartedInAnotherArenaAreWaitedForThere) {
  const std::int64_t width = 1000, height = 800;
  const std::vector<std::uint8_t> samples = pattern<std::uint8_t>(width, height);
  {
    OutputFile output(path("whole.png"));
    write_picture(output, settings_for(width, height, 8), samples);
  }
  tbb::task_arena one(1);
  {
    OutputFile output(path("two_arenas.png"));
    auto writer = png::make_writer(output, settings_for(width, height, 8));
    one.execute([&] { writer->write_rows(picture_rows(samples, width, 0, 400), 400); });
    writer->write_rows(picture_rows(samples, width, 400, 400), 400);
    writer->finish();
    output.commit();
  }
  EXPECT_EQ(file_bytes(path("two_arenas.png")), file_bytes(path("whole.png")));
  {
    OutputFile output(path("given_up.png"));
    auto writer = png::make_writer(output, settings_for(width, height, 8));
    one.execute([&] { writer->write_rows(picture_rows(samples, width, 0, 400), 400); });
  }
  EXPECT_FALSE(fs::exists(path("given_up.png")));
}

// A failing write inside libpng's callback must come back as the OutputFile's
// own IoError, not crash through libpng's C frames. RLIMIT_FSIZE makes write()
// fail with EFBIG once the temporary passes a few bytes.
TEST_F(PngWriterTest, WriteFailureInsideLibpngBecomesIoError) {
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);

  const std::int64_t width = 400, height = 400;  // stored: well past OutputFile's 256 KiB buffer
  auto settings = settings_for(width, height, 8);
  settings.compression_level = 0;
  std::vector<std::uint8_t> row(static_cast<std::size_t>(width) * 3, 99);
  bool caught = false;
  std::string subject;
  {
    OutputFile output(path("full.png"));
    auto writer = png::make_writer(output, settings);
    try {
      for (std::int64_t y = 0; y < height; ++y) writer->write_row(std::as_bytes(std::span(row)));
      writer->finish();
    } catch (const IoError& error) {
      caught = true;
      subject = error.subject();
    }
    if (caught) {
      EXPECT_THROW(writer->write_row(std::as_bytes(std::span(row))), std::logic_error);
    }
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous_handler);

  EXPECT_TRUE(caught);
  EXPECT_EQ(subject, path("full.png"));
  EXPECT_TRUE(files().empty());
}

}  // namespace
}  // namespace wardtone
