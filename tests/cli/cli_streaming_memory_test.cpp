// SPDX-License-Identifier: MIT
// Bounded memory (issue #5): pictures whose float form is several times the
// program's address-space limit are converted under `ulimit -v`, and every
// tile of the output is checked against a whole-picture run on one tile.
//
// The big pictures are one 64x64 tile repeated, so that the test can make and
// check them a row at a time without holding them either, and so that one
// small conversion predicts every byte of the big one.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <png.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "support/address_space_limit.hpp"
#include "support/command.hpp"
#include "support/png_decode.hpp"
#include "support/radiance_fixture.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/formats/openexr.hpp"
#include "wardtone/formats/radiance.hpp"
#include "wardtone/io/output_file.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::RgbeImage;
using testing::run_wardtone;
using testing::TemporaryDirectory;

using testing::address_space_sanitizer;

constexpr std::int64_t tile = 64;
constexpr std::int64_t width = 128 * tile;  // 8192
constexpr std::int64_t height = 64 * tile;  // 4096: 33.5 Mpx
constexpr std::uint64_t float_bytes = static_cast<std::uint64_t>(width * height) * 3 * sizeof(float);  // 384 MiB

// Measured: the program converts this picture from Radiance (file or pipe)
// in 24 to 28 MiB of address space, the executable and its libraries being
// most of it (it cannot start in 22 MiB); from OpenEXR in 28 to 32 MiB.
// 96 MiB leaves room for worker threads and band buffers, yet it is a
// quarter of the picture as floats, below its 8-bit output (96 MiB before
// compression) plus that baseline, and below the Radiance file itself
// (128 MiB): a program holding the picture whole, in any form, cannot pass.
constexpr std::uint64_t limit_kib = 96 * 1024;
static_assert(float_bytes >= 4 * limit_kib * 1024, "the picture must dwarf the limit");

// --threads 2 (see convert()): the test must pass on big machines
// too, so the program gets two threads: parallel code still runs, its
// memory does not scale with the machine (address_space_prelude).
std::string limited() { return testing::address_space_prelude(limit_kib); }

// cd/m², as a light meter would see them: a horizontal gradient over four
// decades, tinted from warm (top) to cool (bottom), a few black pixels, and
// 13 light sources near 1e5 cd/m² (0.3% of the pixels, 70% of the mean).
Vec3 scene_luminance(std::int64_t x, std::int64_t y) {
  const double fx = static_cast<double>(x) / (tile - 1), fy = static_cast<double>(y) / (tile - 1);
  if (x == 0 && y % 8 == 0) return {0.0, 0.0, 0.0};
  if ((5 * x + 3 * y) % 251 == 0) return {1e5, 0.9e5, 0.7e5};
  const double level = std::pow(10.0, -1.0 + 4.0 * fx) * (0.25 + 1.5 * fy);
  const double ripple = 1.0 + 0.2 * std::sin(0.7 * static_cast<double>(x + 3 * y));
  return {level * (0.7 + 0.6 * fy) * ripple, level, level * (1.3 - 0.6 * fy)};
}

// Radiance files hold W/sr/m²: cd/m² / 179.
RgbeImage make_tile() {
  RgbeImage image(tile, tile);
  for (std::int64_t y = 0; y < tile; ++y)
    for (std::int64_t x = 0; x < tile; ++x) {
      const Vec3 l = scene_luminance(x, y);
      image.at(x, y) = radiance::encode_rgbe(static_cast<float>(l[0] / 179.0), static_cast<float>(l[1] / 179.0),
                                             static_cast<float>(l[2] / 179.0));
    }
  return image;
}

// Tile row `y` repeated across the picture's width.
std::vector<radiance::Rgbe> wide_row(const RgbeImage& image, std::int64_t y) {
  std::vector<radiance::Rgbe> row;
  row.reserve(static_cast<std::size_t>(width));
  const auto first = image.pixels.begin() + static_cast<std::ptrdiff_t>(y * tile);
  for (std::int64_t copy = 0; copy < width / tile; ++copy) row.insert(row.end(), first, first + tile);
  return row;
}

// The same header as testing::radiance_file writes, then new-RLE scanlines
// from the library's encoder: each of the tile's rows is encoded once and
// written 64 times, so that making the file costs little more than writing it.
void write_tiled_radiance(const RgbeImage& image, const std::filesystem::path& path) {
  std::vector<std::vector<std::uint8_t>> scanlines(static_cast<std::size_t>(tile));
  for (std::int64_t y = 0; y < tile; ++y)
    radiance::encode_scanline(wide_row(image, y), radiance::ScanlineEncoding::new_rle,
                              scanlines[static_cast<std::size_t>(y)]);
  std::ofstream file(path, std::ios::binary);
  std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n";
  header.append(testing::resolution_line(radiance::Order::minus_y_plus_x, width, height));
  header.push_back('\n');
  file.write(header.data(), static_cast<std::streamsize>(header.size()));
  for (std::int64_t y = 0; y < height; ++y) {
    const auto& scanline = scanlines[static_cast<std::size_t>(y % tile)];
    file.write(reinterpret_cast<const char*>(scanline.data()), static_cast<std::streamsize>(scanline.size()));
  }
  if (!file) throw std::runtime_error("cannot write " + path.string());
}

// The library's OpenEXR writer (half, ZIP, 16 rows at a time), fed rows of
// the decoded tile repeated `copies` times across and down.
void write_tiled_exr(const RgbeImage& image, std::int64_t copies_across, std::int64_t copies_down,
                     const std::filesystem::path& path) {
  OutputFile output(path.string(), OutputAccess::seekable);
  const std::int64_t w = tile * copies_across, h = tile * copies_down;
  auto writer = openexr::make_writer(output, {w, h, {}});
  std::vector<float> tile_row(static_cast<std::size_t>(tile * 3));
  std::vector<float> row;
  row.reserve(static_cast<std::size_t>(w * 3));
  for (std::int64_t y = 0; y < h; ++y) {
    const auto first = image.pixels.begin() + static_cast<std::ptrdiff_t>((y % tile) * tile);
    radiance::decode_rgbe(std::span(first, first + tile), tile_row);
    row.clear();
    for (std::int64_t copy = 0; copy < copies_across; ++copy) row.insert(row.end(), tile_row.begin(), tile_row.end());
    writer->write_row(std::as_bytes(std::span(row)));
  }
  writer->finish();
  output.commit();
}

// Writes `file` into the FIFO `fifo` from a thread of its own, as
// `cat file |` would, so that standard input is a real pipe.
class FifoFeeder {
 public:
  FifoFeeder(std::filesystem::path fifo, std::filesystem::path file) : fifo_(std::move(fifo)) {
    if (::mkfifo(fifo_.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed: " + fifo_.string());
    thread_ = std::thread([this, file = std::move(file)] { feed(file); });
  }
  FifoFeeder(const FifoFeeder&) = delete;
  FifoFeeder& operator=(const FifoFeeder&) = delete;
  ~FifoFeeder() { finish(); }
  // Once the program has finished: whether it read every byte of the file.
  bool complete() {
    finish();
    return complete_;
  }

 private:
  void finish() {
    if (!thread_.joinable()) return;
    // A reader that comes and goes at once releases a writer still waiting to
    // open (the program never ran); its writes then fail and it ends.
    int reader = ::open(fifo_.c_str(), O_RDONLY | O_NONBLOCK);
    if (reader >= 0) ::close(reader);
    thread_.join();
  }

  void feed(const std::filesystem::path& file) {
    // A reader that leaves early must fail the write (EPIPE), not end the
    // test process with SIGPIPE; the signal goes to the writing thread.
    sigset_t pipe_signal;
    sigemptyset(&pipe_signal);
    sigaddset(&pipe_signal, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
    int out = ::open(fifo_.c_str(), O_WRONLY);
    if (out < 0) return;
    std::ifstream in(file, std::ios::binary);
    std::vector<char> chunk(1 << 20);
    bool failed = false;
    while (!failed && in) {
      in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      for (std::streamsize done = 0; done < in.gcount();) {
        ssize_t put = ::write(out, chunk.data() + done, static_cast<std::size_t>(in.gcount() - done));
        if (put < 0 && errno == EINTR) continue;
        if (put < 0) {
          failed = true;
          break;
        }
        done += put;
      }
    }
    ::close(out);
    complete_ = !failed && in.eof();
  }

  std::filesystem::path fifo_;
  bool complete_ = false;
  std::thread thread_;
};

class StreamingMemory : public ::testing::Test {
 protected:
  void SetUp() override {
    if (address_space_sanitizer)
      GTEST_SKIP() << "ulimit -v cannot work under a sanitizer: its shadow memory alone is far beyond any limit";
  }

  std::string path(const std::string& name) const { return (directory / name).string(); }

  // A conversion with the report on standard output; nullopt after a failure.
  std::optional<nlohmann::json> convert(const std::string& input, const std::string& output,
                                        const std::vector<std::string>& extra, const std::string& standard_input = "",
                                        const std::string& prelude = "") {
    std::vector<std::string> arguments{input, "-o", path(output), "--report", "-", "--threads", "2"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    auto result = run_wardtone(arguments, standard_input, prelude);
    EXPECT_EQ(result.exit_code, 0) << input << " -> " << output << (prelude.empty() ? "" : " under " + prelude)
                                   << ":\n" << result.err;
    if (result.exit_code != 0) return std::nullopt;
    return nlohmann::json::parse(result.out);
  }

  // Converts `big` under the limit, then `crop` (one tile) without it, first
  // adapting to its own mean and then to the big picture's Lwa, given as a
  // fixed luminance so that both apply the very same scale factor: then
  // every row of the big output must be the crop's output repeated. Returns
  // the big run's report.
  std::optional<nlohmann::json> check_against_crop(const std::string& big, const std::string& crop,
                                                   const std::vector<std::string>& extra) {
    auto whole = convert(big, "big.png", extra, "", limited());
    if (!whole) return std::nullopt;
    EXPECT_EQ((*whole)["width"], width);
    EXPECT_EQ((*whole)["height"], height);
    const double lwa = (*whole)["Lwa"].get<double>();

    auto crop_mean = convert(crop, "crop-mean.png", extra);
    if (!crop_mean) return std::nullopt;
    const double tile_mean = (*crop_mean)["Lwa"].get<double>();
    // Every tile has the same mean, so the picture's mean is the tile's; only
    // the order of 33 million additions differs.
    EXPECT_NEAR(lwa, tile_mean, 1e-9 * tile_mean);

    std::vector<std::string> fixed = extra;
    fixed.insert(fixed.end(), {"--adapt", fmt::format("{:.17g}", lwa)});
    auto crop_fixed = convert(crop, "crop.png", fixed);
    if (!crop_fixed) return std::nullopt;
    EXPECT_EQ((*crop_fixed)["Lwa"].get<double>(), lwa);
    EXPECT_EQ((*crop_fixed)["n"].get<double>(), (*whole)["n"].get<double>());

    expect_tiled(directory / "big.png", directory / "crop.png");
    return whole;
  }

  // Every tile-sized block of `big` equals `crop`, byte for byte; `big` is
  // read a row at a time (decoded whole it would be 100 MB of samples).
  void expect_tiled(const std::filesystem::path& big, const std::filesystem::path& crop) {
    const test::DecodedPng expected = test::decode_png(crop);
    ASSERT_EQ(expected.width, tile);
    ASSERT_EQ(expected.height, tile);
    ASSERT_EQ(expected.bit_depth, 8);
    ASSERT_EQ(expected.channels, 3);
    // The crop's rows, each repeated across the big picture's width.
    std::vector<std::vector<std::uint8_t>> wide(static_cast<std::size_t>(tile));
    for (std::size_t y = 0; y < wide.size(); ++y) {
      const auto first = expected.samples.begin() + static_cast<std::ptrdiff_t>(y * tile * 3);
      for (std::int64_t copy = 0; copy < width / tile; ++copy) wide[y].insert(wide[y].end(), first, first + tile * 3);
    }
    // Distinct codes in the crop: the comparison means something only if the
    // output is far from flat.
    std::vector<bool> seen(256);
    for (std::uint16_t sample : expected.samples) seen[sample] = true;
    EXPECT_GT(std::count(seen.begin(), seen.end(), true), 100);

    test::PngRowReader reader(big);
    ASSERT_EQ(reader.width(), width);
    ASSERT_EQ(reader.height(), height);
    ASSERT_EQ(reader.bit_depth(), 8);
    ASSERT_EQ(reader.color_type(), PNG_COLOR_TYPE_RGB);
    std::vector<std::uint8_t> row(reader.row_bytes());
    for (std::int64_t y = 0; y < height; ++y) {
      reader.read_row(row);
      const auto& want = wide[static_cast<std::size_t>(y % tile)];
      if (row != want) {
        const auto at = std::mismatch(row.begin(), row.end(), want.begin()).first - row.begin();
        FAIL() << big << ": pixel (" << at / 3 << ", " << y << ") channel " << at % 3 << " is " << int{row[at]}
               << ", the crop's output has " << int{want[at]};
      }
    }
    reader.finish();
  }

  TemporaryDirectory directory;
};

TEST_F(StreamingMemory, RadianceFileAndStandardInputStreamUnderALimitAndMatchTheCrop) {
  const RgbeImage image = make_tile();
  write_tiled_radiance(image, directory / "big.hdr");
  testing::write_file(directory / "tile.hdr", [&] {
    const auto bytes = testing::radiance_file(image);
    return std::string(bytes.begin(), bytes.end());
  }());
  ASSERT_GT(std::filesystem::file_size(directory / "big.hdr"), limit_kib * 1024);

  auto whole = check_against_crop(path("big.hdr"), path("tile.hdr"), {});
  ASSERT_TRUE(whole);

  // The statistic itself, independently of the program's sums: the tile's
  // mean luminance from the stored bytes.
  const Vec3 weights = *luminance_weights(radiance_primaries);
  double sum = 0.0;
  for (const radiance::Rgbe& p : image.pixels) {
    if (p.e == 0) continue;
    sum += 179.0 * (weights[0] * testing::reference_decode(p.r, p.e) + weights[1] * testing::reference_decode(p.g, p.e) +
                    weights[2] * testing::reference_decode(p.b, p.e));
  }
  const double mean = sum / static_cast<double>(tile * tile);
  EXPECT_NEAR((*whole)["Lwa"].get<double>(), mean, 1e-9 * mean);

  // Standard input through a pipe, spooled to a temporary file for the second
  // pass: the same picture as from the file (and the same bytes but for
  // igzip's own variations, docs/PERFORMANCE.md).
  std::optional<nlohmann::json> piped;
  {
    FifoFeeder feeder(directory / "pipe", directory / "big.hdr");
    piped = convert("-", "piped.png", {}, path("pipe"), limited());
    EXPECT_TRUE(feeder.complete()) << "the program stopped reading standard input early";
  }
  ASSERT_TRUE(piped);
  EXPECT_EQ((*piped)["Lwa"].get<double>(), (*whole)["Lwa"].get<double>());
  EXPECT_EQ(test::picture_difference(test::decode_png(directory / "piped.png"), test::decode_png(directory / "big.png")),
            "")
      << "standard input and the file gave different PNGs";
}

TEST_F(StreamingMemory, OpenExrStreamsUnderALimitAndMatchesTheCrop) {
  const RgbeImage image = make_tile();
  write_tiled_exr(image, width / tile, height / tile, directory / "big.exr");
  write_tiled_exr(image, 1, 1, directory / "tile.exr");
  // OpenEXR has no absolute units without whiteLuminance; the values are
  // Radiance's, so 179 makes them cd/m².
  auto whole = check_against_crop(path("big.exr"), path("tile.exr"), {"--scale", "179"});
  ASSERT_TRUE(whole);
  EXPECT_EQ((*whole)["format"], "openexr");
}

}  // namespace
}  // namespace wardtone
