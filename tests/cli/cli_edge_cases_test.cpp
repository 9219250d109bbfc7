// SPDX-License-Identifier: MIT
// The edge cases the README defines, as the command line meets them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/picture_bytes.hpp"
#include "support/png_decode.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::flat_radiance;
using testing::write_file;

const std::string grey_pixel{'\x80', '\x80', '\x80', '\x81'};


class EdgeCases : public ::testing::Test {
 protected:
  TemporaryDirectory directory;
  std::string path(const std::string& name) const { return (directory / name).string(); }
  nlohmann::json convert(const std::string& name, const std::string& bytes, std::vector<std::string> extra = {},
                         int expected_exit = 0, std::string* err = nullptr) {
    write_file(directory / name, bytes);
    std::vector<std::string> arguments{path(name), "-o", path(name + ".png"), "--report", "-"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, expected_exit) << name << ": " << result.err;
    if (err) *err = result.err;
    return expected_exit == 0 ? nlohmann::json::parse(result.out) : nlohmann::json{};
  }
};

TEST_F(EdgeCases, TinyAndThinPicturesConvert) {
  for (auto [width, height] : std::vector<std::pair<int, int>>{{1, 1}, {1, 9}, {9, 1}, {7, 3}}) {
    std::string name = fmt::format("p{}x{}.hdr", width, height);
    auto report = convert(name, flat_radiance(width, height, grey_pixel));
    EXPECT_EQ(report["width"], width);
    EXPECT_EQ(report["height"], height);
    auto png = test::decode_png(directory / (name + ".png"));
    EXPECT_EQ(png.width, static_cast<std::uint32_t>(width));
    EXPECT_EQ(png.height, static_cast<std::uint32_t>(height));
  }
}

TEST_F(EdgeCases, RadianceWiderThanRleAllows) {
  // Above 32767 pixels new RLE cannot be used: lines are flat.
  auto report = convert("wide.hdr", flat_radiance(40000, 1, grey_pixel));
  EXPECT_EQ(report["width"], 40000);
  EXPECT_NEAR(report["lum_mean"].get<double>(), 179.0 * 128.5 / 128.0, 1e-9);
}

TEST_F(EdgeCases, AnAllZeroPictureIsBlackWithAWarning) {
  std::string err;
  auto report = convert("black.hdr", flat_radiance(4, 4, std::string(4, '\0')), {}, 0, &err);
  EXPECT_EQ(report["Lwa"], 0.0);
  EXPECT_NE(err.find("the picture is black"), std::string::npos) << err;
  auto png = test::decode_png(directory / "black.hdr.png");
  for (auto sample : png.samples) EXPECT_EQ(sample, 0);
}

TEST_F(EdgeCases, NonFiniteNegativeAndDenormalValues) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float denormal = std::numeric_limits<float>::denorm_min();
  std::string err;
  // Pf rows are stored bottom to top: the first three values are the bottom row.
  auto report = convert("odd.pfm", testing::grey_pfm({nan, inf, -inf, -2.0f, denormal, 10.0f}, 3, 2), {"--scale", "1"}, 0, &err);
  EXPECT_EQ(report["invalid_pixels"], 4);   // NaN, +Inf, -Inf, -2
  EXPECT_EQ(report["statistic_pixels"], 2);  // the denormal and 10
  EXPECT_NEAR(report["lum_mean"].get<double>(), 5.0, 1e-9);
  EXPECT_NE(err.find("4 pixels have a non-finite or negative luminance"), std::string::npos) << err;
  // On the display: NaN and negatives black, +Inf full scale.
  auto png = test::decode_png(directory / "odd.pfm.png");
  ASSERT_EQ(png.samples.size(), 18u);
  EXPECT_EQ(png.samples[9 + 0], 0);    // NaN (bottom row, first pixel)
  EXPECT_EQ(png.samples[9 + 3], 255);  // +Inf
  EXPECT_EQ(png.samples[9 + 6], 0);    // -Inf
  EXPECT_EQ(png.samples[0], 0);        // -2
  EXPECT_EQ(png.samples[3], 0);        // the denormal
}

TEST_F(EdgeCases, BadExposureIsAnError) {
  for (const std::string exposure : {"0", "-1", "nan"}) {
    std::string err;
    convert("exposure.hdr", flat_radiance(2, 2, grey_pixel, "EXPOSURE=" + exposure + "\n"), {}, 1, &err);
    EXPECT_NE(err.find("EXPOSURE"), std::string::npos) << exposure << ": " << err;
  }
}

TEST_F(EdgeCases, UnusablePrimariesWarnAndUseTheDefaults) {
  std::string err;
  auto report = convert("primaries.hdr", flat_radiance(2, 2, grey_pixel, "PRIMARIES=0 0 0 0 0 0 0 0\n"), {}, 0, &err);
  EXPECT_NE(err.find("PRIMARIES"), std::string::npos) << err;
  EXPECT_EQ(report["primaries"][0], 0.64);
}

TEST_F(EdgeCases, EveryPixelExcludedIsAnErrorWithAHint) {
  std::string err;
  convert("bright.hdr", flat_radiance(3, 3, grey_pixel), {"--exclude-above", "10"}, 1, &err);
  EXPECT_NE(err.find("every one of the 9 pixels"), std::string::npos) << err;
  EXPECT_NE(err.find("raise the threshold"), std::string::npos) << err;
}

}  // namespace
}  // namespace wardtone
