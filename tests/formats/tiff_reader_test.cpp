// SPDX-License-Identifier: MIT
#include <fcntl.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/shared_data.hpp"
#include "support/tiff_files.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/errors.hpp"
#include "formats/tiff/tiff_detail.hpp"
#include "wardtone/formats/tiff.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone {
namespace {

namespace fs = std::filesystem;
using testing::HandDecodedLogLuv;
using testing::MemoryTiff;
using testing::RawEntry;
using testing::StoredTiff;

InputFile memory_input(const std::vector<std::uint8_t>& bytes, const std::string& name = "test.tif") {
  return InputFile::from_memory(name, bytes.data(), bytes.size());
}

std::vector<float> read_all(ImageReader& reader) {
  const ImageInfo& info = reader.info();
  const auto row_floats = static_cast<std::size_t>(info.width) * 3;
  std::vector<float> all(row_floats * static_cast<std::size_t>(info.height));
  for (std::int64_t y = 0; y < info.height; ++y)
    reader.read_row(std::span<float>(all.data() + static_cast<std::size_t>(y) * row_floats, row_floats));
  return all;
}

std::optional<fs::path> logluv_file(const std::string& name) {
  auto folder = wardtone::testing::shared_data_dir();
  if (!folder) return std::nullopt;
  fs::path path = *folder / "logluv_tiff" / name;
  if (!fs::exists(path)) return std::nullopt;
  return path;
}

#define REQUIRE_SHARED(variable, name) \
  auto variable = logluv_file(name);   \
  if (!variable) GTEST_SKIP() << "shared data missing: logluv_tiff/" << name;

// Display-coordinate code of pixel (x, y): exact in half for x < 64, y < 32.
float code_of(std::int64_t x, std::int64_t y) { return static_cast<float>(x + 64 * y); }

// TIFF 6.0's Orientation, word for word: which visual side the stored row 0
// and column 0 lie on. Deliberately a different formulation from the
// reader's, which works with per-orientation formulas.
struct Sides {
  const char* row0;
  const char* column0;
};
Sides orientation_sides(int orientation) {
  switch (orientation) {
    case 1:
      return {"top", "left"};
    case 2:
      return {"top", "right"};
    case 3:
      return {"bottom", "right"};
    case 4:
      return {"bottom", "left"};
    case 5:
      return {"left", "top"};
    case 6:
      return {"right", "top"};
    case 7:
      return {"right", "bottom"};
    default:
      return {"left", "bottom"};
  }
}

// Display position of stored pixel (column, row) in a display picture of
// display_width x display_height.
std::pair<std::int64_t, std::int64_t> display_of(int orientation, std::int64_t column, std::int64_t row,
                                                 std::int64_t display_width, std::int64_t display_height) {
  const Sides sides = orientation_sides(orientation);
  const std::string row0 = sides.row0, column0 = sides.column0;
  if (row0 == "top" || row0 == "bottom") {
    // Stored rows are display rows.
    const std::int64_t y = row0 == "top" ? row : display_height - 1 - row;
    const std::int64_t x = column0 == "left" ? column : display_width - 1 - column;
    return {x, y};
  }
  // Stored rows are display columns.
  const std::int64_t x = row0 == "left" ? row : display_width - 1 - row;
  const std::int64_t y = column0 == "top" ? column : display_height - 1 - column;
  return {x, y};
}

struct Case {
  int bits;
  int samples;  // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  bool separate;
  bool tiled;
  int orientation;
  std::size_t band_bytes;
};

std::string describe(const Case& c) {
  return std::to_string(c.bits) + "-bit, " + std::to_string(c.samples) + " samples, " +
         (c.separate ? "separate" : "contiguous") + ", " + (c.tiled ? "tiles" : "strips") + ", orientation " +
         std::to_string(c.orientation) + ", band " + std::to_string(c.band_bytes);
}

// Builds the file with libtiff, reads it with the reader, and checks every
// pixel against the display coordinates its stored value encodes.
void check_case(const Case& c, int index) {
  SCOPED_TRACE(describe(c) + ", file " + std::to_string(index));
  constexpr std::int64_t display_width = 37, display_height = 21;
  const bool transposed = c.orientation >= 5;
  StoredTiff spec;
  spec.width = static_cast<std::uint32_t>(transposed ? display_height : display_width);
  spec.height = static_cast<std::uint32_t>(transposed ? display_width : display_height);
  spec.bits = c.bits;
  spec.samples = c.samples;
  spec.photometric = c.samples >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK;
  spec.separate = c.separate;
  spec.tiled = c.tiled;
  spec.orientation = static_cast<std::uint16_t>(c.orientation);
  spec.rows_per_strip = 1 + static_cast<std::uint32_t>(index % 5);
  // A codec and predictor per case, so that each runs under every layout.
  switch (index % 4) {
    case 0:
      break;
    case 1:
      spec.compression = COMPRESSION_ADOBE_DEFLATE;
      spec.predictor = PREDICTOR_FLOATINGPOINT;
      break;
    case 2:
      spec.compression = COMPRESSION_LZW;
      spec.predictor = PREDICTOR_HORIZONTAL;
      break;
    default:
      spec.compression = COMPRESSION_PACKBITS;
      break;
  }
  // Big-endian samples; not with the floating-point predictor, whose
  // big-endian files libtiff 4.5 does not read back as it wrote them (its
  // own TIFFReadScanline disagrees with its TIFFWriteEncodedStrip there).
  if (index % 7 == 3 && spec.predictor != PREDICTOR_FLOATINGPOINT) spec.mode = "wb";
  if (index % 11 == 5) spec.mode = "w8";  // BigTIFF
  const auto bytes = testing::make_tiff(spec, [&](std::uint32_t column, std::uint32_t row, int sample) {
    const auto [x, y] = display_of(c.orientation, column, row, display_width, display_height);
    switch (sample) {
      case 0:
        return c.samples >= 3 ? static_cast<float>(x) : code_of(x, y);
      case 1:
        return c.samples >= 3 ? static_cast<float>(y) : 1000.0f;  // grey's alpha
      case 2:
        return code_of(x, y);
      default:
        return 1000.0f;  // alpha, to be ignored
    }
  });

  auto reader = tiff::detail::open_reader(memory_input(bytes), c.band_bytes);
  const ImageInfo& info = reader->info();
  ASSERT_EQ(info.width, display_width);
  ASSERT_EQ(info.height, display_height);
  EXPECT_EQ(info.format, c.bits == 32 ? "tiff-float" : "tiff-half");
  EXPECT_FALSE(info.absolute);
  const std::vector<float> pixels = read_all(*reader);
  int wrong = 0;
  for (std::int64_t y = 0; y < display_height; ++y) {
    for (std::int64_t x = 0; x < display_width; ++x) {
      const float* p = &pixels[static_cast<std::size_t>((y * display_width + x) * 3)];
      const float expected[3] = {c.samples >= 3 ? static_cast<float>(x) : code_of(x, y),
                                 c.samples >= 3 ? static_cast<float>(y) : code_of(x, y), code_of(x, y)};
      if (p[0] != expected[0] || p[1] != expected[1] || p[2] != expected[2]) {
        if (++wrong <= 3)
          ADD_FAILURE() << "pixel (" << x << ", " << y << ") is (" << p[0] << ", " << p[1] << ", " << p[2]
                        << "), expected (" << expected[0] << ", " << expected[1] << ", " << expected[2] << ")";
      }
    }
  }
  EXPECT_EQ(wrong, 0);

  // A second pass delivers the same rows.
  reader->restart();
  EXPECT_EQ(read_all(*reader), pixels);
}

TEST(TiffReader, LooksLikeKnowsTheFourSignatures) {
  const std::vector<std::vector<std::uint8_t>> yes = {
      {'I', 'I', 42, 0}, {'M', 'M', 0, 42}, {'I', 'I', 43, 0, 8, 0}, {'M', 'M', 0, 43}};
  for (const auto& bytes : yes) EXPECT_TRUE(tiff::looks_like(bytes));
  const std::vector<std::vector<std::uint8_t>> no = {{'I', 'I', 42},    {'I', 'I', 0, 42},    {'M', 'M', 42, 0},
                                                     {'I', 'M', 42, 0}, {'#', '?', 'R', 'A'}, {}};
  for (const auto& bytes : no) EXPECT_FALSE(tiff::looks_like(bytes));
}

// Every layout, orientation and sample type, with the default band and with
// bands of one and of a few rows (several bands, and bands that split strips
// and tiles).
TEST(TiffReader, EveryOrientationLayoutAndSampleTypeLandsEachPixelRight) {
  int index = 0;
  for (int bits : {32, 16})
    for (int samples : {1, 2, 3, 4})
      for (bool separate : {false, true})
        for (bool tiled : {false, true})
          for (int orientation = 1; orientation <= 8; ++orientation)
            for (std::size_t band : {tiff::detail::default_band_bytes, std::size_t{1}, std::size_t{5 * 37 * 12}}) {
              check_case({bits, samples, separate, tiled, orientation, band}, index++);
              if (::testing::Test::HasFailure()) return;
            }
}

// A float picture stored in one Deflate strip (one a plane when separate),
// each sample telling its file column, row and channel.
std::vector<std::uint8_t> one_strip_tiff(std::uint32_t width, std::uint32_t height, bool separate, int orientation) {
  StoredTiff spec;
  spec.width = width;
  spec.height = height;
  spec.separate = separate;
  spec.rows_per_strip = height;
  spec.orientation = static_cast<std::uint16_t>(orientation);
  spec.compression = COMPRESSION_ADOBE_DEFLATE;
  return testing::make_tiff(spec, [](std::uint32_t column, std::uint32_t row, int sample) {
    return static_cast<float>(column * 1000 + row * 10 + static_cast<std::uint32_t>(sample));
  });
}

// A transposed picture whose planes are one strip each, read a column of
// display pixels at a time (band of 1 byte): every file row of every plane
// is decoded once, in two passes over the picture as in one, and the pixels
// are those of the same picture with contiguous planes.
TEST(TiffReader, TransposedSeparatePlanesInOneStripDecodeEachRowOnce) {
  constexpr std::uint32_t display_width = 45, display_height = 19;
  for (int orientation = 5; orientation <= 8; ++orientation) {
    SCOPED_TRACE("orientation " + std::to_string(orientation));
    std::vector<float> pixels[2];
    for (bool separate : {false, true}) {
      const auto bytes = one_strip_tiff(display_height, display_width, separate, orientation);
      auto reader = tiff::detail::open_reader(memory_input(bytes), 1);
      ASSERT_EQ(reader->info().width, display_width);
      pixels[separate ? 1 : 0] = read_all(*reader);
      reader->restart();
      EXPECT_EQ(read_all(*reader), pixels[separate ? 1 : 0]);
      const std::int64_t planes = separate ? 3 : 1;
      EXPECT_EQ(tiff::detail::decoded_scanlines(*reader), planes * display_width)
          << (separate ? "separate" : "contiguous") << " planes";
    }
    EXPECT_EQ(pixels[1], pixels[0]);
  }
}

TEST(TiffReader, BottomUpOrSeparateStripsLongerThanABandDecodeEachRowOnce) {
  // One strip of 37 rows, bands of one row: read band by band, every band
  // would decode the strip again from its start.
  for (int orientation : {1, 2, 3, 4}) {
    for (bool separate : {false, true}) {
      SCOPED_TRACE("orientation " + std::to_string(orientation) + (separate ? ", separate planes" : ""));
      constexpr std::uint32_t height = 37;
      const auto bytes = one_strip_tiff(23, height, separate, orientation);
      // Within one band the file is read as it always was: the reference.
      auto whole = tiff::detail::open_reader(memory_input(bytes), std::size_t{1} << 30);
      const std::vector<float> expected = read_all(*whole);
      // Without a budget to keep the rows in: top-down contiguous strips
      // are read row by row, once a pass; the others once.
      auto banded = tiff::detail::open_reader(memory_input(bytes), 1, 0);
      EXPECT_EQ(read_all(*banded), expected);
      banded->restart();
      EXPECT_EQ(read_all(*banded), expected);
      const std::int64_t planes = separate ? 3 : 1;
      const std::int64_t passes = !separate && orientation <= 2 ? 2 : 1;
      EXPECT_EQ(tiff::detail::decoded_scanlines(*banded), passes * planes * height);
    }
  }
}

// 1024 x 300 in strips of 7 rows, each sample telling its file column, row
// and channel (LogLuv: a luminance that changes with both).
std::vector<std::uint8_t> striped_tiff(std::uint16_t photometric, std::uint16_t compression, int orientation) {
  StoredTiff spec;
  spec.width = 1024;
  spec.height = 300;
  spec.rows_per_strip = 7;
  spec.photometric = photometric;
  spec.samples = photometric == PHOTOMETRIC_LOGL ? 1 : 3;
  spec.compression = compression;
  if (compression == COMPRESSION_ADOBE_DEFLATE) spec.predictor = PREDICTOR_FLOATINGPOINT;
  spec.orientation = static_cast<std::uint16_t>(orientation);
  return testing::make_tiff(spec, [photometric](std::uint32_t column, std::uint32_t row, int sample) {
    if (photometric == PHOTOMETRIC_RGB)
      return static_cast<float>(column * 1000 + row * 10 + static_cast<std::uint32_t>(sample));
    return static_cast<float>(std::exp2(0.01 * column - 0.02 * row + 0.3 * sample));
  });
}

// Bands of 150 rows through read_rows, as the pipeline reads.
std::vector<float> read_in_bands(ImageReader& reader) {
  const auto row_floats = static_cast<std::size_t>(reader.info().width) * 3;
  std::vector<float> all(row_floats * static_cast<std::size_t>(reader.info().height));
  for (std::size_t first = 0; first < all.size(); first += 150 * row_floats)
    reader.read_rows(std::span(all).subspan(first, std::min(150 * row_floats, all.size() - first)));
  return all;
}

// Orientations 1 and 2 in strips: with several threads a band's strips are
// decoded on every thread, each through a handle of its own, and give the
// pixels of one thread row by row. The strip across the bands' boundary
// (rows 147 to 153) is decoded once: each pass decodes the picture's 300 rows.
TEST(TiffReader, StripsOfABandDecodeOnEveryThreadAsRowByRow) {
  struct StripedCase {
    const char* name;
    std::uint16_t photometric, compression;
    int orientation;
  };
  const StripedCase cases[] = {{"float, deflate with the float predictor", PHOTOMETRIC_RGB, COMPRESSION_ADOBE_DEFLATE, 1},
                               {"float, mirrored", PHOTOMETRIC_RGB, COMPRESSION_NONE, 2},
                               {"float, LZW", PHOTOMETRIC_RGB, COMPRESSION_LZW, 1},
                               {"LogLuv", PHOTOMETRIC_LOGLUV, COMPRESSION_SGILOG, 1},
                               {"LogL", PHOTOMETRIC_LOGL, COMPRESSION_SGILOG, 2}};
  testing::TemporaryDirectory directory;
  for (const StripedCase& c : cases) {
    SCOPED_TRACE(c.name);
    const auto bytes = striped_tiff(c.photometric, c.compression, c.orientation);
    auto row_by_row = tiff::open_reader(memory_input(bytes));
    const std::vector<float> expected = read_all(*row_by_row);
    EXPECT_EQ(tiff::detail::scanlines_decoded_in_parallel(*row_by_row), 0);
    const auto path = directory / "striped.tif";
    testing::write_file(path, std::string(bytes.begin(), bytes.end()));
    const tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);  // on one core too
    for (const bool on_disk : {false, true}) {
      SCOPED_TRACE(on_disk ? "a file" : "memory");
      tbb::task_arena(2).execute([&] {
        // No budget: every pass decodes.
        auto reader = tiff::detail::open_reader(on_disk ? InputFile::open(path.string()) : memory_input(bytes),
                                                tiff::detail::default_band_bytes, 0);
        EXPECT_EQ(read_in_bands(*reader), expected);
        reader->restart();
        EXPECT_EQ(read_in_bands(*reader), expected);
        EXPECT_EQ(tiff::detail::decoded_scanlines(*reader), 600);
        EXPECT_EQ(tiff::detail::scanlines_decoded_in_parallel(*reader), 600);
      });
    }
  }
}

// Reads `bytes` in bands on two threads, expecting the pixels of a row-by-row
// read; returns the reader, for its counts.
std::unique_ptr<ImageReader> read_in_bands_on_two_threads(const std::vector<std::uint8_t>& bytes) {
  auto row_by_row = tiff::open_reader(memory_input(bytes));
  const std::vector<float> expected = read_all(*row_by_row);
  const tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
  std::unique_ptr<ImageReader> reader = tiff::open_reader(memory_input(bytes));
  tbb::task_arena(2).execute([&] { EXPECT_EQ(read_in_bands(*reader), expected); });
  return reader;
}

// A compressed picture whose rows fit the memory budget is decoded once:
// later passes, and a pass restarted part way, read the rows the first kept,
// the same values on one thread or two. One byte short of the budget, or
// stored strips, it is decoded in every pass.
TEST(TiffReader, ACompressedPictureWithinTheBudgetIsDecodedOnce) {
  const auto deflated = striped_tiff(PHOTOMETRIC_RGB, COMPRESSION_ADOBE_DEFLATE, 1);
  const auto logluv = striped_tiff(PHOTOMETRIC_LOGLUV, COMPRESSION_SGILOG, 2);
  const auto stored = striped_tiff(PHOTOMETRIC_RGB, COMPRESSION_NONE, 1);
  constexpr std::size_t picture_bytes = 1024 * 300 * 12;
  struct BudgetCase {
    const char* name;
    const std::vector<std::uint8_t>* bytes;
    std::size_t budget;
    bool kept;
  };
  const BudgetCase cases[] = {{"deflate", &deflated, picture_bytes, true},
                              {"LogLuv", &logluv, default_memory_budget, true},
                              {"deflate, a byte short", &deflated, picture_bytes - 1, false},
                              {"stored", &stored, default_memory_budget, false}};
  for (const BudgetCase& c : cases) {
    SCOPED_TRACE(c.name);
    auto row_by_row = tiff::detail::open_reader(memory_input(*c.bytes), tiff::detail::default_band_bytes, 0);
    const std::vector<float> expected = read_all(*row_by_row);
    for (const int threads : {1, 2}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      tbb::task_arena(threads).execute([&] {
        auto reader = tiff::detail::open_reader(memory_input(*c.bytes), tiff::detail::default_band_bytes, c.budget);
        EXPECT_EQ(tiff::detail::keeps_decoded_rows(*reader), c.kept);
        std::vector<float> first_band(1024 * 3 * 150);
        reader->read_rows(first_band);  // a pass restarted part way
        reader->restart();
        EXPECT_EQ(read_in_bands(*reader), expected);
        reader->restart();
        EXPECT_EQ(read_all(*reader), expected);
        EXPECT_EQ(std::vector<float>(expected.begin(), expected.begin() + first_band.size()), first_band);
        // Kept: each row once (the strip across the first band's end kept
        // for the second). Else the 150 rows of the first band (154 in the
        // strips of two threads) and two passes of 300.
        EXPECT_EQ(tiff::detail::decoded_scanlines(*reader), c.kept ? 300 : threads == 1 ? 750 : 754);
      });
    }
  }
}

// Every row a reader gives, or the error it stops with, over `passes`
// passes in bands of 150 rows (a restart between passes).
std::vector<std::string> outcome(const std::vector<std::uint8_t>& bytes, std::size_t memory_budget, int threads,
                                 int passes) {
  std::vector<std::string> results;
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena(threads).execute([&] {
    auto reader = tiff::detail::open_reader(memory_input(bytes), tiff::detail::default_band_bytes, memory_budget);
    for (int pass = 0; pass < passes; ++pass) {
      if (pass > 0) reader->restart();
      try {
        const std::vector<float> rows = read_in_bands(*reader);
        results.emplace_back(reinterpret_cast<const char*>(rows.data()), rows.size() * sizeof(float));
      } catch (const CorruptInput& error) {
        results.emplace_back(error.what());
      }
    }
  });
  return results;
}

// A damaged Deflate strip that zlib decodes row by row without complaint
// (the damage makes other valid codes) reads the same on one thread and on
// two, in every pass, with the rows kept or decoded again: the threads'
// handles decode row by row too, never through libtiff's whole-strip read.
TEST(TiffReader, ADamagedStripReadsTheSameOnAnyThreadsAndBudget) {
  for (const std::uint32_t strip : {5u, 30u}) {
    SCOPED_TRACE("strip " + std::to_string(strip));
    auto bytes = striped_tiff(PHOTOMETRIC_RGB, COMPRESSION_ADOBE_DEFLATE, 1);
    {
      MemoryTiff file = MemoryTiff::open(bytes);
      const std::uint64_t offset = TIFFGetStrileOffset(file.get(), strip);
      const std::uint64_t length = TIFFGetStrileByteCount(file.get(), strip);
      for (std::uint64_t i = offset + length / 4; i < offset + 3 * length / 4; ++i)
        bytes[static_cast<std::size_t>(i)] ^= 0x5a;
    }
    const std::vector<std::string> reference = outcome(bytes, 0, 1, 2);
    EXPECT_EQ(reference[1], reference[0]);
    EXPECT_EQ(outcome(bytes, 0, 2, 2), reference);
    EXPECT_EQ(outcome(bytes, default_memory_budget, 2, 2), reference);
    EXPECT_EQ(outcome(bytes, default_memory_budget, 1, 2), reference);
  }
}

// Only the strips layout keeps rows: the spooled ones are decoded once
// anyway, and a banded one within the budget fits its band.
TEST(TiffReader, OnlyTheStripsLayoutKeepsRows) {
  for (int orientation : {1, 3, 6}) {
    for (bool separate : {false, true}) {
      SCOPED_TRACE("orientation " + std::to_string(orientation) + (separate ? ", separate planes" : ""));
      auto reader = tiff::open_reader(memory_input(one_strip_tiff(23, 37, separate, orientation)));
      EXPECT_EQ(tiff::detail::keeps_decoded_rows(*reader), orientation == 1 && !separate);
    }
  }
}

// Bands that do not meet the kept rows' end take the kept rows and decode
// the rest: 150 rows, a restart, then bands of 200 decode each row once.
TEST(TiffReader, ABandAcrossTheKeptRowsEndDecodesOnlyTheRest) {
  const auto bytes = striped_tiff(PHOTOMETRIC_RGB, COMPRESSION_ADOBE_DEFLATE, 1);
  auto row_by_row = tiff::open_reader(memory_input(bytes));
  const std::vector<float> expected = read_all(*row_by_row);
  const std::size_t row_floats = 1024 * 3;
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    tbb::task_arena(threads).execute([&] {
      auto reader = tiff::open_reader(memory_input(bytes));
      std::vector<float> rows(150 * row_floats);
      reader->read_rows(rows);
      reader->restart();
      std::vector<float> all(300 * row_floats);
      reader->read_rows(std::span(all).first(200 * row_floats));
      reader->read_rows(std::span(all).subspan(200 * row_floats));
      EXPECT_EQ(all, expected);
      EXPECT_EQ(tiff::detail::decoded_scanlines(*reader), 300);
    });
  }
}

// PackBits (whose runs libtiff cuts at a row's end only row by row) and
// half samples go through the threads as the other strips do.
TEST(TiffReader, PackBitsAndHalfStripsDecodeOnEveryThreadAsRowByRow) {
  for (const bool packbits : {true, false}) {
    SCOPED_TRACE(packbits ? "PackBits" : "half, deflate");
    StoredTiff spec;
    spec.width = 1024;
    spec.height = 300;
    spec.rows_per_strip = 7;
    spec.bits = packbits ? 32 : 16;
    spec.compression = packbits ? COMPRESSION_PACKBITS : COMPRESSION_ADOBE_DEFLATE;
    const auto bytes = testing::make_tiff(spec, [](std::uint32_t column, std::uint32_t row, int sample) {
      return static_cast<float>((column + row + static_cast<std::uint32_t>(sample)) % 1024);
    });
    const auto reader = read_in_bands_on_two_threads(bytes);
    EXPECT_EQ(tiff::detail::scanlines_decoded_in_parallel(*reader), 300);
  }
}

// A last band too small to spread (1000 x 333: bands of 150, 150 and 33
// rows) still takes the strip kept for it: every row is decoded once.
TEST(TiffReader, AShortLastBandTakesTheStripKeptForIt) {
  StoredTiff spec;
  spec.width = 1000;
  spec.height = 333;
  spec.rows_per_strip = 7;  // strip 42 holds rows 294 to 300
  spec.compression = COMPRESSION_ADOBE_DEFLATE;
  const auto bytes = testing::make_tiff(spec, [](std::uint32_t column, std::uint32_t row, int sample) {
    return static_cast<float>(column * 1000 + row * 10 + static_cast<std::uint32_t>(sample));
  });
  EXPECT_EQ(tiff::detail::decoded_scanlines(*read_in_bands_on_two_threads(bytes)), 333);
}

// What reading `bytes` in bands on `threads` threads fails with, and the
// rows it had decoded on the threads' handles by then.
struct BandError {
  std::string message;
  std::int64_t parallel_rows = 0;
};
BandError band_error(const std::vector<std::uint8_t>& bytes, const std::string& name, int threads) {
  BandError result;
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena(threads).execute([&] {
    auto reader = tiff::open_reader(memory_input(bytes, name));
    try {
      read_in_bands(*reader);
      ADD_FAILURE() << "the damaged file was read";
    } catch (const CorruptInput& error) {
      result.message = error.what();
    }
    result.parallel_rows = tiff::detail::scanlines_decoded_in_parallel(*reader);
  });
  return result;
}

// A stored strip whose byte count is short of its rows (the next strip's
// longer, so the total is right) fails on the row it cannot fill, on every
// thread count: libtiff's whole-strip read of stored data would read on.
TEST(TiffReader, AStoredStripShortOfItsRowsFailsOnThatRow) {
  constexpr std::uint32_t width = 1024, height = 300, rows_per_strip = 7;
  constexpr std::uint32_t strip_bytes = width * 3 * 4 * rows_per_strip, strips = (height + 6) / rows_per_strip;
  std::vector<std::uint32_t> offsets, counts;
  for (std::uint32_t strip = 0; strip < strips; ++strip) {
    offsets.push_back(strip * strip_bytes);
    counts.push_back(std::min(strip_bytes, (height - strip * rows_per_strip) * width * 12));
  }
  counts[5] -= 100;
  counts[6] += 100;
  std::vector<std::uint8_t> data(static_cast<std::size_t>(width) * height * 12, 0x3f);
  const auto bytes = testing::raw_tiff({{256, 4, {width}},
                                        {257, 4, {height}},
                                        {258, 3, {32, 32, 32}},
                                        {259, 3, {1}},
                                        {262, 3, {PHOTOMETRIC_RGB}},
                                        {273, 4, offsets, true},
                                        {277, 3, {3}},
                                        {278, 4, {rows_per_strip}},
                                        {279, 4, counts},
                                        {339, 3, {3, 3, 3}}},
                                       data);
  const BandError one = band_error(bytes, "short.tif", 1), two = band_error(bytes, "short.tif", 2);
  EXPECT_NE(one.message.find("short.tif: cannot decode file row 42 of 300"), std::string::npos) << one.message;
  EXPECT_EQ(two.message, one.message);
}

// A damaged strip among those decoded on every thread fails as it does
// row by row: on its first row, with libtiff's message.
TEST(TiffReader, ADamagedStripAmongParallelOnesFailsOnItsRow) {
  auto bytes = striped_tiff(PHOTOMETRIC_RGB, COMPRESSION_ADOBE_DEFLATE, 1);
  std::uint64_t offset = 0, length = 0;
  {
    MemoryTiff file = MemoryTiff::open(bytes);
    offset = TIFFGetStrileOffset(file.get(), 30);  // rows 211 to 217, in the second band
    length = TIFFGetStrileByteCount(file.get(), 30);
  }
  for (std::uint64_t i = offset + 2; i < offset + length; ++i) bytes[static_cast<std::size_t>(i)] ^= 0x5a;
  const BandError one = band_error(bytes, "bad.tif", 1), two = band_error(bytes, "bad.tif", 2);
  EXPECT_NE(one.message.find("bad.tif: cannot decode file row 211 of 300"), std::string::npos) << one.message;
  EXPECT_EQ(two.message, one.message);
  EXPECT_EQ(one.parallel_rows, 0);
  EXPECT_GT(two.parallel_rows, 0);
}

TEST(TiffReader, HalfSamplesDecodeExactlyIncludingSpecialValues) {
  const std::vector<std::uint16_t> halves = {0x0000, 0x8000, 0x3c00, 0xc000, 0x0001, 0x03ff,
                                             0x0400, 0x7bff, 0x7c00, 0xfc00, 0x7e00, 0x3555};
  const std::vector<float> expected = {0.0f,
                                       -0.0f,
                                       1.0f,
                                       -2.0f,
                                       0x1p-24f,
                                       1023 * 0x1p-24f,
                                       0x1p-14f,
                                       65504.0f,
                                       std::numeric_limits<float>::infinity(),
                                       -std::numeric_limits<float>::infinity(),
                                       std::nanf(""),
                                       0.333251953125f};
  MemoryTiff file = MemoryTiff::create("w");
  TIFF* t = file.get();
  const auto width = static_cast<std::uint32_t>(halves.size());
  testing::check_tiff(TIFFSetField(t, TIFFTAG_IMAGEWIDTH, width), "width");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_IMAGELENGTH, 1u), "height");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16), "bits");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP), "format");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1), "samples");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK), "photometric");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 1u), "rows");
  std::vector<std::uint16_t> row = halves;
  testing::check_tiff(TIFFWriteScanline(t, row.data(), 0, 0) + 1, "row");
  const auto bytes = file.finish();

  auto reader = tiff::open_reader(memory_input(bytes));
  EXPECT_EQ(reader->info().format, "tiff-half");
  const auto pixels = read_all(*reader);
  for (std::size_t i = 0; i < halves.size(); ++i) {
    SCOPED_TRACE("half 0x" + std::to_string(halves[i]));
    for (int channel = 0; channel < 3; ++channel) {
      const float got = pixels[3 * i + static_cast<std::size_t>(channel)];
      if (std::isnan(expected[i])) {
        EXPECT_TRUE(std::isnan(got));
      } else {
        EXPECT_EQ(got, expected[i]);
        EXPECT_EQ(std::signbit(got), std::signbit(expected[i]));
      }
    }
  }
}

TEST(TiffReader, FloatInfoIsRelativeSrgbWithTheSoftwareTag) {
  StoredTiff spec;
  spec.width = 4;
  spec.height = 2;
  spec.software = "unit test 1.0";
  const auto bytes = testing::make_tiff(spec, [](std::uint32_t c, std::uint32_t r, int s) {
    return 0.5f * static_cast<float>(c + 10 * r) + 0.25f * static_cast<float>(s);
  });
  auto reader = tiff::open_reader(memory_input(bytes));
  const ImageInfo& info = reader->info();
  EXPECT_EQ(info.format, "tiff-float");
  EXPECT_FALSE(info.absolute);
  EXPECT_EQ(info.to_absolute, (Vec3{1.0, 1.0, 1.0}));
  EXPECT_EQ(info.primaries.green.x, srgb_primaries.green.x);
  EXPECT_EQ(info.primaries.white.y, srgb_primaries.white.y);
  EXPECT_EQ(info.software, "unit test 1.0");
  const auto pixels = read_all(*reader);
  EXPECT_EQ(pixels[0], 0.0f);
  EXPECT_EQ(pixels[2], 0.5f);
  EXPECT_EQ(pixels[(4 + 3) * 3 + 1], 0.5f * 13 + 0.25f);
}

// LogLuv written by libtiff's encoder from known XYZ values; the reader must
// give them back within LogLuv's quantisation and in display order.
TEST(TiffReader, LogLuvAndLogLFromLibtiffsEncoderInEveryOrientation) {
  constexpr std::int64_t display_width = 13, display_height = 7;
  // Neighbours differ by 7 % in Y, far more than LogLuv's steps, and all of
  // it lies within LogLuv24's range of 2^-12 to 2^4.
  auto luminance = [](std::int64_t x, std::int64_t y) {
    return std::exp2(0.1 * static_cast<double>(x) + static_cast<double>(y) - 8.0);
  };
  int index = 0;
  for (std::uint16_t photometric : {PHOTOMETRIC_LOGLUV, PHOTOMETRIC_LOGL})
    for (std::uint16_t compression : {COMPRESSION_SGILOG, COMPRESSION_SGILOG24})
      for (bool tiled : {false, true})
        for (int orientation = 1; orientation <= 8; ++orientation) {
          if (photometric == PHOTOMETRIC_LOGL && compression == COMPRESSION_SGILOG24) continue;
          ++index;
          const bool luv = photometric == PHOTOMETRIC_LOGLUV;
          SCOPED_TRACE(std::string(luv ? "LogLuv" : "LogL") + (compression == COMPRESSION_SGILOG24 ? "24" : "") +
                       (tiled ? " tiles" : " strips") + " orientation " + std::to_string(orientation));
          const bool transposed = orientation >= 5;
          StoredTiff spec;
          spec.width = static_cast<std::uint32_t>(transposed ? display_height : display_width);
          spec.height = static_cast<std::uint32_t>(transposed ? display_width : display_height);
          spec.photometric = photometric;
          spec.samples = luv ? 3 : 1;
          spec.compression = compression;
          spec.tiled = tiled;
          spec.rows_per_strip = 2;
          spec.orientation = static_cast<std::uint16_t>(orientation);
          if (index % 2 == 0) spec.stonits = 42.5;
          const auto bytes = testing::make_tiff(spec, [&](std::uint32_t column, std::uint32_t row, int sample) {
            const auto [x, y] = display_of(orientation, column, row, display_width, display_height);
            const double l = luminance(x, y);
            // A warm colour: x = 0.40, y = 0.38.
            if (!luv || sample == 1) return static_cast<float>(l);
            return static_cast<float>(sample == 0 ? 0.40 / 0.38 * l : 0.22 / 0.38 * l);
          });
          auto reader = tiff::detail::open_reader(memory_input(bytes), index % 3 == 0 ? 1 : tiff::detail::default_band_bytes);
          const ImageInfo& info = reader->info();
          ASSERT_EQ(info.width, display_width);
          ASSERT_EQ(info.height, display_height);
          EXPECT_EQ(info.format, luv ? "tiff-logluv" : "tiff-logl");
          EXPECT_EQ(info.primaries.red.x, luv ? 1.0 : srgb_primaries.red.x);
          EXPECT_EQ(info.absolute, spec.stonits.has_value());
          EXPECT_EQ(info.to_absolute[1], spec.stonits.value_or(1.0));
          const auto pixels = read_all(*reader);
          // LogLuv24 keeps 10 bits of log luminance (1.1 % steps) and u'v'
          // in squares of 0.0035; LogLuv32 16 bits (0.27 %) and u'v' in 1/410.
          const double tolerance = compression == COMPRESSION_SGILOG24 ? 0.012 : 0.003;
          const double chroma_tolerance = compression == COMPRESSION_SGILOG24 ? 0.06 : 0.012;
          for (std::int64_t y = 0; y < display_height; ++y)
            for (std::int64_t x = 0; x < display_width; ++x) {
              const float* p = &pixels[static_cast<std::size_t>((y * display_width + x) * 3)];
              const double l = luminance(x, y);
              ASSERT_NEAR(p[1], l, tolerance * l) << "at (" << x << ", " << y << ")";
              if (luv) {
                ASSERT_NEAR(p[0], 0.40 / 0.38 * l, chroma_tolerance * l) << "at (" << x << ", " << y << ")";
                ASSERT_NEAR(p[2], 0.22 / 0.38 * l, chroma_tolerance * l) << "at (" << x << ", " << y << ")";
              } else {
                ASSERT_EQ(p[0], p[1]);
                ASSERT_EQ(p[2], p[1]);
              }
            }
        }
}

TEST(TiffReader, UnusableStonitsLeavesTheUnitsUnknownWithAWarning) {
  StoredTiff spec;
  spec.width = 2;
  spec.height = 2;
  spec.photometric = PHOTOMETRIC_LOGL;
  spec.samples = 1;
  spec.compression = COMPRESSION_SGILOG;
  spec.stonits = -3.0;
  const auto bytes = testing::make_tiff(spec, [](std::uint32_t, std::uint32_t, int) { return 1.0f; });
  auto reader = tiff::open_reader(memory_input(bytes));
  EXPECT_FALSE(reader->info().absolute);
  EXPECT_EQ(reader->info().to_absolute, (Vec3{1.0, 1.0, 1.0}));
  ASSERT_FALSE(reader->info().warnings.empty());
  EXPECT_NE(reader->info().warnings[0].find("STONITS"), std::string::npos);
}

// libtiff's warnings go to ImageInfo::warnings, never to stderr; private
// tags are no oddity and give none.
TEST(TiffReader, LibtiffWarningsAreCapturedAndPrivateTagsIgnored) {
  std::vector<std::uint8_t> data(2 * 2 * 3 * 4, 0);
  const float one = 1.0f;
  std::memcpy(data.data() + 12, &one, 4);  // pixel (1, 0), red
  ::testing::internal::CaptureStderr();
  const auto private_tag = testing::raw_tiff({{256, 4, {2}},
                                              {257, 4, {2}},
                                              {258, 3, {32, 32, 32}},
                                              {262, 3, {PHOTOMETRIC_RGB}},
                                              {273, 4, {0}, true},
                                              {277, 3, {3}},
                                              {278, 4, {2}},
                                              {279, 4, {48}},
                                              {339, 3, {3, 3, 3}},
                                              {65000, 3, {7}}},
                                             data);
  auto plain = tiff::open_reader(memory_input(private_tag));
  EXPECT_TRUE(plain->info().warnings.empty());

  // No StripByteCounts (libtiff estimates them) and no photometric tag.
  const auto sloppy = testing::raw_tiff({{256, 4, {2}},
                                         {257, 4, {2}},
                                         {258, 3, {32, 32, 32}},
                                         {273, 4, {0}, true},
                                         {277, 3, {3}},
                                         {278, 4, {2}},
                                         {339, 3, {3, 3, 3}}},
                                        data);
  auto reader = tiff::open_reader(memory_input(sloppy));
  const auto& warnings = reader->info().warnings;
  ASSERT_GE(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], "no PhotometricInterpretation tag: taken as RGB");
  EXPECT_TRUE(std::any_of(warnings.begin(), warnings.end(), [](const std::string& warning) {
    return warning.starts_with("TIFF: ") && warning.find("missing required \"StripByteCounts\"") != std::string::npos;
  }));
  EXPECT_EQ(read_all(*reader)[3], 1.0f);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// --- the shared LogLuv files (SOURCES.md section 5) ---

struct Statistics {
  double min = 0, median = 0, max = 0;
  std::size_t nonzero = 0;
};

// Over the non-zero luminances, as SOURCES.md quotes them.
Statistics statistics(std::vector<double> values) {
  values.erase(std::remove(values.begin(), values.end(), 0.0), values.end());
  Statistics s;
  s.nonzero = values.size();
  if (values.empty()) return s;
  auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  s.median = *middle;
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

// cd/m² of every pixel the way the program will compute it: the primaries'
// luminance weights over the stored values times to_absolute.
std::vector<double> reader_luminances(ImageReader& reader) {
  const ImageInfo& info = reader.info();
  const Vec3 weights = luminance_weights(info.primaries).value();
  const auto pixels = read_all(reader);
  std::vector<double> out;
  out.reserve(pixels.size() / 3);
  for (std::size_t i = 0; i < pixels.size(); i += 3) {
    double l = 0.0;
    for (std::size_t c = 0; c < 3; ++c) l += weights[c] * info.to_absolute[c] * static_cast<double>(pixels[i + c]);
    out.push_back(l);
  }
  return out;
}

struct OfficeFile {
  const char* name;
  const char* format;
};
void PrintTo(const OfficeFile& file, std::ostream* out) { *out << file.name; }

class TiffOfficeFiles : public ::testing::TestWithParam<OfficeFile> {};

// The reader against a second, independent decode: the raw strips decoded
// by hand from the published LogLuv formulas (support/tiff_files.cpp).
TEST_P(TiffOfficeFiles, MatchesAHandDecodeOfTheRawStripsPixelForPixel) {
  REQUIRE_SHARED(path, GetParam().name);
  auto reader = tiff::open_reader(InputFile::open(path->string()));
  const ImageInfo& info = reader->info();
  EXPECT_EQ(info.width, 333);
  EXPECT_EQ(info.height, 225);
  EXPECT_EQ(info.format, GetParam().format);
  EXPECT_TRUE(info.absolute);
  EXPECT_EQ(info.to_absolute, (Vec3{179.0, 179.0, 179.0}));

  const HandDecodedLogLuv hand = testing::decode_logluv_by_hand(*path);
  ASSERT_EQ(hand.width, 333u);
  ASSERT_EQ(hand.height, 225u);
  ASSERT_TRUE(hand.stonits.has_value());
  EXPECT_EQ(*hand.stonits, 179.0);
  const auto pixels = read_all(*reader);
  ASSERT_EQ(pixels.size(), hand.xyz.size());
  int wrong = 0;
  std::size_t compared = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    // LogL arrives as (Y, Y, Y); the hand decode has (0, Y, 0).
    const double expected = hand.luv ? hand.xyz[i] : hand.xyz[i - i % 3 + 1];
    if (std::isnan(expected)) continue;  // LogLuv24's chroma: see below
    ++compared;
    if (std::abs(pixels[i] - expected) > 1e-5 * std::abs(expected) + 1e-30) {
      if (++wrong <= 3) ADD_FAILURE() << "sample " << i << ": " << pixels[i] << " against " << expected;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(compared, pixels.size() / 3);
}

// LogLuv24's chroma cannot be decoded by hand (its u'v' index table is
// libtiff's own), so it is compared with the same picture in LogLuv32,
// hand-decoded: the colour of each pixel within LogLuv24's coarser steps.
TEST(TiffReader, OfficeLogLuv24ChromaMatchesTheHandDecodedLogLuv32) {
  REQUIRE_SHARED(luv24, "off_luv24.tif");
  REQUIRE_SHARED(luv32, "off_luv32.tif");
  auto reader = tiff::open_reader(InputFile::open(luv24->string()));
  const auto pixels = read_all(*reader);
  const HandDecodedLogLuv hand = testing::decode_logluv_by_hand(*luv32);
  ASSERT_EQ(pixels.size(), hand.xyz.size());
  std::size_t off = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < pixels.size(); i += 3) {
    const double sum24 = double{pixels[i]} + pixels[i + 1] + pixels[i + 2];
    const double sum32 = hand.xyz[i] + hand.xyz[i + 1] + hand.xyz[i + 2];
    if (sum24 <= 0.0 || sum32 <= 0.0) continue;
    // Chromaticity x and y of both.
    const double dx = pixels[i] / sum24 - hand.xyz[i] / sum32;
    const double dy = pixels[i + 1] / sum24 - hand.xyz[i + 1] / sum32;
    const double distance = std::hypot(dx, dy);
    worst = std::max(worst, distance);
    if (distance > 0.01) ++off;
  }
  EXPECT_EQ(off, 0u) << "worst chromaticity difference " << worst;
}

INSTANTIATE_TEST_SUITE_P(Office, TiffOfficeFiles,
                         ::testing::Values(OfficeFile{"off_luv32.tif", "tiff-logluv"},
                                           OfficeFile{"off_luv24.tif", "tiff-logluv"},
                                           OfficeFile{"off_l16.tif", "tiff-logl"}),
                         [](const auto& parameter) {
                           std::string name = parameter.param.name;
                           return name.substr(0, name.find('.'));
                         });

// SOURCES.md: L = Y * STONITS, min 1.9, median 17.7, max 3,205 cd/m² (LogLuv32);
// LogLuv24's max is 2,849. Quoted to the shown digits.
TEST(TiffReader, OfficeLuminanceStatisticsMatchSources) {
  REQUIRE_SHARED(luv32, "off_luv32.tif");
  REQUIRE_SHARED(luv24, "off_luv24.tif");
  auto reader32 = tiff::open_reader(InputFile::open(luv32->string()));
  const Statistics s32 = statistics(reader_luminances(*reader32));
  EXPECT_NEAR(s32.min, 1.9, 0.05);
  EXPECT_NEAR(s32.median, 17.7, 0.05);
  EXPECT_NEAR(s32.max, 3205.0, 0.5);
  EXPECT_GT(s32.nonzero, 333u * 225u * 9 / 10);

  auto reader24 = tiff::open_reader(InputFile::open(luv24->string()));
  const Statistics s24 = statistics(reader_luminances(*reader24));
  EXPECT_NEAR(s24.max, 2849.0, 0.5);
  // Same picture, coarser luminance: the same statistics within LogLuv24's steps.
  EXPECT_NEAR(s24.median, s32.median, 0.02 * s32.median);
  EXPECT_NEAR(s24.min, s32.min, 0.02 * s32.min);
}

// LogL16 keeps the same 15-bit log luminance as LogLuv32: the same Y.
TEST(TiffReader, OfficeLogL16HasLogLuv32sLuminanceEverywhere) {
  REQUIRE_SHARED(luv32, "off_luv32.tif");
  REQUIRE_SHARED(l16, "off_l16.tif");
  auto a = tiff::open_reader(InputFile::open(luv32->string()));
  auto b = tiff::open_reader(InputFile::open(l16->string()));
  const auto la = reader_luminances(*a), lb = reader_luminances(*b);
  ASSERT_EQ(la.size(), lb.size());
  std::size_t different = 0;
  for (std::size_t i = 0; i < la.size(); ++i)
    if (std::abs(la[i] - lb[i]) > 1e-6 * la[i]) ++different;
  EXPECT_EQ(different, 0u);
  const Statistics s = statistics(lb);
  EXPECT_NEAR(s.median, 17.7, 0.05);
  EXPECT_NEAR(s.max, 3205.0, 0.5);
}

TEST(TiffReader, TinyLogLuvWithoutStonitsIsOneBlackPixelInUnknownUnits) {
  REQUIRE_SHARED(path, "logluv-3c-16b.tiff");
  auto reader = tiff::open_reader(InputFile::open(path->string()));
  const ImageInfo& info = reader->info();
  EXPECT_EQ(info.width, 1);
  EXPECT_EQ(info.height, 1);
  EXPECT_EQ(info.format, "tiff-logluv");
  EXPECT_FALSE(info.absolute);
  EXPECT_EQ(info.to_absolute, (Vec3{1.0, 1.0, 1.0}));
  std::vector<float> row(3, -1.0f);
  reader->read_row(row);
  EXPECT_EQ(row, (std::vector<float>{0.0f, 0.0f, 0.0f}));
  EXPECT_THROW(reader->read_row(row), std::logic_error);
}

// Standard input is spooled to a temporary file; libtiff seeks in it like
// in any other.
TEST(TiffReader, ReadsFromSpooledStandardInput) {
  REQUIRE_SHARED(path, "off_luv32.tif");
  const int saved = ::dup(STDIN_FILENO);
  ASSERT_GE(saved, 0);
  const int file = ::open(path->c_str(), O_RDONLY);
  ASSERT_GE(file, 0);
  ::dup2(file, STDIN_FILENO);
  ::close(file);
  std::optional<InputFile> input;
  try {
    input.emplace(InputFile::open("-"));
  } catch (...) {
  }
  ::dup2(saved, STDIN_FILENO);
  ::close(saved);
  ASSERT_TRUE(input.has_value());
  auto reader = tiff::open_reader(std::move(*input));
  EXPECT_EQ(reader->info().width, 333);
  const Statistics s = statistics(reader_luminances(*reader));
  EXPECT_NEAR(s.max, 3205.0, 0.5);
  // And a second pass, as the program makes.
  reader->restart();
  EXPECT_NEAR(statistics(reader_luminances(*reader)).median, 17.7, 0.05);
}

// --- broken and unsupported files: the right exception, one line, nothing on stderr ---

template <class Expected>
void expect_refusal(const std::vector<std::uint8_t>& bytes, const std::string& fragment, bool read_pixels = false) {
  ::testing::internal::CaptureStderr();
  try {
    auto reader = tiff::open_reader(memory_input(bytes, "bad.tif"));
    if (read_pixels) read_all(*reader);
    ADD_FAILURE() << "no exception; expected one saying \"" << fragment << "\"";
  } catch (const Expected& error) {
    EXPECT_EQ(error.subject(), "bad.tif");
    const std::string what = error.what();
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  } catch (const std::exception& error) {
    ADD_FAILURE() << "wrong exception: " << error.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

std::vector<std::uint8_t> plain_float_file(std::uint32_t width = 64, std::uint32_t height = 64) {
  StoredTiff spec;
  spec.width = width;
  spec.height = height;
  spec.rows_per_strip = 8;
  return testing::make_tiff(spec, [](std::uint32_t c, std::uint32_t r, int s) {
    return static_cast<float>(c + r + static_cast<std::uint32_t>(s));
  });
}

TEST(TiffReader, TruncatedFileIsCorrupt) {
  auto bytes = plain_float_file();
  // libtiff writes the directory last: cutting the file loses it.
  bytes.resize(bytes.size() / 2);
  expect_refusal<CorruptInput>(bytes, "not a readable TIFF file");

  // The directory first and the strips after it, cut short.
  const std::uint32_t width = 16, height = 16, strip = width * 3 * 4 * 4;
  std::vector<std::uint8_t> data(4 * strip, 0);
  auto header = testing::raw_tiff({{256, 4, {width}},
                                   {257, 4, {height}},
                                   {258, 3, {32, 32, 32}},
                                   {259, 3, {1}},
                                   {262, 3, {2}},
                                   {273, 4, {0, strip, 2 * strip, 3 * strip}, true},
                                   {277, 3, {3}},
                                   {278, 4, {4}},
                                   {279, 4, {strip, strip, strip, strip}},
                                   {339, 3, {3, 3, 3}}},
                                  data);
  header.resize(header.size() - strip - 10);
  expect_refusal<CorruptInput>(header, "truncated");
}

TEST(TiffReader, GarbageAfterTheMagicIsCorrupt) {
  std::vector<std::uint8_t> bytes = {'I', 'I', 42, 0};
  std::uint32_t state = 12345;
  for (int i = 0; i < 300; ++i) {
    state = state * 1664525u + 1013904223u;
    bytes.push_back(static_cast<std::uint8_t>(state >> 24));
  }
  expect_refusal<CorruptInput>(bytes, "not a readable TIFF file");
  expect_refusal<CorruptInput>({'M', 'M', 0, 42}, "not a readable TIFF file");
  expect_refusal<CorruptInput>({'J', 'U', 'N', 'K', 0, 0, 0, 0}, "not a readable TIFF file");
}

// A valid directory claiming 100000 x 100000 float RGB (120 GB) with 16
// bytes of Deflate data: refused from the header, before any allocation.
TEST(TiffReader, AHugeClaimInATinyFileIsRefusedBeforeDecoding) {
  const std::vector<std::uint8_t> data(16, 0x78);
  const auto bytes = testing::raw_tiff({{256, 4, {100000}},
                                        {257, 4, {100000}},
                                        {258, 3, {32, 32, 32}},
                                        {259, 3, {COMPRESSION_ADOBE_DEFLATE}},
                                        {262, 3, {PHOTOMETRIC_RGB}},
                                        {273, 4, {0}, true},
                                        {277, 3, {3}},
                                        {278, 4, {100000}},
                                        {279, 4, {16}},
                                        {339, 3, {3, 3, 3}}},
                                       data);
  expect_refusal<CorruptInput>(bytes, "claims a 100000 x 100000 picture");
  expect_refusal<CorruptInput>(bytes, "Deflate expands at most 1100 times");

  // LogLuv likewise, with its own run-length limit.
  const auto luv = testing::raw_tiff({{256, 4, {100000}},
                                      {257, 4, {100000}},
                                      {259, 3, {COMPRESSION_SGILOG}},
                                      {262, 3, {PHOTOMETRIC_LOGLUV}},
                                      {273, 4, {0}, true},
                                      {277, 3, {3}},
                                      {278, 4, {8}},
                                      {279, 4, {16}}},
                                     data);
  expect_refusal<CorruptInput>(luv, "claims a 100000 x 100000 picture (40000000000 bytes of samples)");
}

TEST(TiffReader, DimensionsBeyondTheLimitsAreRefused) {
  const std::vector<std::uint8_t> data(16, 0);
  const auto wide = testing::raw_tiff({{256, 4, {3000000000u}},
                                       {257, 4, {1}},
                                       {258, 3, {32}},
                                       {262, 3, {PHOTOMETRIC_MINISBLACK}},
                                       {273, 4, {0}, true},
                                       {278, 4, {1}},
                                       {279, 4, {16}},
                                       {339, 3, {3}}},
                                      data);
  expect_refusal<LimitExceeded>(wide, "more than 2^31 pixels per side");
  const auto many = testing::raw_tiff({{256, 4, {2000000000u}},
                                       {257, 4, {2000}},
                                       {258, 3, {32}},
                                       {262, 3, {PHOTOMETRIC_MINISBLACK}},
                                       {273, 4, {0}, true},
                                       {278, 4, {2000}},
                                       {279, 4, {16}},
                                       {339, 3, {3}}},
                                      data);
  expect_refusal<LimitExceeded>(many, "more than 2^40 pixels");
}

TEST(TiffReader, ABrokenDeflateStreamFailsOnItsRowAsCorrupt) {
  StoredTiff spec;
  spec.width = 32;
  spec.height = 32;
  spec.compression = COMPRESSION_ADOBE_DEFLATE;
  spec.rows_per_strip = 32;
  auto bytes =
      testing::make_tiff(spec, [](std::uint32_t c, std::uint32_t r, int) { return static_cast<float>(c * r); });
  // The single strip follows the 8-byte header; scramble its middle.
  for (std::size_t i = 40; i < 200 && i < bytes.size(); ++i) bytes[i] ^= 0x5a;
  expect_refusal<CorruptInput>(bytes, "cannot decode file row", true);
}

std::vector<std::uint8_t> integer_file(std::uint16_t bits, std::uint16_t photometric, std::uint16_t samples) {
  MemoryTiff file = MemoryTiff::create("w");
  TIFF* t = file.get();
  testing::check_tiff(TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 4u), "width");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_IMAGELENGTH, 2u), "height");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, bits), "bits");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, samples), "samples");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_PHOTOMETRIC, photometric), "photometric");
  if (photometric == PHOTOMETRIC_PALETTE) {
    std::vector<std::uint16_t> map(std::size_t{1} << bits, 0);
    testing::check_tiff(TIFFSetField(t, TIFFTAG_COLORMAP, map.data(), map.data(), map.data()), "map");
  }
  testing::check_tiff(TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 2u), "rows");
  std::vector<std::uint8_t> row(static_cast<std::size_t>(TIFFScanlineSize64(t)), 7);
  for (std::uint32_t r = 0; r < 2; ++r) testing::check_tiff(TIFFWriteScanline(t, row.data(), r, 0) + 1, "row");
  return file.finish();
}

TEST(TiffReader, DisplayImagesAndOtherKindsAreUnsupportedByName) {
  expect_refusal<Unsupported>(
      integer_file(8, PHOTOMETRIC_RGB, 3),
      "8-bit integer TIFF is a display image, not HDR; wardtone reads LogLuv, LogL and float/half TIFF");
  expect_refusal<Unsupported>(integer_file(16, PHOTOMETRIC_MINISBLACK, 1), "16-bit integer TIFF is a display image");
  expect_refusal<Unsupported>(integer_file(8, PHOTOMETRIC_PALETTE, 1), "8-bit integer palette-colour TIFF");
  expect_refusal<Unsupported>(integer_file(8, PHOTOMETRIC_SEPARATED, 4), "CMYK");

  MemoryTiff file = MemoryTiff::create("w");
  TIFF* t = file.get();
  testing::check_tiff(TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 1u), "width");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_IMAGELENGTH, 1u), "height");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 64), "bits");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP), "format");
  testing::check_tiff(TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK), "photometric");
  double sample = 1.0;
  testing::check_tiff(TIFFWriteScanline(t, &sample, 0, 0) + 1, "row");
  expect_refusal<Unsupported>(file.finish(), "64-bit float TIFF (double precision)");
}

}  // namespace
}  // namespace wardtone
