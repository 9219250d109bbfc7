// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../../src/formats/radiance/radiance_detail.hpp"
#include "support/command.hpp"
#include "support/radiance_fixture.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/radiance.hpp"

namespace wardtone::radiance {
namespace {

using testing::FloatImage;
using testing::memory_input;
using testing::radiance_file;
using testing::RadianceFileOptions;
using testing::read_all;
using testing::RgbeImage;

constexpr Order all_orders[] = {Order::minus_y_plus_x, Order::minus_y_minus_x, Order::plus_y_plus_x,
                                Order::plus_y_minus_x, Order::plus_x_plus_y,   Order::plus_x_minus_y,
                                Order::minus_x_plus_y, Order::minus_x_minus_y};
constexpr ScanlineEncoding all_encodings[] = {ScanlineEncoding::new_rle, ScanlineEncoding::old_rle,
                                              ScanlineEncoding::flat};

const char* name(ScanlineEncoding encoding) {
  switch (encoding) {
    case ScanlineEncoding::new_rle:
      return "new RLE";
    case ScanlineEncoding::old_rle:
      return "old RLE";
    case ScanlineEncoding::flat:
      return "flat";
  }
  return "?";
}

// Each pixel names its own display position: red 128 + column, green 128 + row.
RgbeImage coordinate_image(std::int64_t width, std::int64_t height) {
  RgbeImage image(width, height);
  for (std::int64_t row = 0; row < height; ++row)
    for (std::int64_t column = 0; column < width; ++column)
      image.at(column, row) = {static_cast<std::uint8_t>(128 + column), static_cast<std::uint8_t>(128 + row), 200, 136};
  return image;
}

// Blocks of equal pixels, so that every encoding has runs to make.
RgbeImage block_image(std::int64_t width, std::int64_t height) {
  RgbeImage image(width, height);
  for (std::int64_t row = 0; row < height; ++row)
    for (std::int64_t column = 0; column < width; ++column)
      image.at(column, row) = {static_cast<std::uint8_t>(128 + column / 4), static_cast<std::uint8_t>(128 + row / 3),
                               200, static_cast<std::uint8_t>(137 + column / 5)};
  return image;
}

// Exact comparison: every decoded value is (mantissa + 0.5) * 2^(e - 136).
void expect_image(const FloatImage& decoded, const RgbeImage& stored) {
  ASSERT_EQ(decoded.width, stored.width);
  ASSERT_EQ(decoded.height, stored.height);
  for (std::int64_t row = 0; row < stored.height; ++row)
    for (std::int64_t column = 0; column < stored.width; ++column) {
      const Rgbe& pixel = stored.at(column, row);
      const float* rgb = decoded.at(column, row);
      ASSERT_EQ(rgb[0], testing::reference_decode(pixel.r, pixel.e)) << "column " << column << " row " << row;
      ASSERT_EQ(rgb[1], testing::reference_decode(pixel.g, pixel.e)) << "column " << column << " row " << row;
      ASSERT_EQ(rgb[2], testing::reference_decode(pixel.b, pixel.e)) << "column " << column << " row " << row;
    }
}

FloatImage decode_file(const std::vector<std::uint8_t>& bytes, std::size_t band_bytes = detail::default_band_bytes) {
  std::unique_ptr<ImageReader> reader = detail::open_reader(memory_input(bytes), band_bytes);
  return read_all(*reader);
}

template <class Error>
std::string read_error(const std::vector<std::uint8_t>& bytes) {
  try {
    decode_file(bytes);
  } catch (const Error& error) {
    EXPECT_EQ(error.subject(), "memory.hdr");
    return error.what();
  }
  ADD_FAILURE() << "no error of the expected type";
  return {};
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

// The first pass records where each scanline starts; later passes decode
// their bands' scanlines on every thread from those offsets. Every
// encoding, mixed in one file, reads the same in every pass and for any
// thread count, and the values are the stored ones.
TEST(RadianceReader, LaterPassesDecodeBandsInParallelAsTheFirstPassDid) {
  // Bands of 40 rows of 1000 pixels: above the pixels a band needs to be
  // shared over the threads; the last band has 17 rows.
  constexpr std::int64_t width = 1000, height = 97, band = 40;
  const RgbeImage stored = block_image(width, height);
  RadianceFileOptions options;
  options.encodings = {ScanlineEncoding::new_rle, ScanlineEncoding::old_rle, ScanlineEncoding::flat};
  const auto bytes = radiance_file(stored, options);
  const std::size_t row_floats = width * 3;
  for (const std::size_t threads : {std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    std::unique_ptr<ImageReader> reader = detail::open_reader(memory_input(bytes), row_floats * 4 * band);
    std::vector<std::vector<float>> passes;
    for (int pass = 0; pass < 3; ++pass) {
      if (pass > 0) reader->restart();
      std::vector<float> rows(row_floats * height);
      for (std::int64_t first = 0; first < height; first += band) {
        const auto count = static_cast<std::size_t>(std::min(band, height - first));
        reader->read_rows(std::span(rows).subspan(static_cast<std::size_t>(first) * row_floats, count * row_floats));
      }
      passes.push_back(std::move(rows));
    }
    FloatImage decoded(width, height);
    decoded.rgb = passes.front();
    expect_image(decoded, stored);
    EXPECT_EQ(passes[1], passes[0]);
    EXPECT_EQ(passes[2], passes[0]);
  }
}

// Pixels with few repeats, so that a new-RLE line is mostly literals and
// nearly as long as a flat one.
RgbeImage scattered_image(std::int64_t width, std::int64_t height) {
  RgbeImage image(width, height);
  std::uint32_t state = 12345;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;
    return static_cast<std::uint8_t>(state >> 24);
  };
  for (std::int64_t row = 0; row < height; ++row)
    for (std::int64_t column = 0; column < width; ++column)
      image.at(column, row) = {static_cast<std::uint8_t>(128 | next()), next(), next(),
                               static_cast<std::uint8_t>(120 + (column / 64 + row) % 30)};
  return image;
}

// The bytes decode_scanline consumes from the start of `bytes`.
std::size_t decoded_bytes(const std::vector<std::uint8_t>& bytes, std::size_t width) {
  InputFile input = InputFile::from_memory("line", bytes.data(), bytes.size());
  std::vector<Rgbe> pixels(width);
  decode_scanline(input, pixels);
  return static_cast<std::size_t>(input.position());
}

TEST(RadianceScanlineBytes, AreWhatTheDecoderConsumes) {
  const RgbeImage blocks = block_image(300, 3), scattered = scattered_image(300, 3);
  for (const RgbeImage* image : {&blocks, &scattered})
    for (std::int64_t row = 0; row < image->height; ++row) {
      const std::span<const Rgbe> pixels(&image->at(0, row), 300);
      std::vector<std::uint8_t> line;
      encode_scanline(pixels, ScanlineEncoding::new_rle, line);
      const std::size_t length = line.size();
      line.insert(line.end(), {2, 2, 1, 44, 9, 9});  // the next line's start
      EXPECT_EQ(detail::new_rle_scanline_bytes(line, 300), length);
      EXPECT_EQ(decoded_bytes(line, 300), length);
      // Cut anywhere, the line does not end within the bytes.
      for (std::size_t cut : {std::size_t{0}, std::size_t{3}, std::size_t{4}, length / 2, length - 1})
        EXPECT_EQ(detail::new_rle_scanline_bytes(std::span(line).first(cut), 300), 0u) << "cut at " << cut;
    }
  // Empty literals (code 0) are legal and cost a byte; no writer emits them.
  std::vector<std::uint8_t> empty_literals = {2, 2, 0, 9, 0, 9, 1, 2, 3, 4, 5, 6, 7, 8, 9, 0};
  for (int component = 1; component < 4; ++component) empty_literals.insert(empty_literals.end(), {128 + 9, 130});
  EXPECT_EQ(detail::new_rle_scanline_bytes(empty_literals, 9), empty_literals.size());
  EXPECT_EQ(decoded_bytes(empty_literals, 9), empty_literals.size());
}

TEST(RadianceScanlineBytes, AreNoneForOtherEncodingsAndDamagedLines) {
  const RgbeImage image = block_image(300, 1);
  const std::span<const Rgbe> pixels(&image.at(0, 0), 300);
  for (ScanlineEncoding encoding : {ScanlineEncoding::old_rle, ScanlineEncoding::flat}) {
    std::vector<std::uint8_t> line;
    encode_scanline(pixels, encoding, line);
    EXPECT_EQ(detail::new_rle_scanline_bytes(line, 300), 0u) << name(encoding);
  }
  std::vector<std::uint8_t> line;
  encode_scanline(pixels, ScanlineEncoding::new_rle, line);
  EXPECT_EQ(detail::new_rle_scanline_bytes(line, 301), 0u);  // the length it states is another
  // Below Radiance's MINELEN every line is old RLE or flat.
  EXPECT_EQ(detail::new_rle_scanline_bytes(std::vector<std::uint8_t>{2, 2, 0, 7, 128 + 7, 1, 128 + 7, 1, 128 + 7, 1,
                                                                     128 + 7, 1},
                                           7),
            0u);
  const std::vector<std::uint8_t> run_past_end = {2, 2, 0, 9, 128 + 10, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(detail::new_rle_scanline_bytes(run_past_end, 9), 0u);
  const std::vector<std::uint8_t> literal_past_end = {2, 2, 0, 9, 10, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 0, 0, 0, 0};
  EXPECT_EQ(detail::new_rle_scanline_bytes(literal_past_end, 9), 0u);
}

// The first pass's parallel path needs two usable threads, on one CPU too.
template <typename Body>
void on_two_threads(Body&& body) {
  const tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  tbb::task_arena(2).execute(body);
}

constexpr std::int64_t scattered_width = 2000, scattered_height = 300, scattered_band = 100;

// The next `rows` rows through read_rows, as the pipeline reads them.
std::vector<float> read_band(ImageReader& reader, std::int64_t rows) {
  std::vector<float> band(static_cast<std::size_t>(reader.info().width * 3 * rows));
  reader.read_rows(band);
  return band;
}

// The whole picture in bands of 100 rows.
std::vector<float> read_in_bands(ImageReader& reader) {
  std::vector<float> all;
  for (std::int64_t first = 0; first < reader.info().height; first += scattered_band) {
    const std::vector<float> band =
        read_band(reader, std::min(scattered_band, reader.info().height - first));
    all.insert(all.end(), band.begin(), band.end());
  }
  return all;
}

std::vector<std::uint8_t> scattered_file(const std::vector<ScanlineEncoding>& encodings = {}) {
  RadianceFileOptions options;
  options.encodings = encodings;
  return radiance_file(scattered_image(scattered_width, scattered_height), options);
}

// Both passes over a file on disk, on two threads: the first finds every
// scanline by its run codes, and both give the stored pixels.
void expect_both_passes_on_disk_read(const RgbeImage& stored, const std::vector<std::uint8_t>& bytes,
                                     std::int64_t found_by_their_codes) {
  testing::TemporaryDirectory directory;
  const auto path = directory / "picture.hdr";
  testing::write_file(path, std::string(bytes.begin(), bytes.end()));
  on_two_threads([&] {
    std::unique_ptr<ImageReader> reader = open_reader(InputFile::open(path.string()));
    FloatImage decoded(stored.width, stored.height);
    decoded.rgb = read_in_bands(*reader);
    expect_image(decoded, stored);
    EXPECT_EQ(detail::scanlines_found_by_their_codes(*reader), found_by_their_codes);
    reader->restart();
    EXPECT_EQ(read_in_bands(*reader), decoded.rgb);
  });
}

// A file on disk, so that the first pass reads past InputFile's buffer:
// mostly-literal lines of 2000 pixels, about 8 KB each, so that a band of
// 100 lines is about 800 KB, read on both threads, and what is read past a
// band serves the next. Every line is found by its run codes and decoded on
// every thread; the pixels are the stored ones, in the first pass and the
// next.
TEST(RadianceReader, TheFirstPassFindsTheScanlinesAndDecodesThemOnEveryThread) {
  expect_both_passes_on_disk_read(scattered_image(scattered_width, scattered_height), scattered_file(),
                                  scattered_height);
}

// A band too small to share (50 rows of 100 pixels) is decoded and, in a
// later pass, read in one piece on the calling thread.
TEST(RadianceReader, ABandTooSmallToShareIsReadAndDecodedInTurn) {
  const RgbeImage stored = scattered_image(100, 50);
  expect_both_passes_on_disk_read(stored, radiance_file(stored, RadianceFileOptions{}), 0);
}

// The first pass reads each band's expected bytes on every thread (the
// last band's length and an eighth; the first band's RGBE bytes): a band of
// runs after one of literals reads far past its end, a band of literals
// after one of runs reads on in turn, and the pixels are the same.
TEST(RadianceReader, BandsFarShorterOrLongerThanTheLastReadTheSame) {
  const RgbeImage runs = block_image(scattered_width, scattered_height);
  const RgbeImage literals = scattered_image(scattered_width, scattered_height);
  RgbeImage stored(scattered_width, scattered_height);
  for (std::int64_t row = 0; row < scattered_height; ++row)
    for (std::int64_t column = 0; column < scattered_width; ++column)
      stored.at(column, row) = (row / scattered_band == 1 ? literals : runs).at(column, row);
  expect_both_passes_on_disk_read(stored, radiance_file(stored, RadianceFileOptions{}), scattered_height);
}

// A later pass reads each band's bytes on every thread, at the offsets the
// first pass recorded: a file cut short between the passes is an error that
// names it, not pixels made up.
TEST(RadianceReaderErrors, AFileCutShortBetweenThePassesIsAnError) {
  testing::TemporaryDirectory directory;
  const auto path = directory / "cut.hdr";
  const std::vector<std::uint8_t> bytes = scattered_file();
  testing::write_file(path, std::string(bytes.begin(), bytes.end()));
  on_two_threads([&] {
    std::unique_ptr<ImageReader> reader = open_reader(InputFile::open(path.string()));
    read_in_bands(*reader);
    std::filesystem::resize_file(path, bytes.size() / 2);
    reader->restart();
    try {
      read_in_bands(*reader);
      ADD_FAILURE() << "a cut file was read whole";
    } catch (const Error& error) {
      EXPECT_EQ(error.subject(), path.string());
      EXPECT_NE(std::string(error.what()).find("the file became shorter"), std::string::npos) << error.what();
    }
  });
}

// A pass restarted part way, as a crop's does, finds and decodes the same.
TEST(RadianceReader, AFirstPassRestartedPartWayReadsTheSame) {
  const std::vector<std::uint8_t> bytes = scattered_file();
  const FloatImage expected = decode_file(bytes);
  on_two_threads([&] {
    std::unique_ptr<ImageReader> reader = open_reader(memory_input(bytes));
    const std::vector<float> first_band = read_band(*reader, 100);
    reader->restart();
    EXPECT_EQ(read_in_bands(*reader), expected.rgb);
    EXPECT_EQ(std::vector<float>(expected.rgb.begin(), expected.rgb.begin() + first_band.size()), first_band);
    reader->restart();
    EXPECT_EQ(read_in_bands(*reader), expected.rgb);
  });
}

// Lines of another encoding end the search: the first pass reads the rest
// of the file in turn, with the same pixels.
TEST(RadianceReader, ALineOfAnotherEncodingEndsTheSearchForThePass) {
  std::vector<ScanlineEncoding> every_eighth_flat(7, ScanlineEncoding::new_rle);
  every_eighth_flat.push_back(ScanlineEncoding::flat);
  const std::vector<ScanlineEncoding> cases[] = {every_eighth_flat, {ScanlineEncoding::old_rle}};
  const std::int64_t found[] = {7, 0};
  for (std::size_t c = 0; c < 2; ++c) {
    SCOPED_TRACE(c == 0 ? "every eighth line flat" : "old RLE");
    const std::vector<std::uint8_t> bytes = scattered_file(cases[c]);
    const FloatImage expected = decode_file(bytes);
    on_two_threads([&] {
      std::unique_ptr<ImageReader> reader = open_reader(memory_input(bytes));
      EXPECT_EQ(read_in_bands(*reader), expected.rgb);
      EXPECT_EQ(detail::scanlines_found_by_their_codes(*reader), found[c]);
    });
  }
}

// A line padded with empty literals past the longest a writer makes is not
// looked for (the band's memory stays bounded): it and the rest of its band
// are decoded in turn, and the next band's lines are found again.
TEST(RadianceReader, ALinePaddedPastAnyWritersLengthIsDecodedInTurn) {
  const RgbeImage image = scattered_image(scattered_width, scattered_height);
  std::vector<std::uint8_t> bytes = testing::bytes_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 300 +X 2000\n");
  for (std::int64_t row = 0; row < scattered_height; ++row) {
    std::vector<std::uint8_t> line;
    encode_scanline(std::span<const Rgbe>(&image.at(0, row), scattered_width), ScanlineEncoding::new_rle, line);
    if (row == 119)  // empty literals after the header
      line.insert(line.begin() + 4, detail::max_new_rle_scanline_bytes(scattered_width), std::uint8_t{0});
    bytes.insert(bytes.end(), line.begin(), line.end());
  }
  const FloatImage expected = decode_file(bytes);
  expect_image(expected, image);
  on_two_threads([&] {
    std::unique_ptr<ImageReader> reader = open_reader(memory_input(bytes));
    EXPECT_EQ(read_in_bands(*reader), expected.rgb);
    EXPECT_EQ(detail::scanlines_found_by_their_codes(*reader), 100 + 19 + 100);
  });
}

// Damage among lines the first pass finds is decoded in turn and named as
// it always was: a run past the end of line 151, a file cut in line 300.
TEST(RadianceReaderErrors, DamageAmongFoundLinesIsNamedAsBefore) {
  const RgbeImage image = scattered_image(scattered_width, scattered_height);
  std::vector<std::uint8_t> damaged = testing::bytes_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 300 +X 2000\n");
  for (std::int64_t row = 0; row < scattered_height; ++row) {
    if (row == 150) {
      damaged.insert(damaged.end(), {2, 2, static_cast<std::uint8_t>(scattered_width >> 8),
                                     static_cast<std::uint8_t>(scattered_width & 255)});
      for (int run = 0; run < 16; ++run) damaged.insert(damaged.end(), {128 + 127, 7});  // 2032 > 2000
    } else {
      encode_scanline(std::span<const Rgbe>(&image.at(0, row), scattered_width), ScanlineEncoding::new_rle, damaged);
    }
  }
  std::vector<std::uint8_t> cut = scattered_file();
  cut.resize(cut.size() - 100);
  const std::pair<const std::vector<std::uint8_t>*, const char*> cases[] = {
      {&damaged, "memory.hdr: RLE run past the end of a line (scanline 151 of 300)"},
      {&cut, "memory.hdr: truncated: scanline 300 of 300 ends early"}};
  for (const auto& [bytes, message] : cases) {
    for (const bool two : {false, true}) {
      SCOPED_TRACE(std::string(message) + (two ? ", 2 threads" : ", 1 thread"));
      auto read = [&, bytes = bytes, message = message] {
        std::unique_ptr<ImageReader> reader = open_reader(memory_input(*bytes));
        try {
          read_in_bands(*reader);
          ADD_FAILURE() << "the damaged line was read";
        } catch (const CorruptInput& error) {
          EXPECT_STREQ(error.what(), message);
        }
      };
      if (two) {
        on_two_threads(read);
      } else {
        tbb::task_arena(1).execute(read);
      }
    }
  }
}

TEST(RadianceReader, EveryOrderAndEncodingPutsEachPixelInPlace) {
  for (Order order : all_orders) {
    for (ScanlineEncoding encoding : all_encodings) {
      // New RLE needs scanlines of 8 or more, whichever axis they run along.
      const bool rle = encoding == ScanlineEncoding::new_rle;
      const RgbeImage image = rle ? coordinate_image(13, 9) : coordinate_image(11, 7);
      RadianceFileOptions options;
      options.order = order;
      options.encodings = {encoding};
      SCOPED_TRACE(testing::resolution_line(order, image.width, image.height) + ", " + name(encoding));
      const std::vector<std::uint8_t> bytes = radiance_file(image, options);
      std::unique_ptr<ImageReader> reader = open_reader(memory_input(bytes));
      EXPECT_EQ(reader->info().width, image.width);
      EXPECT_EQ(reader->info().height, image.height);
      expect_image(read_all(*reader), image);
    }
  }
}

TEST(RadianceReader, RunsDecodeInEveryOrderAndEncoding) {
  for (Order order : all_orders) {
    for (ScanlineEncoding encoding : all_encodings) {
      const RgbeImage image = block_image(17, 10);
      RadianceFileOptions options;
      options.order = order;
      options.encodings = {encoding};
      SCOPED_TRACE(testing::resolution_line(order, image.width, image.height) + ", " + name(encoding));
      const std::vector<std::uint8_t> bytes = radiance_file(image, options);
      if (encoding != ScanlineEncoding::flat) {
        EXPECT_LT(bytes.size(), 17u * 10u * 4u);  // runs were made
      }
      expect_image(decode_file(bytes), image);
    }
  }
}

TEST(RadianceReader, EncodingsMayChangeFromLineToLine) {
  for (Order order : {Order::minus_y_plus_x, Order::plus_y_minus_x, Order::plus_x_minus_y, Order::minus_x_plus_y}) {
    const RgbeImage image = block_image(13, 9);
    RadianceFileOptions options;
    options.order = order;
    options.encodings = {ScanlineEncoding::new_rle, ScanlineEncoding::old_rle, ScanlineEncoding::flat,
                         ScanlineEncoding::old_rle};
    SCOPED_TRACE(testing::resolution_line(order, image.width, image.height));
    expect_image(decode_file(radiance_file(image, options)), image);
  }
}

TEST(RadianceReader, BandsSmallerThanThePicture) {
  const RgbeImage image = coordinate_image(13, 9);
  const std::size_t row_bytes = 13 * 3 * sizeof(float);
  for (Order order : all_orders) {
    RadianceFileOptions options;
    options.order = order;
    const std::vector<std::uint8_t> bytes = radiance_file(image, options);
    // Two rows per band (five bands, the last one short), one row, and a
    // limit below one row that must still give one.
    for (std::size_t band_bytes : {2 * row_bytes + 7, row_bytes, std::size_t{1}}) {
      SCOPED_TRACE(testing::resolution_line(order, 13, 9) + ", band of " + std::to_string(band_bytes) + " bytes");
      std::unique_ptr<ImageReader> reader = detail::open_reader(memory_input(bytes), band_bytes);
      expect_image(read_all(*reader), image);
      reader->restart();
      expect_image(read_all(*reader), image);
    }
  }
}

TEST(RadianceReader, RestartInTheMiddleOfAPass) {
  const RgbeImage image = coordinate_image(13, 9);
  for (Order order : {Order::minus_y_plus_x, Order::minus_y_minus_x, Order::plus_y_plus_x, Order::minus_x_minus_y}) {
    RadianceFileOptions options;
    options.order = order;
    const std::vector<std::uint8_t> bytes = radiance_file(image, options);
    std::unique_ptr<ImageReader> reader = detail::open_reader(memory_input(bytes), 3 * 13 * 12);
    std::vector<float> row(13 * 3);
    for (int i = 0; i < 5; ++i) reader->read_row(row);
    EXPECT_EQ(row[1], 128.5f + 4);  // green names the row
    reader->restart();
    SCOPED_TRACE(testing::resolution_line(order, 13, 9));
    expect_image(read_all(*reader), image);
  }
}

TEST(RadianceReader, ReadingPastTheLastRowIsALogicError) {
  for (Order order : {Order::minus_y_plus_x, Order::plus_x_plus_y}) {
    RadianceFileOptions options;
    options.order = order;
    const std::vector<std::uint8_t> bytes = radiance_file(coordinate_image(8, 8), options);
    std::unique_ptr<ImageReader> reader = open_reader(memory_input(bytes));
    read_all(*reader);
    std::vector<float> row(8 * 3);
    EXPECT_THROW(reader->read_row(row), std::logic_error);
    std::vector<float> wrong(5);
    reader->restart();
    EXPECT_THROW(reader->read_row(wrong), std::invalid_argument);
  }
}

TEST(RadianceReader, FloatPicturesThroughTheFixture) {
  FloatImage image(10, 9);
  for (std::int64_t row = 0; row < 9; ++row)
    for (std::int64_t column = 0; column < 10; ++column) {
      float* rgb = image.at(column, row);
      rgb[0] = static_cast<float>(column) * 1e3f + 1.0f;
      rgb[1] = static_cast<float>(row) * 0.01f;
      rgb[2] = std::ldexp(1.0f, static_cast<int>(row + column) - 20);
    }
  for (Order order : all_orders) {
    RadianceFileOptions options;
    options.order = order;
    options.encodings = {ScanlineEncoding::old_rle, ScanlineEncoding::new_rle};
    SCOPED_TRACE(testing::resolution_line(order, 10, 9));
    const FloatImage decoded = decode_file(radiance_file(image, options));
    for (std::int64_t row = 0; row < 9; ++row)
      for (std::int64_t column = 0; column < 10; ++column) {
        const float* in = image.at(column, row);
        const float* out = decoded.at(column, row);
        for (int c = 0; c < 3; ++c) ASSERT_LE(std::abs(out[c] - in[c]), in[0] / 256) << column << ' ' << row;
      }
  }
}

TEST(RadianceReader, TrailingBytesAreIgnored) {
  const RgbeImage image = coordinate_image(9, 3);
  std::vector<std::uint8_t> bytes = radiance_file(image);
  bytes.insert(bytes.end(), {2, 2, 0, 9, 1, 2, 3});
  expect_image(decode_file(bytes), image);
}

TEST(RadianceReader, InfoComesFromTheHeader) {
  RadianceFileOptions options;
  options.header_lines = {"EXPOSURE=2", "FORMAT=32-bit_rle_xyze"};
  std::unique_ptr<ImageReader> reader = open_reader(memory_input(radiance_file(coordinate_image(9, 3), options)));
  EXPECT_EQ(reader->info().format, "radiance-xyze");
  EXPECT_EQ(reader->info().to_absolute[1], 0.5);
}

// --- Broken pixel data ------------------------------------------------------

// A 9 x 3 new-RLE picture whose scanlines are given as bytes; padding keeps
// it past the size check so that the decoder meets the damage.
std::vector<std::uint8_t> file_of_scanlines(const std::string& resolution,
                                            const std::vector<std::vector<std::uint8_t>>& scanlines) {
  std::vector<std::uint8_t> bytes = testing::bytes_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" + resolution + "\n");
  for (const auto& scanline : scanlines) bytes.insert(bytes.end(), scanline.begin(), scanline.end());
  return bytes;
}

std::vector<std::uint8_t> good_scanline(std::size_t width) {
  std::vector<Rgbe> pixels(width, Rgbe{128, 64, 32, 130});
  std::vector<std::uint8_t> bytes;
  encode_scanline(pixels, width >= 8 ? ScanlineEncoding::new_rle : ScanlineEncoding::flat, bytes);
  return bytes;
}

TEST(RadianceReaderErrors, NewRleRunPastTheEndNamesTheScanline) {
  const std::vector<std::uint8_t> damaged = {2, 2, 0, 9, 128 + 10, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const std::string message =
      read_error<CorruptInput>(file_of_scanlines("-Y 3 +X 9", {good_scanline(9), damaged, good_scanline(9)}));
  EXPECT_CONTAINS(message, "RLE run past the end of a line");
  EXPECT_CONTAINS(message, "scanline 2 of 3");
}

TEST(RadianceReaderErrors, OldRleRunPastTheEndNamesTheScanline) {
  // X-major: file scanlines are the 4 columns, 3 pixels long.
  const std::vector<std::uint8_t> damaged = {128, 0, 0, 129, 1, 1, 1, 3};
  const std::string message = read_error<CorruptInput>(
      file_of_scanlines("+X 4 -Y 3", {good_scanline(3), good_scanline(3), good_scanline(3), damaged}));
  EXPECT_CONTAINS(message, "RLE run past the end of a line");
  EXPECT_CONTAINS(message, "scanline 4 of 4");
}

TEST(RadianceReaderErrors, ScanlineLengthMismatch) {
  std::vector<std::uint8_t> damaged = good_scanline(9);
  damaged[3] = 10;
  const std::string message =
      read_error<CorruptInput>(file_of_scanlines("-Y 3 +X 9", {good_scanline(9), good_scanline(9), damaged}));
  EXPECT_CONTAINS(message, "scanline length mismatch");
  EXPECT_CONTAINS(message, "scanline 3 of 3 says 10 pixels, the picture has 9");
}

TEST(RadianceReaderErrors, TruncatedPixelData) {
  std::vector<std::uint8_t> bytes = radiance_file(coordinate_image(9, 3));
  bytes.resize(bytes.size() - 5);
  EXPECT_CONTAINS(read_error<CorruptInput>(bytes), "truncated: scanline 3 of 3 ends early");
  // The same in a banded order, whose decoding starts at the first read_row.
  RadianceFileOptions options;
  options.order = Order::plus_y_plus_x;
  std::vector<std::uint8_t> banded = radiance_file(coordinate_image(9, 3), options);
  banded.resize(banded.size() - 5);
  EXPECT_CONTAINS(read_error<CorruptInput>(banded), "truncated: scanline 3 of 3 ends early");
}

// --- Writer ----------------------------------------------------------------

std::string file_text(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

FloatImage gradient(std::int64_t width, std::int64_t height) {
  FloatImage image(width, height);
  for (std::int64_t row = 0; row < height; ++row)
    for (std::int64_t column = 0; column < width; ++column) {
      float* rgb = image.at(column, row);
      rgb[0] = std::ldexp(1.0f + column * 0.37f, static_cast<int>(row) * 5 - 10);
      rgb[1] = rgb[0] * 0.25f;
      rgb[2] = column % 3 == 0 ? 0.0f : 3.0f;
    }
  return image;
}

void write_picture(const std::filesystem::path& path, const FloatImage& image, const WriterSettings& settings) {
  OutputFile output(path.string());
  std::unique_ptr<ImageWriter> writer = make_writer(output, settings);
  EXPECT_EQ(writer->sample_type(), SampleType::float32);
  for (std::int64_t row = 0; row < image.height; ++row)
    writer->write_row(
        std::as_bytes(std::span<const float>(image.at(0, row), static_cast<std::size_t>(image.width * 3))));
  writer->finish();
  output.commit();
}

void expect_close(const FloatImage& decoded, const FloatImage& written) {
  ASSERT_EQ(decoded.width, written.width);
  ASSERT_EQ(decoded.height, written.height);
  for (std::int64_t row = 0; row < written.height; ++row)
    for (std::int64_t column = 0; column < written.width; ++column) {
      const float* in = written.at(column, row);
      const float* out = decoded.at(column, row);
      const float largest = std::max({in[0], in[1], in[2]});
      for (int c = 0; c < 3; ++c) ASSERT_LE(std::abs(out[c] - in[c]), largest / 256) << column << ' ' << row;
    }
}

TEST(RadianceWriter, RoundTripWithHeaderFacts) {
  testing::TemporaryDirectory directory;
  for (std::int64_t width : {20, 5}) {  // new RLE, then flat
    const FloatImage image = gradient(width, 4);
    WriterSettings settings;
    settings.width = width;
    settings.height = 4;
    settings.exposure = 0.1234567891;
    settings.primaries = srgb_primaries;
    settings.header_lines = {"SOFTWARE=wardtone test"};
    const std::filesystem::path path = directory / ("out" + std::to_string(width) + ".hdr");
    write_picture(path, image, settings);

    const std::string text = file_text(path);
    const std::string header =
        "#?RADIANCE\nSOFTWARE=wardtone test\nEXPOSURE=0.123456789\n"
        "PRIMARIES= 0.64 0.33 0.3 0.6 0.15 0.06 0.3127 0.329\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X " +
        std::to_string(width) + "\n";
    EXPECT_EQ(text.substr(0, header.size()), header);
    if (width == 5) {
      EXPECT_EQ(text.size(), header.size() + 5 * 4 * 4);
    } else {
      EXPECT_EQ(text.substr(header.size(), 4), std::string("\2\2\0\x14", 4));
    }

    std::unique_ptr<ImageReader> reader = open_reader(InputFile::open(path.string()));
    EXPECT_DOUBLE_EQ(reader->info().exposure, 0.123456789);
    EXPECT_EQ(reader->info().software, "wardtone test");
    EXPECT_EQ(reader->info().primaries.white.x, 0.3127);
    EXPECT_TRUE(reader->info().warnings.empty());
    expect_close(read_all(*reader), image);
  }
}

TEST(RadianceWriter, DefaultsWriteAMinimalHeader) {
  testing::TemporaryDirectory directory;
  WriterSettings settings;
  settings.width = 9;
  settings.height = 2;
  write_picture(directory / "plain.hdr", gradient(9, 2), settings);
  const std::string plain = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 9\n";
  EXPECT_EQ(file_text(directory / "plain.hdr").substr(0, plain.size()), plain);

  settings.xyze = true;
  settings.primaries = srgb_primaries;  // meaningless for XYZ, so not written
  write_picture(directory / "xyz.hdr", gradient(9, 2), settings);
  const std::string xyz = "#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 2 +X 9\n";
  EXPECT_EQ(file_text(directory / "xyz.hdr").substr(0, xyz.size()), xyz);
  std::unique_ptr<ImageReader> reader = open_reader(InputFile::open((directory / "xyz.hdr").string()));
  EXPECT_EQ(reader->info().format, "radiance-xyze");
}

TEST(RadianceWriter, MisuseIsALogicError) {
  testing::TemporaryDirectory directory;
  OutputFile output((directory / "bad.hdr").string());
  WriterSettings settings;
  settings.width = 3;
  settings.height = 2;
  std::unique_ptr<ImageWriter> writer = make_writer(output, settings);
  const std::vector<float> row(9, 1.0f);
  writer->write_row(std::as_bytes(std::span<const float>(row)));
  EXPECT_THROW(writer->finish(), std::logic_error);
  EXPECT_THROW(writer->write_row(std::as_bytes(std::span<const float>(row).first(6))), std::invalid_argument);
  writer->write_row(std::as_bytes(std::span<const float>(row)));
  EXPECT_THROW(writer->write_row(std::as_bytes(std::span<const float>(row))), std::logic_error);
  writer->finish();

  WriterSettings bad = settings;
  bad.width = 0;
  EXPECT_THROW(make_writer(output, bad), std::invalid_argument);
  bad = settings;
  bad.exposure = 0.0;
  EXPECT_THROW(make_writer(output, bad), std::invalid_argument);
  bad = settings;
  bad.header_lines = {"SOFTWARE=a\nEXPOSURE=3"};
  EXPECT_THROW(make_writer(output, bad), std::invalid_argument);
}

}  // namespace
}  // namespace wardtone::radiance
