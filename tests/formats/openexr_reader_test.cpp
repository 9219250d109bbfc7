// SPDX-License-Identifier: MIT
#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfChromaticities.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMultiView.h>
#include <OpenEXR/ImfRgbaYca.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "../../src/formats/openexr/exr_detail.hpp"
#include "memory/page_buffer.hpp"
#include "support/exr_fixture.hpp"
#include "wardtone/core/color.hpp"
#include "wardtone/core/errors.hpp"
#include "wardtone/formats/openexr.hpp"
#include "wardtone/io/input_file.hpp"

namespace wardtone::openexr {
namespace {

namespace fs = std::filesystem;
using testing::exr_file;
using testing::exr_memory_input;
using testing::ExrPart;
using testing::read_picture;
using testing::RgbPicture;

#define EXR_FILE_OR_SKIP(variable, name)                             \
  const auto variable##_found = testing::exr_data(name);             \
  if (!variable##_found) GTEST_SKIP() << "shared/data is not there"; \
  const fs::path variable = *variable##_found;                       \
  ASSERT_TRUE(fs::exists(variable)) << variable

#define MALFORMED_OR_SKIP(variable, name)                            \
  const auto variable##_found = testing::malformed_data(name);       \
  if (!variable##_found) GTEST_SKIP() << "shared/data is not there"; \
  const fs::path variable = *variable##_found;                       \
  ASSERT_TRUE(fs::exists(variable)) << variable

std::unique_ptr<ImageReader> open_bytes(const std::vector<std::uint8_t>& bytes, const ReaderSettings& settings = {},
                                        std::size_t band_bytes = detail::default_band_bytes) {
  return detail::open_reader(exr_memory_input(bytes), settings, band_bytes);
}

RgbPicture decode(const std::vector<std::uint8_t>& bytes, const ReaderSettings& settings = {},
                  std::size_t band_bytes = detail::default_band_bytes) {
  auto reader = open_bytes(bytes, settings, band_bytes);
  return read_picture(*reader);
}

RgbPicture decode_file(const fs::path& path, const ReaderSettings& settings = {}) {
  auto reader = open_reader(InputFile::open(path.string()), settings);
  return read_picture(*reader);
}

float as_half(float v) { return static_cast<float>(Imath::half(v)); }

// Decoded band by band in every pass, as a picture above the memory budget is.
const ReaderSettings streamed{.memory_budget = 0};

bool same_sample(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

// Runs `action` expecting an error of type E naming `subject` with a
// one-line message; returns the message.
template <class E>
std::string error_of(const std::function<void()>& action, const std::string& subject = "memory.exr") {
  try {
    action();
  } catch (const E& error) {
    EXPECT_EQ(error.subject(), subject);
    const std::string message = error.what();
    EXPECT_FALSE(message.empty());
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  } catch (const std::exception& error) {
    ADD_FAILURE() << "expected " << typeid(E).name() << ", got " << typeid(error).name() << ": " << error.what();
    return {};
  }
  ADD_FAILURE() << "no error";
  return {};
}

// The value ExrPart writes by default, rounded as a HALF channel stores it.
float default_value(int x, int y, std::size_t c) {
  return as_half(static_cast<float>(x) + 16.0f * static_cast<float>(y) + 0.25f * static_cast<float>(c));
}

void expect_black(const RgbPicture& picture, std::int64_t x, std::int64_t y) {
  for (int c = 0; c < 3; ++c) EXPECT_EQ(picture.at(x, y)[c], 0.0f) << "at " << x << "," << y;
}

// ---------------------------------------------------------------- synthetic

TEST(OpenExrReader, LooksLikeChecksTheMagicNumber) {
  const std::vector<std::uint8_t> magic{0x76, 0x2f, 0x31, 0x01, 0x02};
  EXPECT_TRUE(looks_like(magic));
  EXPECT_TRUE(looks_like(std::span(magic).first(4)));
  EXPECT_FALSE(looks_like(std::span(magic).first(3)));
  EXPECT_FALSE(looks_like(std::vector<std::uint8_t>{0x76, 0x2f, 0x31, 0x02}));
  EXPECT_FALSE(looks_like(std::vector<std::uint8_t>{'#', '?', 'R', 'A'}));
  EXPECT_TRUE(looks_like(exr_file({ExrPart{}})));
}

TEST(OpenExrReader, ReadsHalfRgbScanlines) {
  const auto bytes = exr_file({ExrPart{}});
  auto reader = open_bytes(bytes);
  const ImageInfo& info = reader->info();
  EXPECT_EQ(info.width, 8);
  EXPECT_EQ(info.height, 6);
  EXPECT_EQ(info.format, "openexr");
  EXPECT_FALSE(info.absolute);
  EXPECT_EQ(info.to_absolute, (Vec3{1.0, 1.0, 1.0}));
  EXPECT_EQ(info.primaries.red.x, srgb_primaries.red.x);
  EXPECT_EQ(info.primaries.white.y, srgb_primaries.white.y);
  ASSERT_TRUE(info.data_window);
  EXPECT_EQ(info.data_window->x, 0);
  EXPECT_EQ(info.data_window->width, 8);
  EXPECT_EQ(info.data_window->height, 6);
  EXPECT_TRUE(info.warnings.empty());
  const RgbPicture picture = read_picture(*reader);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x)
      for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(picture.at(x, y)[c], default_value(x, y, c)) << x << "," << y;
}

class OpenExrCompression : public ::testing::TestWithParam<Imf::Compression> {};

TEST_P(OpenExrCompression, DecodesInAnyBandSize) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(40, 70));  // 41 x 71: partial chunks at the end
  part.compression = GetParam();
  part.value = [](int x, int y, std::size_t c, int) {
    return static_cast<float>(0.6 + 0.4 * std::sin(0.15 * x) * std::cos(0.1 * y) + 0.1 * static_cast<double>(c));
  };
  const auto bytes = exr_file({part});
  const RgbPicture whole = decode(bytes);
  const RgbPicture by_rows = decode(bytes, streamed, 1);
  const RgbPicture by_bands = decode(bytes, streamed, 41 * 12 * 5);  // 5 rows: bands cut across chunks
  const bool lossy = GetParam() == Imf::B44_COMPRESSION || GetParam() == Imf::B44A_COMPRESSION ||
                     GetParam() == Imf::DWAA_COMPRESSION || GetParam() == Imf::DWAB_COMPRESSION;
  for (int y = 0; y <= 70; ++y)
    for (int x = 0; x <= 40; ++x)
      for (std::size_t c = 0; c < 3; ++c) {
        const float expected = as_half(part.value(x, y, c, 0));
        const float got = whole.at(x, y)[c];
        if (lossy) {
          ASSERT_NEAR(got, expected, 0.03) << x << "," << y << "," << c;
        } else {
          ASSERT_EQ(got, expected) << x << "," << y << "," << c;
        }
        ASSERT_EQ(by_rows.at(x, y)[c], got);
        ASSERT_EQ(by_bands.at(x, y)[c], got);
      }
}

INSTANTIATE_TEST_SUITE_P(All, OpenExrCompression,
                         ::testing::Values(Imf::NO_COMPRESSION, Imf::RLE_COMPRESSION, Imf::ZIPS_COMPRESSION,
                                           Imf::ZIP_COMPRESSION, Imf::PIZ_COMPRESSION, Imf::PXR24_COMPRESSION,
                                           Imf::B44_COMPRESSION, Imf::B44A_COMPRESSION, Imf::DWAA_COMPRESSION,
                                           Imf::DWAB_COMPRESSION));

TEST(OpenExrReader, ReadsFloatAndUintChannelsUnrounded) {
  ExrPart part;
  part.channels = {{"R", Imf::FLOAT}, {"G", Imf::UINT}, {"B", Imf::FLOAT}};
  part.value = [](int x, int, std::size_t c, int) {
    if (c == 0) return 1.0e10f + static_cast<float>(x) * 1.0e9f;  // far beyond half
    if (c == 1) return 4.0e9f;                                    // a uint sample
    return -3.5f;
  };
  const RgbPicture picture = decode(exr_file({part}));
  EXPECT_EQ(picture.at(0, 0)[0], 1.0e10f);
  EXPECT_EQ(picture.at(3, 2)[0], 1.3e10f);
  EXPECT_EQ(picture.at(3, 2)[1], static_cast<float>(4000000000u));
  EXPECT_EQ(picture.at(3, 2)[2], -3.5f);
}

TEST(OpenExrReader, DeliversNanInfinityAndNegativesAsTheyAre) {
  ExrPart part;
  part.channels = {{"R", Imf::FLOAT}, {"G", Imf::HALF}, {"B", Imf::FLOAT}};
  part.value = [](int x, int, std::size_t c, int) {
    if (x == 0) return std::numeric_limits<float>::quiet_NaN();
    if (x == 1) return c == 1 ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
    return -2.0f;
  };
  const RgbPicture picture = decode(exr_file({part}));
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isnan(picture.at(0, 4)[c]));
  EXPECT_EQ(picture.at(1, 4)[0], std::numeric_limits<float>::infinity());
  EXPECT_EQ(picture.at(1, 4)[1], -std::numeric_limits<float>::infinity());
  EXPECT_EQ(picture.at(5, 4)[2], -2.0f);
}

TEST(OpenExrReader, RowsOutsideTheDataWindowAreBlack) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(9, 7));
  part.data = Imath::Box2i(Imath::V2i(2, 3), Imath::V2i(6, 5));
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  ASSERT_TRUE(reader->info().data_window);
  const Region window = *reader->info().data_window;
  EXPECT_EQ(window.x, 2);
  EXPECT_EQ(window.y, 3);
  EXPECT_EQ(window.width, 5);
  EXPECT_EQ(window.height, 3);
  const RgbPicture picture = read_picture(*reader);
  ASSERT_EQ(picture.width, 10);
  ASSERT_EQ(picture.height, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 10; ++x) {
      if (x >= 2 && x <= 6 && y >= 3 && y <= 5) {
        for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(picture.at(x, y)[c], default_value(x, y, c));
      } else {
        expect_black(picture, x, y);
      }
    }
}

// The reader writes every sample of a row, black outside the data window,
// whatever the caller's buffer held (the pipeline's bands are not cleared).
TEST(OpenExrReader, RowsAreBlackOutsideTheDataWindowInAReusedBuffer) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(9, 7));
  part.data = Imath::Box2i(Imath::V2i(2, 3), Imath::V2i(6, 5));
  const auto bytes = exr_file({part});
  for (const ReaderSettings& settings : {ReaderSettings{}, streamed}) {
    for (const bool whole : {false, true}) {
      auto reader = open_bytes(bytes, settings);
      std::vector<float> rows(8 * 10 * 3, 7.0f);
      if (whole) {
        reader->read_rows(rows);
      } else {
        for (std::size_t y = 0; y < 8; ++y) reader->read_row(std::span<float>(rows).subspan(y * 30, 30));
      }
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 10; ++x)
          for (std::size_t c = 0; c < 3; ++c) {
            const bool data = x >= 2 && x <= 6 && y >= 3 && y <= 5;
            EXPECT_EQ(rows[static_cast<std::size_t>(y * 10 + x) * 3 + c], data ? default_value(x, y, c) : 0.0f)
                << x << "," << y << " whole " << whole;
          }
    }
  }
}

TEST(OpenExrReader, ClipsADataWindowToTheDisplayWindow) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(100, 200), Imath::V2i(109, 207));
  part.data = Imath::Box2i(Imath::V2i(97, 198), Imath::V2i(104, 203));
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes, streamed, 1);
  const Region window = *reader->info().data_window;
  EXPECT_EQ(window.x, 0);
  EXPECT_EQ(window.y, 0);
  EXPECT_EQ(window.width, 5);   // x 100..104
  EXPECT_EQ(window.height, 4);  // y 200..203
  const RgbPicture picture = read_picture(*reader);
  EXPECT_EQ(picture.at(0, 0)[0], default_value(100, 200, 0));
  EXPECT_EQ(picture.at(4, 3)[2], default_value(104, 203, 2));
  expect_black(picture, 5, 0);
  expect_black(picture, 0, 4);
}

TEST(OpenExrReader, ADataWindowBesideTheDisplayWindowGivesBlackWithAWarning) {
  ExrPart part;
  part.data = Imath::Box2i(Imath::V2i(50, 50), Imath::V2i(55, 53));
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  ASSERT_TRUE(reader->info().data_window);
  EXPECT_EQ(reader->info().data_window->width, 0);
  ASSERT_EQ(reader->info().warnings.size(), 1u);
  EXPECT_NE(reader->info().warnings[0].find("outside the display window"), std::string::npos);
  const RgbPicture picture = read_picture(*reader);
  EXPECT_TRUE(std::all_of(picture.rgb.begin(), picture.rgb.end(), [](float v) { return v == 0.0f; }));
}

TEST(OpenExrReader, DecreasingLineOrderStillComesTopDown) {
  ExrPart part;
  part.line_order = Imf::DECREASING_Y;
  part.compression = Imf::PIZ_COMPRESSION;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(9, 40));
  const RgbPicture picture = decode(exr_file({part}), {}, 10 * 12 * 3);
  for (int y = 0; y <= 40; ++y) ASSERT_EQ(picture.at(9, y)[1], default_value(9, y, 1)) << y;
}

TEST(OpenExrReader, ReadsTiles) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(12, 9));
  part.tiles = Imf::TileDescription(4, 3, Imf::ONE_LEVEL);
  for (std::size_t band : {std::size_t{1}, detail::default_band_bytes}) {
    const RgbPicture picture = decode(exr_file({part}), streamed, band);
    for (int y = 0; y <= 9; ++y)
      for (int x = 0; x <= 12; ++x) ASSERT_EQ(picture.at(x, y)[0], default_value(x, y, 0)) << x << "," << y;
  }
}

TEST(OpenExrReader, ReadsLevelZeroOfMipAndRipMaps) {
  for (Imf::LevelMode mode : {Imf::MIPMAP_LEVELS, Imf::RIPMAP_LEVELS}) {
    ExrPart part;
    part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(15, 11));
    part.tiles = Imf::TileDescription(8, 8, mode);
    // Other levels hold values no level-0 pixel has.
    part.value = [](int x, int y, std::size_t c, int level) {
      return static_cast<float>(x + 16 * y) + 0.25f * static_cast<float>(c) + 1000.0f * static_cast<float>(level);
    };
    const RgbPicture picture = decode(exr_file({part}));
    ASSERT_EQ(picture.width, 16);
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) ASSERT_EQ(picture.at(x, y)[2], default_value(x, y, 2)) << mode;
  }
}

TEST(OpenExrReader, LuminanceOnlyIsGrey) {
  ExrPart part;
  part.channels = {{"Y"}};
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  EXPECT_TRUE(reader->info().warnings.empty());
  const RgbPicture picture = read_picture(*reader);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(picture.at(5, 3)[c], default_value(5, 3, 0));
}

TEST(OpenExrReader, ALoneColourChannelIsReadAsLuminance) {
  ExrPart part;
  part.channels = {{"G", Imf::FLOAT}, {"Z", Imf::FLOAT}};
  part.value = [](int x, int y, std::size_t c, int) { return c == 0 ? static_cast<float>(x * y) + 0.5f : -7.0f; };
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  ASSERT_EQ(reader->info().warnings.size(), 1u);
  EXPECT_NE(reader->info().warnings[0].find("luminance"), std::string::npos);
  const RgbPicture picture = read_picture(*reader);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(picture.at(3, 4)[c], 12.5f);
}

TEST(OpenExrReader, AMissingChannelOfThreeReadsAsZero) {
  ExrPart part;
  part.channels = {{"R"}, {"G"}};
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  ASSERT_EQ(reader->info().warnings.size(), 1u);
  EXPECT_NE(reader->info().warnings[0].find("channel B is missing"), std::string::npos);
  const RgbPicture picture = read_picture(*reader);
  EXPECT_EQ(picture.at(2, 1)[0], default_value(2, 1, 0));
  EXPECT_EQ(picture.at(2, 1)[1], default_value(2, 1, 1));
  EXPECT_EQ(picture.at(2, 1)[2], 0.0f);
}

// The reader's bands are not zero-filled, so the missing channel's zeros
// are its own: here each band's memory held other values just before. At
// 1024 x 48 every band (kept whole or streamed, halves or floats) is a 2 MiB
// mapping, which the PageBuffer released just before serves again (under
// AddressSanitizer it is operator new's, where the test cannot fail).
TEST(OpenExrReader, AMissingChannelReadsAsZeroInReusedMemory) {
  constexpr int width = 1024, height = 48;
  for (const Imf::PixelType type : {Imf::HALF, Imf::FLOAT}) {
    for (const ReaderSettings& settings : {ReaderSettings{}, streamed}) {
      ExrPart part;
      part.display = {Imath::V2i(0, 0), Imath::V2i(width - 1, height - 1)};
      part.channels = {{"R", type}, {"B", type}};
      const auto bytes = exr_file({part});
      {
        memory::PageBuffer<std::byte> released(std::size_t{2} << 20);
        std::fill(released.begin(), released.end(), std::byte{0x47});
      }
      auto reader = open_bytes(bytes, settings);
      const RgbPicture picture = read_picture(*reader);
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          const float blue = static_cast<float>(x) + 16.0f * static_cast<float>(y) + 0.25f;
          ASSERT_EQ(picture.at(x, y)[1], 0.0f) << x << ", " << y;
          ASSERT_EQ(picture.at(x, y)[2], type == Imf::HALF ? as_half(blue) : blue) << x << ", " << y;
        }
    }
  }
}

TEST(OpenExrReader, RebuildsLuminanceChroma) {
  auto rgb = [](int x, int y, int c) {
    const float base = 0.2f + 0.01f * static_cast<float>(x + y);
    return base * (c == 0 ? 1.2f : c == 1 ? 1.0f : 0.8f);
  };
  const auto bytes = testing::exr_yc_file(32, 24, rgb);
  const RgbPicture picture = decode(bytes, streamed, 1);
  ASSERT_EQ(picture.width, 32);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(picture.at(x, y)[c], rgb(x, y, c), 0.02 * rgb(x, y, c)) << x << "," << y;
}

TEST(OpenExrReader, WhiteLuminanceMakesTheUnitsAbsolute) {
  ExrPart part;
  part.edit_header = [](Imf::Header& header) { Imf::addWhiteLuminance(header, 179.5f); };
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  EXPECT_TRUE(reader->info().absolute);
  EXPECT_EQ(reader->info().to_absolute, (Vec3{179.5, 179.5, 179.5}));
}

TEST(OpenExrReader, AnUnusableWhiteLuminanceLeavesRelativeUnits) {
  ExrPart part;
  part.edit_header = [](Imf::Header& header) { Imf::addWhiteLuminance(header, -5.0f); };
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  EXPECT_FALSE(reader->info().absolute);
  EXPECT_EQ(reader->info().to_absolute, (Vec3{1.0, 1.0, 1.0}));
  ASSERT_EQ(reader->info().warnings.size(), 1u);
  EXPECT_NE(reader->info().warnings[0].find("whiteLuminance"), std::string::npos);
}

TEST(OpenExrReader, FramesPerSecondIsTheSequencesRate) {
  ExrPart part;
  EXPECT_FALSE(open_bytes(exr_file({part}))->info().frames_per_second);
  part.edit_header = [](Imf::Header& header) { Imf::addFramesPerSecond(header, Imf::Rational(30000, 1001)); };
  auto bytes = exr_file({part});
  EXPECT_DOUBLE_EQ(open_bytes(bytes)->info().frames_per_second.value_or(0.0), 30000.0 / 1001.0);
  part.edit_header = [](Imf::Header& header) { Imf::addFramesPerSecond(header, Imf::Rational(25, 0)); };
  bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  EXPECT_FALSE(reader->info().frames_per_second);
  ASSERT_EQ(reader->info().warnings.size(), 1u);
  EXPECT_EQ(reader->info().warnings[0], "framesPerSecond 25/0 is not a positive rate; it is ignored");
}

TEST(OpenExrReader, ChromaticitiesAreTakenAtTheirDecimalValues) {
  ExrPart part;
  part.edit_header = [](Imf::Header& header) {
    Imf::addChromaticities(header, Imf::Chromaticities(Imath::V2f(0.62955f, 0.341f), Imath::V2f(0.2867f, 0.6108f),
                                                       Imath::V2f(0.1489f, 0.07125f), Imath::V2f(0.3155f, 0.33165f)));
    header.insert("software", Imf::StringAttribute("a test 1.0"));
  };
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  const Primaries& p = reader->info().primaries;
  EXPECT_EQ(p.red.x, 0.62955);
  EXPECT_EQ(p.red.y, 0.341);
  EXPECT_EQ(p.green.x, 0.2867);
  EXPECT_EQ(p.green.y, 0.6108);
  EXPECT_EQ(p.blue.x, 0.1489);
  EXPECT_EQ(p.blue.y, 0.07125);
  EXPECT_EQ(p.white.x, 0.3155);
  EXPECT_EQ(p.white.y, 0.33165);
  EXPECT_EQ(reader->info().software, "a test 1.0");
}

TEST(OpenExrReader, UnusableChromaticitiesFallBackToRec709) {
  ExrPart part;
  part.edit_header = [](Imf::Header& header) {
    Imf::addChromaticities(header,
                           Imf::Chromaticities(Imath::V2f(0, 0), Imath::V2f(0, 0), Imath::V2f(0, 0), Imath::V2f(0, 0)));
  };
  auto bytes = exr_file({part});
  auto reader = open_bytes(bytes);
  EXPECT_EQ(reader->info().primaries.green.x, srgb_primaries.green.x);
  EXPECT_EQ(reader->info().primaries.white.x, srgb_primaries.white.x);
  ASSERT_EQ(reader->info().warnings.size(), 1u);
  EXPECT_NE(reader->info().warnings[0].find("chromaticities"), std::string::npos);
}

ExrPart named(std::string name) {
  ExrPart part;
  part.name = std::move(name);  // a move: GCC 12 warns (-Wrestrict) on assigning short literals
  return part;
}

std::vector<std::uint8_t> three_part_file() {
  ExrPart depth = named("depth"), beauty = named("beauty"), other = named("other");
  depth.channels = {{"Z", Imf::FLOAT}};
  other.tiles = Imf::TileDescription(4, 4, Imf::ONE_LEVEL);
  other.value = [](int x, int y, std::size_t c, int) {
    return 100.0f + static_cast<float>(x + 16 * y) + 0.25f * static_cast<float>(c);
  };
  return exr_file({depth, beauty, other});
}

TEST(OpenExrReader, MultiPartDefaultIsTheFirstPartWithColour) {
  const auto bytes = three_part_file();
  const RgbPicture picture = decode(bytes);
  EXPECT_EQ(picture.at(3, 2)[0], default_value(3, 2, 0));
}

TEST(OpenExrReader, MultiPartByNameAndByIndex) {
  const auto bytes = three_part_file();
  const RgbPicture by_name = decode(bytes, {"other"});
  const RgbPicture by_index = decode(bytes, {"2"});
  EXPECT_EQ(by_name.at(3, 2)[0], 100.0f + 35.0f);
  EXPECT_EQ(by_index.rgb, by_name.rgb);
  EXPECT_EQ(decode(bytes, {"1"}).rgb, decode(bytes).rgb);
}

TEST(OpenExrReader, MultiPartUnknownOrColourlessPartIsAnInvalidSetting) {
  const auto bytes = three_part_file();
  const std::string unknown = error_of<InvalidSetting>([&] { open_bytes(bytes, {"nope"}); }, "--part");
  EXPECT_NE(unknown.find("\"nope\""), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("0 \"depth\", 1 \"beauty\", 2 \"other\""), std::string::npos) << unknown;
  EXPECT_NE(error_of<InvalidSetting>([&] { open_bytes(bytes, {"3"}); }, "--part").find("its parts are"),
            std::string::npos);
  const std::string colourless = error_of<InvalidSetting>([&] { open_bytes(bytes, {"depth"}); }, "--part");
  EXPECT_NE(colourless.find("no colour channels"), std::string::npos) << colourless;
  EXPECT_NE(colourless.find("Z"), std::string::npos) << colourless;
}

// Blender's multilayer files: one part, channels named LAYER.PASS.CHANNEL.
ExrPart blender_layers() {
  ExrPart part;
  part.channels = {{"ViewLayer.Combined.A"}, {"ViewLayer.Combined.B"}, {"ViewLayer.Combined.G"},
                   {"ViewLayer.Combined.R"}, {"ViewLayer.Depth.Z", Imf::FLOAT}, {"ViewLayer.Mist.Y"}};
  return part;
}

TEST(OpenExrReader, ABlenderLayerIsReadByName) {
  const auto bytes = exr_file({blender_layers()});
  const RgbPicture picture = decode(bytes, {"", "ViewLayer.Combined"});
  // The fixture's value names the channel by its index: R is channel 3, G 2, B 1.
  EXPECT_EQ(picture.at(3, 2)[0], as_half(3.0f + 32.0f + 0.75f));
  EXPECT_EQ(picture.at(3, 2)[1], as_half(3.0f + 32.0f + 0.5f));
  EXPECT_EQ(picture.at(3, 2)[2], as_half(3.0f + 32.0f + 0.25f));
  // A luminance layer reads as grey.
  const RgbPicture mist = decode(bytes, {"", "ViewLayer.Mist"});
  EXPECT_EQ(mist.at(1, 1)[0], as_half(1.0f + 16.0f + 1.25f));
  EXPECT_EQ(mist.at(1, 1)[2], mist.at(1, 1)[0]);
}

TEST(OpenExrReader, WithoutOrWithAWrongLayerTheErrorListsTheLayers) {
  const auto bytes = exr_file({blender_layers()});
  const std::string none = error_of<Unsupported>([&] { open_bytes(bytes); });
  EXPECT_NE(none.find("its layers are \"ViewLayer.Combined\", \"ViewLayer.Mist\" (--layer NAME)"),
            std::string::npos)
      << none;
  const std::string wrong = error_of<InvalidSetting>([&] { open_bytes(bytes, {"", "ViewLayer.Depth"}); }, "--layer");
  EXPECT_NE(wrong.find("no layer \"ViewLayer.Depth\" with colour channels"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("\"ViewLayer.Combined\""), std::string::npos) << wrong;
}

TEST(OpenExrReader, APartNameWinsOverAnIndex) {
  ExrPart first = named("x"), second = named("0");
  second.value = [](int, int, std::size_t, int) { return 42.0f; };
  const auto bytes = exr_file({first, second});
  EXPECT_EQ(decode(bytes, {"0"}).at(1, 1)[0], 42.0f);
}

TEST(OpenExrReader, MultiViewTakesTheDefaultView) {
  ExrPart part;
  part.channels = {{"R"}, {"G"}, {"B"}, {"left.R"}, {"left.G"}, {"left.B"}};
  part.value = [](int x, int, std::size_t c, int) { return static_cast<float>(x) + (c >= 3 ? 500.0f : 0.0f); };
  part.edit_header = [](Imf::Header& header) { Imf::addMultiView(header, Imf::StringVector{"center", "left"}); };
  EXPECT_EQ(decode(exr_file({part})).at(4, 0)[1], 4.0f);

  // All channels prefixed: the first listed view is the default one.
  part.channels = {{"right.R"}, {"right.G"}, {"right.B"}, {"left.R"}, {"left.G"}, {"left.B"}};
  part.edit_header = [](Imf::Header& header) { Imf::addMultiView(header, Imf::StringVector{"left", "right"}); };
  EXPECT_EQ(decode(exr_file({part})).at(4, 0)[1], 504.0f);
}

// Within the budget the first pass keeps the data window decoded: the
// second reads no byte of the file (its pixel data is overwritten in between
// here) and gives the same values. At 0, or a byte short of the picture, the
// second pass decodes the file again and finds the damage.
TEST(OpenExrReader, APictureWithinTheMemoryBudgetIsDecodedOnce) {
  for (const Imf::PixelType type : {Imf::HALF, Imf::FLOAT}) {
    SCOPED_TRACE(type == Imf::HALF ? "HALF" : "FLOAT");
    ExrPart part;
    // 22 chunks: more than OpenEXR's line buffers, which would keep the last few.
    part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(39, 699));
    part.compression = Imf::PIZ_COMPRESSION;
    part.channels = {{"R", type}, {"G", type}, {"B", type}};
    const std::size_t picture_bytes = 40 * 700 * 3 * (type == Imf::HALF ? 2 : 4);
    for (const std::size_t budget : {default_memory_budget, picture_bytes, picture_bytes - 1, std::size_t{0}}) {
      SCOPED_TRACE("budget " + std::to_string(budget));
      auto bytes = exr_file({part});
      ReaderSettings settings;
      settings.memory_budget = budget;
      auto reader = open_bytes(bytes, settings, 40 * 12 * 32);  // streamed: a chunk a band
      const RgbPicture first = read_picture(*reader);
      const float value = part.value(39, 699, 2, 0);
      EXPECT_EQ(first.at(39, 699)[2], type == Imf::HALF ? as_half(value) : value);
      // The header and offset table stay; every chunk's data turns to garbage.
      std::fill(bytes.end() - static_cast<std::ptrdiff_t>(bytes.size() / 2), bytes.end(), std::uint8_t{0x5a});
      reader->restart();
      if (budget >= picture_bytes) {
        EXPECT_EQ(read_picture(*reader).rgb, first.rgb);
      } else {
        bool same = false;
        try {
          same = read_picture(*reader).rgb == first.rgb;
        } catch (const CorruptInput&) {
        }
        EXPECT_FALSE(same) << "the second pass did not decode the file again";
      }
    }
  }
}

// The kept picture serves grey and luminance/chroma pictures as the
// streamed one does.
TEST(OpenExrReader, AKeptPictureReadsAsAStreamedOne) {
  ExrPart grey;
  grey.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(20, 33));
  grey.channels = {{"Y"}};
  ExrPart partial;  // a data window inside the display window, G missing
  partial.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(30, 40));
  partial.data = Imath::Box2i(Imath::V2i(3, 5), Imath::V2i(25, 38));
  partial.channels = {{"R"}, {"B", Imf::FLOAT}};
  for (const auto& bytes : {exr_file({grey}), exr_file({partial}),
                            testing::exr_yc_file(18, 24, [](int x, int y, int c) {
                              return static_cast<float>(1 + x + 3 * y + c);
                            })}) {
    auto kept = open_bytes(bytes);
    auto streamed_reader = open_bytes(bytes, streamed, 1);
    const RgbPicture a = read_picture(*kept);
    kept->restart();
    EXPECT_EQ(read_picture(*kept).rgb, a.rgb);
    EXPECT_EQ(read_picture(*streamed_reader).rgb, a.rgb);
    // Bands through read_rows, which converts a kept picture's rows on every thread.
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    for (auto* reader : {kept.get(), streamed_reader.get()}) {
      reader->restart();
      const auto row_floats = static_cast<std::size_t>(a.width) * 3;
      std::vector<float> banded(a.rgb.size());
      for (std::int64_t first = 0; first < a.height; first += 5) {
        const auto rows = static_cast<std::size_t>(std::min<std::int64_t>(5, a.height - first));
        reader->read_rows(std::span(banded).subspan(static_cast<std::size_t>(first) * row_floats, rows * row_floats));
      }
      EXPECT_EQ(banded, a.rgb);
    }
  }
}

// OpenEXR's thread pool follows the conversion's thread count (none for
// one thread) where a band is decoded by one readPixels call; a picture
// kept whole is read in pieces on the conversion's own threads and leaves
// the pool as it was. The values depend on neither.
TEST(OpenExrReader, DecodesTheSameOnOneThreadAndOnSeveral) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(63, 299));  // 10 PIZ chunks
  part.compression = Imf::PIZ_COMPRESSION;
  part.value = [](int x, int y, std::size_t c, int) {
    return static_cast<float>(0.5 + 0.4 * std::sin(0.21 * x + 0.07 * y) + 0.1 * static_cast<double>(c));
  };
  const auto bytes = exr_file({part});
  std::vector<RgbPicture> pictures;
  for (const std::size_t threads : {std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    for (const ReaderSettings& settings : {ReaderSettings{}, streamed}) {
      const int pool_before = Imf::globalThreadCount();
      auto reader = open_bytes(bytes, settings, 64 * 12 * 32);
      const int expected = std::min<int>(static_cast<int>(threads), tbb::this_task_arena::max_concurrency());
      const bool in_pieces = settings.memory_budget > 0 && expected > 1;
      EXPECT_EQ(Imf::globalThreadCount(), in_pieces ? pool_before : expected > 1 ? expected : 0)
          << threads << " threads";
      pictures.push_back(read_picture(*reader));
    }
  }
  for (const RgbPicture& picture : pictures) EXPECT_EQ(picture.rgb, pictures.front().rgb);
  EXPECT_EQ(pictures.front().at(63, 299)[1], as_half(part.value(63, 299, 1, 0)));
}

// A picture kept whole is read in pieces of whole chunks, one a thread,
// from a data window that need not start at row 0: the same values for any
// number of threads and chunks, whatever rows the last chunk holds.
TEST(OpenExrReader, APictureKeptWholeIsReadInPiecesOfWholeChunks) {
  struct Case {
    Imf::Compression compression;
    int height;  // chunks of 1, 16, 32 and 256 rows, the last one short
    Imf::LineOrder order = Imf::INCREASING_Y;
  };
  for (const Case& c : {Case{Imf::NO_COMPRESSION, 7}, Case{Imf::ZIP_COMPRESSION, 50},
                        Case{Imf::PIZ_COMPRESSION, 300}, Case{Imf::PIZ_COMPRESSION, 70, Imf::DECREASING_Y},
                        Case{Imf::DWAB_COMPRESSION, 600}}) {
    ExrPart part;
    part.display = Imath::Box2i(Imath::V2i(-2, 5), Imath::V2i(40, 4 + c.height));
    part.compression = c.compression;
    part.line_order = c.order;
    part.value = [](int x, int y, std::size_t channel, int) {
      return static_cast<float>(0.5 + 0.4 * std::sin(0.3 * x + 0.05 * y) + 0.2 * static_cast<double>(channel));
    };
    const auto bytes = exr_file({part});
    const RgbPicture expected = decode(bytes, streamed);
    for (const int threads : {1, 2, 3, 5}) {
      tbb::task_arena arena(threads);
      arena.execute([&] {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                        static_cast<std::size_t>(threads));
        auto reader = open_bytes(bytes);
        const RgbPicture picture = read_picture(*reader);
        EXPECT_EQ(picture.rgb, expected.rgb) << c.compression << ", " << threads << " threads";
      });
    }
    if (c.compression != Imf::DWAB_COMPRESSION) {
      EXPECT_EQ(expected.at(40 + 2, c.height - 1)[2], as_half(part.value(40, 4 + c.height, 2, 0)));
    }
  }
}

// A file cut short fails in more than one piece: the error is the one a
// single readPixels call, and one thread, report (the first chunk in the
// file's line order that cannot be read), whichever piece fails first.
TEST(OpenExrReader, AFileCutShortGivesTheOneThreadErrorWhenReadInPieces) {
  for (const Imf::LineOrder order : {Imf::INCREASING_Y, Imf::DECREASING_Y}) {
    ExrPart part;
    part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(63, 299));  // 10 PIZ chunks
    part.compression = Imf::PIZ_COMPRESSION;
    part.line_order = order;
    part.value = [](int x, int y, std::size_t c, int) {
      return static_cast<float>(0.5 + 0.4 * std::sin(0.21 * x + 0.07 * y) + 0.1 * static_cast<double>(c));
    };
    auto bytes = exr_file({part});
    bytes.resize(bytes.size() * 2 / 5);  // within the chunks of the piece read first
    auto error_on = [&](int threads) {
      std::string message;
      tbb::task_arena arena(threads);
      arena.execute([&] {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                        static_cast<std::size_t>(threads));
        try {
          auto reader = open_bytes(bytes);
          read_picture(*reader);
        } catch (const CorruptInput& error) {
          message = error.what();
        }
      });
      return message;
    };
    const std::string alone = error_on(1);
    ASSERT_FALSE(alone.empty()) << "a file cut short was read";
    for (int run = 0; run < 20; ++run) EXPECT_EQ(error_on(2), alone) << "line order " << order << ", run " << run;
  }
}

// The pieces each open the file again; one whose header has changed since
// the first reading (its data window here, which the frame buffer was laid
// out for) is an error, not a write outside the picture.
TEST(OpenExrReader, AHeaderChangedBeforeThePiecesAreReadIsAnError) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(63, 63));  // 4 ZIP chunks
  auto bytes = exr_file({part});
  tbb::task_arena arena(2);
  arena.execute([&] {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    auto reader = open_bytes(bytes);
    const std::string name = "dataWindow";
    const auto at = std::search(bytes.begin(), bytes.end(), name.begin(), name.end());
    ASSERT_NE(at, bytes.end());
    // name, NUL, "box2i", NUL, the size (4 bytes), then xMin yMin xMax yMax.
    const auto x_max = static_cast<std::size_t>(at - bytes.begin()) + name.size() + 1 + 6 + 4 + 8;
    ASSERT_EQ(bytes[x_max], 63);
    bytes[x_max] = 62;
    std::vector<float> rows(64 * 3 * 64);
    try {
      reader->read_rows(rows);
      FAIL() << "a changed header was read";
    } catch (const CorruptInput& error) {
      EXPECT_NE(std::string(error.what()).find("the file changed while it was read"), std::string::npos)
          << error.what();
    }
  });
}

TEST(OpenExrReader, RestartReadsTheSamePictureAgain) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(9, 49));
  const auto bytes = exr_file({part});
  auto reader = open_bytes(bytes, streamed, 10 * 12 * 16);
  const RgbPicture first = read_picture(*reader);
  reader->restart();
  const RgbPicture second = read_picture(*reader);
  EXPECT_EQ(first.rgb, second.rgb);
  EXPECT_EQ(first.at(9, 49)[0], default_value(9, 49, 0));
}

TEST(OpenExrReader, ReadRowChecksItsArguments) {
  const auto bytes = exr_file({ExrPart{}});
  auto reader = open_bytes(bytes);
  std::vector<float> short_row(8 * 3 - 1);
  EXPECT_THROW(reader->read_row(short_row), std::invalid_argument);
  std::vector<float> row(8 * 3);
  for (int y = 0; y < 6; ++y) reader->read_row(row);
  EXPECT_THROW(reader->read_row(row), std::logic_error);
}

TEST(OpenExrReader, APictureWithoutColourIsUnsupported) {
  ExrPart part;
  part.channels = {{"Z", Imf::FLOAT}, {"A"}};
  const auto bytes = exr_file({part});
  const std::string message = error_of<Unsupported>([&] { open_bytes(bytes); });
  EXPECT_NE(message.find("A, Z"), std::string::npos) << message;
}

TEST(OpenExrReader, NotAnExrFile) {
  const std::vector<std::uint8_t> text{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
  EXPECT_NE(error_of<CorruptInput>([&] { open_bytes(text); }).find("magic number"), std::string::npos);
  const std::vector<std::uint8_t> empty;
  EXPECT_NE(error_of<CorruptInput>([&] { open_bytes(empty); }).find("magic number"), std::string::npos);
}

TEST(OpenExrReader, ATruncatedFileIsCorrupt) {
  ExrPart part;
  part.display = Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(63, 63));
  part.compression = Imf::NO_COMPRESSION;
  const auto whole = exr_file({part});
  for (std::size_t keep : {std::size_t{12}, std::size_t{200}, whole.size() / 2, whole.size() - 3}) {
    const std::vector<std::uint8_t> cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(keep));
    const std::string message = error_of<CorruptInput>([&] {
      auto reader = open_bytes(cut);
      read_picture(*reader);
    });
    EXPECT_NE(message.find("OpenEXR"), std::string::npos) << keep << ": " << message;
  }
}

TEST(OpenExrReader, RefusesATallDataWindowBeforeAllocating) {
  auto bytes = exr_file({ExrPart{}});
  ASSERT_TRUE(testing::patch_box(bytes, "dataWindow", 0, 0, 7, (1 << 30) - 1));
  const std::string message = error_of<CorruptInput>([&] { open_bytes(bytes); });
  EXPECT_NE(message.find("offset table"), std::string::npos) << message;
}

TEST(OpenExrReader, RefusesAWideDataWindowThatTheFileCannotHold) {
  auto bytes = exr_file({ExrPart{}});
  ASSERT_TRUE(testing::patch_box(bytes, "dataWindow", 0, 0, (1 << 30) - 1, 0));
  ASSERT_TRUE(testing::patch_box(bytes, "displayWindow", 0, 0, (1 << 30) - 1, 0));
  const std::string message = error_of<CorruptInput>([&] { open_bytes(bytes); });
  EXPECT_NE(message.find("cannot be stored in a file of"), std::string::npos) << message;
}

TEST(OpenExrReader, RefusesADisplayWindowThatOnlyABombCouldFill) {
  // Pixels outside the data window cost nothing: a few hundred bytes would
  // otherwise be a 20000 x 20000 picture of black.
  auto bytes = exr_file({ExrPart{}});
  ASSERT_TRUE(testing::patch_box(bytes, "displayWindow", 0, 0, 19999, 19999));
  const std::string message = error_of<LimitExceeded>([&] { open_bytes(bytes); });
  EXPECT_NE(message.find("a display window of 20000 x 20000 pixels (2400000000 bytes of samples) from a file of " +
                         std::to_string(bytes.size()) + " bytes"),
            std::string::npos)
      << message;
  // The same data window in a display window the ratio allows is read.
  auto modest = exr_file({ExrPart{}});
  ASSERT_TRUE(testing::patch_box(modest, "displayWindow", 0, 0, 99, 99));
  EXPECT_EQ(open_bytes(modest)->info().width, 100);
}

TEST(OpenExrReader, RefusesWindowsBeyondTheLimits) {
  auto wide = exr_file({ExrPart{}});
  ASSERT_TRUE(testing::patch_box(wide, "dataWindow", INT_MIN, 0, INT_MAX, 0));
  EXPECT_NE(error_of<LimitExceeded>([&] { open_bytes(wide); }).find("2^31"), std::string::npos);

  auto many = exr_file({ExrPart{}});
  ASSERT_TRUE(testing::patch_box(many, "displayWindow", 0, 0, 1 << 21, 1 << 21));
  EXPECT_NE(error_of<LimitExceeded>([&] { open_bytes(many); }).find("2^40"), std::string::npos);

  auto far = exr_file({ExrPart{}});
  ASSERT_TRUE(testing::patch_box(far, "dataWindow", 800000000, 800000000, 800000007, 800000005));
  EXPECT_NE(error_of<LimitExceeded>([&] { open_bytes(far); }).find("too far"), std::string::npos);

  auto empty = exr_file({ExrPart{}});
  ASSERT_TRUE(testing::patch_box(empty, "dataWindow", 5, 0, 4, 5));
  EXPECT_NE(error_of<CorruptInput>([&] { open_bytes(empty); }).find("is empty"), std::string::npos);
}

TEST(OpenExrReader, RefusesHugeTiles) {
  ExrPart part;
  part.tiles = Imf::TileDescription(4, 4, Imf::ONE_LEVEL);
  auto bytes = exr_file({part});
  ASSERT_TRUE(testing::patch_tile_size(bytes, 70000, 1));
  EXPECT_NE(error_of<LimitExceeded>([&] { open_bytes(bytes); }).find("tiles of 70000 x 1"), std::string::npos);
}

// ------------------------------------------------------------- shared data

struct SharedFile {
  const char* name;
  std::int64_t width, height;
};

void PrintTo(const SharedFile& file, std::ostream* out) { *out << file.name; }

class OpenExrSharedFile : public ::testing::TestWithParam<SharedFile> {};

TEST_P(OpenExrSharedFile, DecodesCompletely) {
  EXR_FILE_OR_SKIP(path, GetParam().name);
  auto reader = open_reader(InputFile::open(path.string()));
  EXPECT_EQ(reader->info().width, GetParam().width);
  EXPECT_EQ(reader->info().height, GetParam().height);
  EXPECT_EQ(reader->info().format, "openexr");
  const RgbPicture picture = read_picture(*reader);
  const auto lit = std::count_if(picture.rgb.begin(), picture.rgb.end(), [](float v) { return v != 0.0f; });
  EXPECT_GT(lit, 0) << "an all-black picture";
  std::vector<float> row(static_cast<std::size_t>(GetParam().width) * 3);
  EXPECT_THROW(reader->read_row(row), std::logic_error);
}

// SOURCES.md section 3, with the display sizes.
const SharedFile shared_files[] = {
    {"AllHalfValues.exr", 256, 256},
    {"Beachball_multipart.0001.exr", 2048, 1556},
    {"BrightRingsNanInf.exr", 800, 800},
    {"Carrots.exr", 600, 400},
    {"ColorCodedLevels.exr", 512, 512},
    {"DisplayWindow_t08.exr", 501, 401},
    {"GammaChart.exr", 800, 800},
    {"Garden.exr", 874, 493},
    {"MultiView_Adjuster_b44a.exr", 775, 678},
    {"Tree.exr", 928, 906},
    {"WideFloatRange.exr", 500, 500},
    {"XYZ.exr", 610, 406},
    {"XYZ_YC.exr", 610, 406},
    {"comp_b44.exr", 586, 674},
    {"comp_dwaa_v2.exr", 587, 675},
    {"comp_dwab_v2.exr", 587, 675},
    {"comp_none.exr", 587, 675},
    {"comp_piz.exr", 587, 675},
    {"comp_rle.exr", 587, 675},
    {"comp_zip.exr", 587, 675},
    {"comp_zips.exr", 587, 675},
    {"lineOrder_decreasing.exr", 237, 119},
    {"v1.7.test.planar.exr", 217, 197},
    {"v1.7.test.tiled.exr", 217, 197},
};

INSTANTIATE_TEST_SUITE_P(Exr, OpenExrSharedFile, ::testing::ValuesIn(shared_files),
                         [](const ::testing::TestParamInfo<SharedFile>& param) {
                           std::string name = param.param.name;
                           std::replace_if(
                               name.begin(), name.end(),
                               [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
                           return name;
                         });

TEST(OpenExrSharedData, EveryFileInTheFolderIsListed) {
  const auto folder = testing::exr_data("");
  if (!folder) GTEST_SKIP() << "shared/data is not there";
  for (const auto& entry : fs::directory_iterator(*folder)) {
    if (entry.path().extension() != ".exr") continue;
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(std::any_of(std::begin(shared_files), std::end(shared_files),
                            [&](const SharedFile& file) { return name == file.name; }))
        << name << " is not decoded by OpenExrSharedFile";
  }
}

// Mean of |a - b| over samples where both are finite, relative to the mean of |b|.
double relative_mean_difference(const RgbPicture& a, const RgbPicture& b, std::int64_t width, std::int64_t height) {
  double difference = 0.0, magnitude = 0.0;
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double u = a.at(x, y)[c], v = b.at(x, y)[c];
        if (!std::isfinite(u) || !std::isfinite(v)) continue;
        difference += std::abs(u - v);
        magnitude += std::abs(v);
      }
  return difference / magnitude;
}

TEST(OpenExrSharedData, TheCompressionSeriesAgrees) {
  EXR_FILE_OR_SKIP(none_path, "comp_none.exr");
  const RgbPicture none = decode_file(none_path);
  for (const char* name : {"comp_rle.exr", "comp_zips.exr", "comp_zip.exr", "comp_piz.exr", "comp_pxr24.exr"}) {
    const auto path = *testing::exr_data(name);
    if (!fs::exists(path)) continue;  // comp_pxr24 is not in every copy of the data
    const RgbPicture other = decode_file(path);
    ASSERT_EQ(other.rgb.size(), none.rgb.size()) << name;
    std::size_t differing = 0;
    for (std::size_t i = 0; i < none.rgb.size(); ++i) differing += same_sample(other.rgb[i], none.rgb[i]) ? 0 : 1;
    EXPECT_EQ(differing, 0u) << name;
  }
  for (const char* name : {"comp_dwaa_v2.exr", "comp_dwab_v2.exr"}) {
    const RgbPicture lossy = decode_file(*testing::exr_data(name));
    ASSERT_EQ(lossy.rgb.size(), none.rgb.size()) << name;
    EXPECT_LT(relative_mean_difference(lossy, none, none.width, none.height), 0.02) << name;  // 0.0074 measured
    EXPECT_NE(lossy.rgb, none.rgb) << name << " is lossy: identical pixels mean the wrong file was read";
  }
  // B44 with subsampled chroma, one pixel smaller each way.
  const RgbPicture b44 = decode_file(*testing::exr_data("comp_b44.exr"));
  ASSERT_EQ(b44.width, 586);
  EXPECT_LT(relative_mean_difference(b44, none, 586, 674), 0.04);  // 0.020 measured
}

double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

TEST(OpenExrSharedData, TreeIsAbsoluteAndItsLuminanceAgreesWithOpenExrsOwn) {
  EXR_FILE_OR_SKIP(path, "Tree.exr");
  auto reader = open_reader(InputFile::open(path.string()));
  const ImageInfo& info = reader->info();
  EXPECT_TRUE(info.absolute);
  EXPECT_EQ(info.to_absolute, (Vec3{621.0, 621.0, 621.0}));
  EXPECT_EQ(info.primaries.red.x, 0.62955);
  EXPECT_EQ(info.primaries.red.y, 0.341);
  EXPECT_EQ(info.primaries.green.x, 0.2867);
  EXPECT_EQ(info.primaries.green.y, 0.6108);
  EXPECT_EQ(info.primaries.blue.x, 0.1489);
  EXPECT_EQ(info.primaries.blue.y, 0.07125);
  EXPECT_EQ(info.primaries.white.x, 0.3155);
  EXPECT_EQ(info.primaries.white.y, 0.33165);

  // Path 1: this reader, row by row, with wardtone's luminance weights.
  const auto weights = luminance_weights(info.primaries);
  ASSERT_TRUE(weights);
  std::vector<double> ours;
  std::vector<float> row(static_cast<std::size_t>(info.width) * 3);
  for (std::int64_t y = 0; y < info.height; ++y) {
    reader->read_row(row);
    for (std::size_t x = 0; x < static_cast<std::size_t>(info.width); ++x) {
      double l = 0.0;
      for (std::size_t c = 0; c < 3; ++c) l += (*weights)[c] * info.to_absolute[c] * row[3 * x + c];
      if (std::isfinite(l)) ours.push_back(l);
    }
  }

  // Path 2, independent of the reader and of core/color: the whole picture
  // at once through Imf::RgbaInputFile, whiteLuminance and chromaticities
  // from its header, and the luminance weights OpenEXR itself computes from
  // the chromaticities (RgbaYca::computeYw).
  Imf::Header header;
  const RgbPicture whole = testing::rgba_reference(path, &header);
  ASSERT_TRUE(Imf::hasWhiteLuminance(header));
  const double white = Imf::whiteLuminance(header);
  const Imath::V3f yw = Imf::RgbaYca::computeYw(Imf::chromaticities(header));
  std::vector<double> theirs;
  for (std::size_t i = 0; i < whole.rgb.size(); i += 3) {
    const double l = white * (yw.x * whole.rgb[i] + yw.y * whole.rgb[i + 1] + yw.z * whole.rgb[i + 2]);
    if (std::isfinite(l)) theirs.push_back(l);
  }

  ASSERT_EQ(ours.size(), theirs.size());
  const double our_median = median(ours), their_median = median(theirs);
  const double our_max = *std::max_element(ours.begin(), ours.end());
  const double their_max = *std::max_element(theirs.begin(), theirs.end());
  EXPECT_NEAR(our_median, their_median, 1e-4 * their_median);
  EXPECT_NEAR(our_max, their_max, 1e-4 * their_max);
  // SOURCES.md: median about 23, max about 6,590 cd/m².
  EXPECT_NEAR(our_median, 23.0, 1.5);
  EXPECT_NEAR(our_max, 6590.0, 100.0);
}

TEST(OpenExrSharedData, XyzChromaticitiesGiveLuminanceFromTheGreenChannel) {
  EXR_FILE_OR_SKIP(path, "XYZ.exr");
  auto reader = open_reader(InputFile::open(path.string()));
  const Primaries& p = reader->info().primaries;
  EXPECT_EQ(p.red.x, xyz_primaries.red.x);
  EXPECT_EQ(p.red.y, xyz_primaries.red.y);
  EXPECT_EQ(p.green.x, xyz_primaries.green.x);
  EXPECT_EQ(p.green.y, xyz_primaries.green.y);
  EXPECT_EQ(p.blue.x, xyz_primaries.blue.x);
  EXPECT_EQ(p.blue.y, xyz_primaries.blue.y);
  EXPECT_EQ(p.white.x, xyz_primaries.white.x);
  EXPECT_EQ(p.white.y, xyz_primaries.white.y);
  const auto weights = luminance_weights(p);
  ASSERT_TRUE(weights);
  EXPECT_NEAR((*weights)[0], 0.0, 1e-12);
  EXPECT_NEAR((*weights)[1], 1.0, 1e-12);
  EXPECT_NEAR((*weights)[2], 0.0, 1e-12);
  const RgbPicture xyz = read_picture(*reader);

  const RgbPicture yc = decode_file(*testing::exr_data("XYZ_YC.exr"));
  ASSERT_EQ(yc.width, xyz.width);
  ASSERT_EQ(yc.height, xyz.height);
  // Same picture: Y (the G channel) closely, X and Z loosely (subsampled chroma).
  double y_difference = 0.0, y_magnitude = 0.0;
  for (std::size_t i = 1; i < xyz.rgb.size(); i += 3) {
    y_difference += std::abs(yc.rgb[i] - xyz.rgb[i]);
    y_magnitude += std::abs(xyz.rgb[i]);
  }
  EXPECT_LT(y_difference / y_magnitude, 0.005);                               // 0.0014 measured
  EXPECT_LT(relative_mean_difference(yc, xyz, xyz.width, xyz.height), 0.03);  // 0.012 measured
}

void expect_data_window(const char* name, Region expected) {
  const fs::path path = *testing::exr_data(name);
  auto reader = open_reader(InputFile::open(path.string()));
  ASSERT_TRUE(reader->info().data_window) << name;
  const Region window = *reader->info().data_window;
  EXPECT_EQ(window.x, expected.x) << name;
  EXPECT_EQ(window.y, expected.y) << name;
  EXPECT_EQ(window.width, expected.width) << name;
  EXPECT_EQ(window.height, expected.height) << name;
  const RgbPicture picture = read_picture(*reader);
  const RgbPicture reference = testing::rgba_reference(path);
  ASSERT_EQ(picture.rgb.size(), reference.rgb.size()) << name;
  std::size_t lit_inside = 0;
  for (std::int64_t y = 0; y < picture.height; ++y)
    for (std::int64_t x = 0; x < picture.width; ++x) {
      const bool inside =
          x >= expected.x && x < expected.x + expected.width && y >= expected.y && y < expected.y + expected.height;
      for (int c = 0; c < 3; ++c) {
        const float v = picture.at(x, y)[c];
        if (!inside) {
          ASSERT_EQ(v, 0.0f) << name << " at " << x << "," << y;
        }
        if (inside && v != 0.0f) ++lit_inside;
        ASSERT_TRUE(same_sample(v, reference.at(x, y)[c])) << name << " at " << x << "," << y;
      }
    }
  EXPECT_GT(lit_inside, 0u) << name;
}

TEST(OpenExrSharedData, DataWindowsInsideTheDisplayWindow) {
  EXR_FILE_OR_SKIP(path, "DisplayWindow_t08.exr");
  expect_data_window("DisplayWindow_t08.exr", Region{30, 40, 400, 300});
  expect_data_window("v1.7.test.planar.exr", Region{20, 20, 178, 155});
}

void expect_same_as_rgba_reference(const char* name, const ReaderSettings& settings = {}) {
  const fs::path path = *testing::exr_data(name);
  const RgbPicture picture = decode_file(path, settings);
  const RgbPicture reference = testing::rgba_reference(path);
  ASSERT_EQ(picture.width, reference.width) << name;
  ASSERT_EQ(picture.height, reference.height) << name;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < picture.rgb.size(); ++i)
    differing += same_sample(picture.rgb[i], reference.rgb[i]) ? 0 : 1;
  EXPECT_EQ(differing, 0u) << name;
}

TEST(OpenExrSharedData, DecreasingLineOrderMatchesAWholeRead) {
  EXR_FILE_OR_SKIP(path, "lineOrder_decreasing.exr");
  expect_same_as_rgba_reference("lineOrder_decreasing.exr");
}

TEST(OpenExrSharedData, TiledLuminanceGarden) {
  EXR_FILE_OR_SKIP(path, "Garden.exr");
  const RgbPicture garden = decode_file(path);
  for (std::size_t i = 0; i < garden.rgb.size(); i += 3) {
    ASSERT_EQ(garden.rgb[i], garden.rgb[i + 1]);
    ASSERT_EQ(garden.rgb[i], garden.rgb[i + 2]);
  }
  expect_same_as_rgba_reference("Garden.exr");
}

TEST(OpenExrSharedData, MipMapLevelZero) {
  EXR_FILE_OR_SKIP(path, "ColorCodedLevels.exr");
  expect_same_as_rgba_reference("ColorCodedLevels.exr");
}

TEST(OpenExrSharedData, BeachballParts) {
  EXR_FILE_OR_SKIP(path, "Beachball_multipart.0001.exr");
  auto reader = open_reader(InputFile::open(path.string()));
  EXPECT_EQ(reader->info().width, 2048);
  EXPECT_EQ(reader->info().height, 1556);
  // Part 0, rgba_right: data (654,245)-(1530,1120).
  EXPECT_EQ(reader->info().data_window->x, 654);
  EXPECT_EQ(reader->info().data_window->y, 245);
  EXPECT_EQ(reader->info().data_window->width, 877);
  EXPECT_EQ(reader->info().data_window->height, 876);
  expect_same_as_rgba_reference("Beachball_multipart.0001.exr");  // RgbaInputFile reads part 0

  auto left = open_reader(InputFile::open(path.string()), {"rgba_left"});
  EXPECT_EQ(left->info().data_window->x, 688);
  const RgbPicture by_name = read_picture(*left);
  const RgbPicture by_index = decode_file(path, {"4"});
  EXPECT_EQ(by_name.rgb, by_index.rgb);
  EXPECT_NE(by_name.rgb, decode_file(path).rgb);

  const std::string unknown =
      error_of<InvalidSetting>([&] { open_reader(InputFile::open(path.string()), {"rgba_centre"}); }, "--part");
  EXPECT_NE(unknown.find("0 \"rgba_right\", 1 \"depth_left\""), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("9 \"whitebarmask_right\""), std::string::npos) << unknown;
  error_of<InvalidSetting>([&] { open_reader(InputFile::open(path.string()), {"depth_left"}); }, "--part");
  error_of<InvalidSetting>([&] { open_reader(InputFile::open(path.string()), {"10"}); }, "--part");
}

TEST(OpenExrSharedData, MultiViewReadsTheDefaultView) {
  EXR_FILE_OR_SKIP(path, "MultiView_Adjuster_b44a.exr");
  expect_same_as_rgba_reference("MultiView_Adjuster_b44a.exr");  // RgbaInputFile: the unprefixed R, G, B
}

TEST(OpenExrSharedData, AllHalfValuesArriveAsTheyAre) {
  EXR_FILE_OR_SKIP(path, "AllHalfValues.exr");
  const RgbPicture picture = decode_file(path);
  const auto nan = std::count_if(picture.rgb.begin(), picture.rgb.end(), [](float v) { return std::isnan(v); });
  const auto inf = std::count_if(picture.rgb.begin(), picture.rgb.end(), [](float v) { return std::isinf(v); });
  const auto negative = std::count_if(picture.rgb.begin(), picture.rgb.end(), [](float v) { return v < 0.0f; });
  EXPECT_GT(nan, 0);
  EXPECT_GT(inf, 0);
  EXPECT_GT(negative, 0);
  EXPECT_TRUE(std::find(picture.rgb.begin(), picture.rgb.end(), 65504.0f) != picture.rgb.end());
  expect_same_as_rgba_reference("AllHalfValues.exr");
}

TEST(OpenExrSharedData, BrightRingsKeepNanAndInfinity) {
  EXR_FILE_OR_SKIP(path, "BrightRingsNanInf.exr");
  const RgbPicture picture = decode_file(path);
  EXPECT_TRUE(std::any_of(picture.rgb.begin(), picture.rgb.end(), [](float v) { return std::isnan(v); }));
  EXPECT_TRUE(std::any_of(picture.rgb.begin(), picture.rgb.end(), [](float v) { return std::isinf(v); }));
  EXPECT_TRUE(
      std::any_of(picture.rgb.begin(), picture.rgb.end(), [](float v) { return std::isfinite(v) && v > 1000; }));
}

TEST(OpenExrSharedData, WideFloatRangeIsALoneLuminanceChannel) {
  EXR_FILE_OR_SKIP(path, "WideFloatRange.exr");
  auto reader = open_reader(InputFile::open(path.string()));
  ASSERT_EQ(reader->info().warnings.size(), 1u);
  EXPECT_NE(reader->info().warnings[0].find("only channel G"), std::string::npos);
  const RgbPicture picture = read_picture(*reader);
  float largest = 0.0f;
  for (std::size_t i = 0; i < picture.rgb.size(); i += 3) {
    ASSERT_TRUE(same_sample(picture.rgb[i], picture.rgb[i + 1]));
    ASSERT_TRUE(same_sample(picture.rgb[i], picture.rgb[i + 2]));
    if (std::isfinite(picture.rgb[i])) largest = std::max(largest, std::abs(picture.rgb[i]));
  }
  EXPECT_GT(largest, 1e37f);  // float samples, not squeezed through half
}

TEST(OpenExrSharedData, MemoryInputReadsLikeTheFile) {
  EXR_FILE_OR_SKIP(path, "comp_zip.exr");
  const auto bytes = testing::file_bytes(path);
  EXPECT_EQ(decode(bytes).rgb, decode_file(path).rgb);
}

TEST(OpenExrSharedData, MalformedFilesFailCleanly) {
  MALFORMED_OR_SKIP(invalid, "exr_invalid.exr");
  const std::string name = invalid.string();
  EXPECT_NE(error_of<CorruptInput>([&] { open_reader(InputFile::open(name)); }, name).find("magic number"),
            std::string::npos);

  const std::string early = testing::malformed_data("exr_comp_early_eof_piz.exr")->string();
  const std::string early_message = error_of<CorruptInput>(
      [&] {
        auto reader = open_reader(InputFile::open(early));
        read_picture(*reader);
      },
      early);
  EXPECT_NE(early_message.find("Invalid size field in header attribute"), std::string::npos) << early_message;

  const std::string bounds = testing::malformed_data("exr_comp_bad_pos_bounds_pxr24.exr")->string();
  EXPECT_NE(error_of<LimitExceeded>([&] { open_reader(InputFile::open(bounds)); }, bounds).find("too far"),
            std::string::npos);

  // Its header is valid; the pixel data is not.
  const std::string tiled = testing::malformed_data("exr_tiled_header_only.exr")->string();
  const std::string tiled_message = error_of<CorruptInput>(
      [&] {
        auto reader = open_reader(InputFile::open(tiled));
        EXPECT_EQ(reader->info().width, 60);
        read_picture(*reader);
      },
      tiled);
  EXPECT_NE(tiled_message.find("pixel data"), std::string::npos) << tiled_message;
}

}  // namespace
}  // namespace wardtone::openexr
