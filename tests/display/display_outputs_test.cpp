// SPDX-License-Identifier: MIT
// What --display puts into PNG files and the report: cICP for PQ and HLG,
// cICP and an iCCP profile (made by Little CMS) for Display P3, and the
// codes themselves; a cICP PNG opens in headless Chromium.
#include <gtest/gtest.h>
#include <lcms2.h>
#include <png.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "icc/display_profile.hpp"
#include "support/chromium.hpp"
#include "support/command.hpp"
#include "support/png_decode.hpp"

namespace wardtone {
namespace {

const std::string sample = std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr";

// The data of the first chunk called `name`, from a walk over the file's chunks.
std::optional<std::string> chunk_data(const std::string& png, const std::string& name) {
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(png[i])); };
    const std::uint32_t length = byte(at) << 24 | byte(at + 1) << 16 | byte(at + 2) << 8 | byte(at + 3);
    if (png.compare(at + 4, 4, name) == 0) return png.substr(at + 8, length);
    at += 12 + length;
  }
  return std::nullopt;
}

// The iCCP profile, inflated by libpng.
std::vector<std::uint8_t> embedded_profile(const std::filesystem::path& path) {
  FILE* file = std::fopen(path.c_str(), "rb");
  EXPECT_NE(file, nullptr);
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<std::uint8_t> profile;
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_init_io(png, file);
    png_read_info(png, info);
    png_charp name = nullptr;
    int compression = 0;
    png_bytep data = nullptr;
    png_uint_32 length = 0;
    if (png_get_iCCP(png, info, &name, &compression, &data, &length) != 0) profile.assign(data, data + length);
  }
  png_destroy_read_struct(&png, &info, nullptr);
  std::fclose(file);
  return profile;
}

// SMPTE ST 2084 written out again, apart from the library's.
double pq(double luminance) {
  const double m1 = 2610.0 / 16384.0, m2 = 2523.0 / 4096.0 * 128.0;
  const double c1 = 3424.0 / 4096.0, c2 = 2413.0 / 4096.0 * 32.0, c3 = 2392.0 / 4096.0 * 32.0;
  const double p = std::pow(luminance / 10000.0, m1);
  return std::pow((c1 + c2 * p) / (1.0 + c3 * p), m2);
}

TEST(DisplayPng, Bt2100PqIsSixteenBitsWithCicpAndTheSunAtThePeaksCode) {
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({sample, "--display", "bt2100-pq", "-o", (directory / "x.png").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string bytes = testing::read_file(directory / "x.png");
  const auto cicp = chunk_data(bytes, "cICP");
  ASSERT_TRUE(cicp);
  EXPECT_EQ(*cicp, std::string({9, 16, 0, 1}));
  const test::DecodedPng png = test::decode_png(directory / "x.png");
  EXPECT_EQ(png.bit_depth, 16);
  EXPECT_FALSE(png.srgb_intent);
  EXPECT_FALSE(png.gamma);
  EXPECT_FALSE(png.has_chunk("iCCP"));
  const auto cicp_at = std::find(png.chunk_names.begin(), png.chunk_names.end(), "cICP");
  const auto idat_at = std::find(png.chunk_names.begin(), png.chunk_names.end(), "IDAT");
  EXPECT_LT(cicp_at, idat_at);
  // The sun disc (10^5 cd/m²) clips at the 1000 cd/m² peak, stored as
  // PQ(1000) and not as full scale.
  const auto peak_code = static_cast<std::uint16_t>(std::lround(pq(1000.0) * 65535.0));
  EXPECT_EQ(*std::max_element(png.samples.begin(), png.samples.end()), peak_code);
}

TEST(DisplayPng, HlgSaysSoInCicp) {
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({sample, "--display", "bt2100-hlg", "-o", (directory / "x.png").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(chunk_data(testing::read_file(directory / "x.png"), "cICP"), std::string({9, 18, 0, 1}));
}

TEST(DisplayPng, SrgbStaysAsItWas) {
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({sample, "-o", (directory / "x.png").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const test::DecodedPng png = test::decode_png(directory / "x.png");
  EXPECT_FALSE(png.has_chunk("cICP"));
  EXPECT_FALSE(png.has_chunk("iCCP"));
  EXPECT_TRUE(png.srgb_intent);
}

// Little CMS's own transform from the embedded Display P3 profile to its
// built-in sRGB profile against the matrix path: P3 codes decoded with the
// sRGB curve, the published P3-to-sRGB matrix (both D65), encoded again.
TEST(DisplayPng, DisplayP3HasCicpAndAProfileThatLittleCmsReadsAsP3) {
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({sample, "--display", "display-p3", "-o", (directory / "x.png").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(chunk_data(testing::read_file(directory / "x.png"), "cICP"), std::string({12, 13, 0, 1}));
  const std::vector<std::uint8_t> profile_bytes = embedded_profile(directory / "x.png");
  ASSERT_FALSE(profile_bytes.empty());
  EXPECT_FALSE(test::decode_png(directory / "x.png").srgb_intent);

  cmsHPROFILE p3 = cmsOpenProfileFromMem(profile_bytes.data(), static_cast<cmsUInt32Number>(profile_bytes.size()));
  ASSERT_NE(p3, nullptr);
  cmsHPROFILE srgb = cmsCreate_sRGBProfile();
  cmsHTRANSFORM transform = cmsCreateTransform(p3, TYPE_RGB_DBL, srgb, TYPE_RGB_DBL, INTENT_RELATIVE_COLORIMETRIC, 0);
  ASSERT_NE(transform, nullptr);
  const double p3_to_srgb[3][3] = {{1.2249, -0.2247, 0.0}, {-0.0420, 1.0419, 0.0}, {-0.0197, -0.0786, 1.0979}};
  const auto decode = [](double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); };
  const auto encode = [](double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; };
  for (const std::array<double, 3> code : {std::array<double, 3>{200, 180, 160}, {128, 128, 128}, {90, 140, 200}}) {
    double in[3], out[3];
    for (int c = 0; c < 3; ++c) in[c] = code[c] / 255.0;
    cmsDoTransform(transform, in, out, 1);
    for (int r = 0; r < 3; ++r) {
      double linear = 0.0;
      for (int c = 0; c < 3; ++c) linear += p3_to_srgb[r][c] * decode(in[c]);
      EXPECT_NEAR(out[r] * 255.0, encode(linear) * 255.0, 1.0) << "channel " << r << " of " << code[0];
    }
  }
  cmsDeleteTransform(transform);
  cmsCloseProfile(srgb);
  cmsCloseProfile(p3);
}

TEST(DisplayReport, NamesTheDisplayItsPrimariesAndItsPeak) {
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({sample, "--display", "bt2100-pq", "--ldmax", "4000", "-o",
                                          (directory / "x.png").string(), "--report", "-"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto report = nlohmann::json::parse(run.out);
  EXPECT_EQ(report["display"], "bt2100-pq");
  EXPECT_EQ(report["encode"], "pq");
  EXPECT_EQ(report["Ldmax"], 4000.0);  // the preset's 1000 overruled
  EXPECT_EQ(report["Lda"], 101.5);     // the preset's, not Ldmax / 2
  EXPECT_EQ(report["bits"], 16);
  const std::vector<double> primaries = report["display_primaries"];
  EXPECT_EQ(primaries, (std::vector<double>{0.708, 0.292, 0.170, 0.797, 0.131, 0.046, 0.3127, 0.3290}));
}

TEST(DisplayCli, AnUnknownDisplayListsThePresets) {
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({sample, "--display", "crt", "-o", (directory / "x.png").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "wardtone: error: --display: expected srgb, display-p3, bt2100-pq, bt2100-hlg or bt2020-linear, not "
            "'crt'\n");
  EXPECT_TRUE(directory.entries().empty());
}

TEST(DisplayChromium, APqPngWithCicpOpensAndShows) {
  const auto chromium = testing::find_chromium();
  if (!chromium) GTEST_SKIP() << "no chromium (Debian package: chromium)";
  testing::TemporaryDirectory directory;
  const auto run = testing::run_wardtone({sample, "--display", "bt2100-pq", "-o", (directory / "x.png").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // The picture (384 x 256) on black: where it did not decode, the page stays black.
  testing::write_file(directory / "page.html",
                      "<!doctype html><html><body style='margin:0;background:#000'>"
                      "<img src='x.png' style='display:block' onerror=\"document.body.style.background='#f00'\">"
                      "</body></html>");
  const testing::ScreenshotResult shot =
      testing::chromium_screenshot(*chromium, directory / "page.html", directory / "shot.png", 400, 300);
  ASSERT_TRUE(shot.ok) << shot.log;
  const test::DecodedPng png = test::decode_png(directory / "shot.png");
  std::int64_t lit = 0, red = 0;
  for (std::uint32_t y = 0; y < 256; ++y)
    for (std::uint32_t x = 0; x < 384; ++x) {
      lit += png.sample(x, y, 0) + png.sample(x, y, 1) + png.sample(x, y, 2) > 30 ? 1 : 0;
      red += png.sample(x, y, 0) > 200 && png.sample(x, y, 1) < 50 ? 1 : 0;
    }
  EXPECT_EQ(red, 0) << "the image failed to load";
  EXPECT_GT(lit, 384 * 256 / 2);  // the room, not a black or broken image
  // Beyond the picture the page is still black.
  EXPECT_LT(png.sample(390, 280, 0) + png.sample(390, 280, 1) + png.sample(390, 280, 2), 10);
}

}  // namespace
}  // namespace wardtone
