// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "support/jpeg_decode.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/jpeg.hpp"
#include "wardtone/io/byte_sink.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone::jpeg {
namespace {

namespace fs = std::filesystem;
using test::decode_jpeg;
using test::DecodedJpeg;

class JpegWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() / ("wardtone-jpeg-" + std::to_string(::getpid()) + "-" + info->name());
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

constexpr int picture_width = 64, picture_height = 48;
// A flat patch on whole 16x16 MCUs, so that even 4:2:0 chroma is flat inside it.
constexpr int patch_left = 16, patch_top = 16, patch_size = 16;
constexpr std::uint8_t patch_colour[3] = {200, 120, 40};

// `margin` pixels in from the patch's edge: 4:2:0 upsampling blends chroma
// from beyond the edge into the patch's outer pixels.
bool in_patch(int x, int y, int margin = 0) {
  return x >= patch_left + margin && x < patch_left + patch_size - margin && y >= patch_top + margin &&
         y < patch_top + patch_size - margin;
}

// Smooth gradients in each channel, and the flat patch.
std::vector<std::uint8_t> test_picture() {
  std::vector<std::uint8_t> rgb;
  for (int y = 0; y < picture_height; ++y)
    for (int x = 0; x < picture_width; ++x) {
      if (in_patch(x, y)) {
        rgb.insert(rgb.end(), std::begin(patch_colour), std::end(patch_colour));
      } else {
        rgb.push_back(static_cast<std::uint8_t>(x * 4));
        rgb.push_back(static_cast<std::uint8_t>(30 + y * 4));
        rgb.push_back(static_cast<std::uint8_t>(128 + 60 * std::sin((x + y) * 0.1)));
      }
    }
  return rgb;
}

WriterSettings settings_for(int width, int height, int quality, std::string comment = "") {
  WriterSettings settings;
  settings.width = width;
  settings.height = height;
  settings.quality = quality;
  settings.comment = std::move(comment);
  return settings;
}

void write_picture(ByteSink& output, const WriterSettings& settings, const std::vector<std::uint8_t>& rgb) {
  auto writer = make_writer(output, settings);
  EXPECT_EQ(writer->sample_type(), SampleType::uint8);
  const auto row_bytes = static_cast<std::size_t>(settings.width) * 3;
  for (std::int64_t y = 0; y < settings.height; ++y)
    writer->write_row(std::as_bytes(std::span(rgb.data() + static_cast<std::size_t>(y) * row_bytes, row_bytes)));
  writer->finish();
}

void write_picture(const std::string& file, const WriterSettings& settings, const std::vector<std::uint8_t>& rgb) {
  OutputFile output(file);
  write_picture(output, settings, rgb);
  output.commit();
}

std::string file_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Errors {
  double mean_absolute = 0;  // over every sample
  int worst_in_patch = 0;    // largest |difference| inside the flat patch
};

Errors compare(const DecodedJpeg& jpeg, const std::vector<std::uint8_t>& rgb, int patch_margin = 0) {
  Errors errors;
  double total = 0;
  for (int y = 0; y < picture_height; ++y)
    for (int x = 0; x < picture_width; ++x)
      for (int c = 0; c < 3; ++c) {
        const int original = rgb[(static_cast<std::size_t>(y) * picture_width + static_cast<std::size_t>(x)) * 3 +
                                 static_cast<std::size_t>(c)];
        const int difference = std::abs(jpeg.sample(x, y, c) - original);
        total += difference;
        if (in_patch(x, y, patch_margin)) errors.worst_in_patch = std::max(errors.worst_in_patch, difference);
      }
  errors.mean_absolute = total / (picture_width * picture_height * 3);
  return errors;
}

TEST_F(JpegWriterTest, QualityHundredIsCloseAndKeepsTheComment) {
  const auto rgb = test_picture();
  const std::string comment = "wardtone: Ldmax=100 cd/m2, Lwa=42, encode=srgb";
  write_picture(path("a.jpg"), settings_for(picture_width, picture_height, 100, comment), rgb);
  const DecodedJpeg jpeg = decode_jpeg(fs::path(path("a.jpg")));
  EXPECT_EQ(jpeg.width, picture_width);
  EXPECT_EQ(jpeg.height, picture_height);
  EXPECT_EQ(jpeg.components, 3);
  EXPECT_EQ(jpeg.jpeg_color_space, 3);  // JCS_YCbCr
  EXPECT_TRUE(jpeg.jfif);
  EXPECT_FALSE(jpeg.progressive);
  EXPECT_EQ(jpeg.comments, std::vector<std::string>{comment});
  const Errors errors = compare(jpeg, rgb);
  EXPECT_LT(errors.mean_absolute, 1.0);
  EXPECT_LE(errors.worst_in_patch, 1);
}

TEST_F(JpegWriterTest, QualityNinetyTwoIsCloseWithFullChroma) {
  const auto rgb = test_picture();
  write_picture(path("a.jpg"), settings_for(picture_width, picture_height, 92, "q92"), rgb);
  const DecodedJpeg jpeg = decode_jpeg(fs::path(path("a.jpg")));
  EXPECT_EQ(jpeg.width, picture_width);
  EXPECT_EQ(jpeg.height, picture_height);
  EXPECT_EQ(jpeg.comment(), "q92");
  EXPECT_EQ(jpeg.h_sampling, (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(jpeg.v_sampling, (std::vector<int>{1, 1, 1}));
  const Errors errors = compare(jpeg, rgb);
  EXPECT_LT(errors.mean_absolute, 1.5);
  EXPECT_LE(errors.worst_in_patch, 2);
}

TEST_F(JpegWriterTest, BelowNinetyChromaIsSubsampledFourTwoZero) {
  const auto rgb = test_picture();
  write_picture(path("a.jpg"), settings_for(picture_width, picture_height, 75), rgb);
  const DecodedJpeg jpeg = decode_jpeg(fs::path(path("a.jpg")));
  EXPECT_EQ(jpeg.h_sampling, (std::vector<int>{2, 1, 1}));
  EXPECT_EQ(jpeg.v_sampling, (std::vector<int>{2, 1, 1}));
  EXPECT_TRUE(jpeg.comments.empty());  // an empty comment writes no marker
  const Errors errors = compare(jpeg, rgb, 2);
  EXPECT_LT(errors.mean_absolute, 3.0);
  EXPECT_LE(errors.worst_in_patch, 2);
}

TEST_F(JpegWriterTest, OddSizesAndOneByOneAreEncoded) {
  for (auto [width, height] : {std::pair{1, 1}, std::pair{17, 3}, std::pair{3, 33}}) {
    SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height));
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width * height) * 3, 77);
    write_picture(path("odd.jpg"), settings_for(width, height, 92), rgb);
    const DecodedJpeg jpeg = decode_jpeg(fs::path(path("odd.jpg")));
    EXPECT_EQ(jpeg.width, width);
    EXPECT_EQ(jpeg.height, height);
    for (std::uint8_t sample : jpeg.samples) EXPECT_NEAR(sample, 77, 1);
  }
}

TEST_F(JpegWriterTest, LongCommentsAreSplitAcrossMarkers) {
  std::string comment(70000, 'x');
  for (std::size_t i = 0; i < comment.size(); i += 97) comment[i] = static_cast<char>('a' + i % 26);
  const auto rgb = test_picture();
  write_picture(path("a.jpg"), settings_for(picture_width, picture_height, 92, comment), rgb);
  const DecodedJpeg jpeg = decode_jpeg(fs::path(path("a.jpg")));
  ASSERT_EQ(jpeg.comments.size(), 2u);
  EXPECT_EQ(jpeg.comments[0].size(), 65533u);
  EXPECT_EQ(jpeg.comment(), comment);
}

// The same picture to memory and to a file: the same bytes, at 4:4:4 and
// 4:2:0, with a comment split across markers, and past the 64 KiB
// destination buffer (noise at quality 100).
TEST_F(JpegWriterTest, WritesTheSameBytesToMemoryAndToAFile) {
  std::vector<std::uint8_t> noise(300 * 200 * 3);
  std::uint32_t state = 11;
  for (auto& sample : noise) sample = static_cast<std::uint8_t>((state = state * 1103515245u + 12345u) >> 24);
  struct Case {
    WriterSettings settings;
    const std::vector<std::uint8_t>* rgb;
  };
  const auto picture = test_picture();
  const std::vector<Case> cases = {
      {settings_for(picture_width, picture_height, 92, "q92"), &picture},
      {settings_for(picture_width, picture_height, 75, std::string(70000, 'c')), &picture},
      {settings_for(300, 200, 100), &noise},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("quality " + std::to_string(c.settings.quality));
    write_picture(path("a.jpg"), c.settings, *c.rgb);
    MemorySink memory("memory.jpg");
    write_picture(memory, c.settings, *c.rgb);
    EXPECT_GT(memory.bytes().size(), 100u);
    EXPECT_EQ(memory.bytes(), file_bytes(path("a.jpg")));
    const auto* first = reinterpret_cast<const std::uint8_t*>(memory.bytes().data());
    EXPECT_EQ(decode_jpeg(std::span(first, memory.bytes().size())).width, c.settings.width);
  }
}

// A sink whose writes fail: libjpeg's callback hands the sink's own error back.
class FailingSink final : public ByteSink {
 public:
  const std::string& name() const override { return name_; }
  void write(const void*, std::size_t) override { throw IoError(name_, "the sink is full"); }

 private:
  std::string name_ = "failing sink";
};

TEST_F(JpegWriterTest, ErrorsNameTheSink) {
  MemorySink memory("picture in memory");
  try {
    make_writer(memory, settings_for(65501, 8, 92));
    ADD_FAILURE() << "65501 pixels wide was accepted";
  } catch (const LimitExceeded& error) {
    EXPECT_EQ(error.subject(), "picture in memory");
  }
  FailingSink failing;
  const std::vector<std::uint8_t> rgb = test_picture();
  try {
    write_picture(failing, settings_for(picture_width, picture_height, 92), rgb);
    ADD_FAILURE() << "a failing sink went unnoticed";
  } catch (const IoError& error) {
    EXPECT_EQ(error.subject(), "failing sink");
    EXPECT_NE(std::string(error.what()).find("the sink is full"), std::string::npos) << error.what();
  }
}

TEST_F(JpegWriterTest, BadSettingsAreRefused) {
  OutputFile output(path("a.jpg"));
  EXPECT_THROW(make_writer(output, settings_for(8, 8, 0)), std::invalid_argument);
  EXPECT_THROW(make_writer(output, settings_for(8, 8, 101)), std::invalid_argument);
  EXPECT_THROW(make_writer(output, settings_for(0, 8, 92)), std::invalid_argument);
  EXPECT_THROW(make_writer(output, settings_for(65501, 8, 92)), LimitExceeded);
  EXPECT_THROW(make_writer(output, settings_for(8, 65501, 92)), LimitExceeded);
}

TEST_F(JpegWriterTest, RowsMustMatchTheSettings) {
  OutputFile output(path("a.jpg"));
  auto writer = make_writer(output, settings_for(4, 1, 92));
  const std::vector<std::uint8_t> short_row(11), row(12, 5);
  EXPECT_THROW(writer->write_row(std::as_bytes(std::span(short_row))), std::invalid_argument);
  EXPECT_THROW(writer->finish(), std::logic_error);
  writer->write_row(std::as_bytes(std::span(row)));
  EXPECT_THROW(writer->write_row(std::as_bytes(std::span(row))), std::logic_error);
  writer->finish();
  EXPECT_THROW(writer->finish(), std::logic_error);
}

// A failing write inside libjpeg's destination callback must come back as the
// OutputFile's own IoError, not crash through libjpeg's C frames.
// RLIMIT_FSIZE makes write() fail with EFBIG once the temporary passes 4 KiB.
TEST_F(JpegWriterTest, WriteFailureInsideLibjpegBecomesIoError) {
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);

  // Noise at quality 100 compresses badly: well past OutputFile's 256 KiB buffer.
  const std::int64_t width = 600, height = 600;
  std::vector<std::uint8_t> row(static_cast<std::size_t>(width) * 3);
  std::uint32_t state = 7;
  bool caught = false;
  std::string subject;
  {
    OutputFile output(path("full.jpg"));
    auto writer = make_writer(output, settings_for(static_cast<int>(width), static_cast<int>(height), 100));
    try {
      for (std::int64_t y = 0; y < height; ++y) {
        for (auto& sample : row) sample = static_cast<std::uint8_t>((state = state * 1103515245u + 12345u) >> 24);
        writer->write_row(std::as_bytes(std::span(row)));
      }
      writer->finish();
    } catch (const IoError& error) {
      caught = true;
      subject = error.subject();
    }
    if (caught) {
      EXPECT_THROW(writer->write_row(std::as_bytes(std::span(row))), std::logic_error);
      EXPECT_THROW(writer->finish(), std::logic_error);
    }
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous_handler);

  EXPECT_TRUE(caught);
  EXPECT_EQ(subject, path("full.jpg"));
  EXPECT_TRUE(files().empty());
}

}  // namespace
}  // namespace wardtone::jpeg
