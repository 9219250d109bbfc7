// SPDX-License-Identifier: MIT
// `wardtone info FILE...` on generated pictures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/exr_fixture.hpp"
#include "support/radiance_fixture.hpp"

namespace wardtone {
namespace {

using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

// A grey 5 x 1 PFM (little endian): each pixel's luminance is its value
// whatever the primaries' weights, since they add up to 1.
std::string grey_pfm(const std::vector<float>& values) {
  std::string bytes = "Pf\n" + std::to_string(values.size()) + " 1\n-1.0\n";
  for (float value : values) {
    char raw[4];
    std::memcpy(raw, &value, 4);
    bytes.append(raw, 4);
  }
  return bytes;
}

// `wardtone info --json FILE`, which must succeed.
nlohmann::json info_json(const std::filesystem::path& path) {
  auto result = run_wardtone({"info", "--json", path.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return result.exit_code == 0 ? nlohmann::json::parse(result.out) : nlohmann::json::object();
}

TEST(CliInfo, JsonGivesTheHeaderAndTheStatistics) {
  TemporaryDirectory directory;
  const auto path = directory / "grey.pfm";
  write_file(path, grey_pfm({4.0f, 1.0f, 16.0f, 2.0f, 8.0f}));
  const nlohmann::json json = info_json(path);
  EXPECT_EQ(json["input"], path.string());
  EXPECT_EQ(json["format"], "pfm");
  EXPECT_EQ(json["width"], 5);
  EXPECT_EQ(json["height"], 1);
  EXPECT_EQ(json["units"], "relative");
  EXPECT_EQ(json["exposure"], 1.0);
  EXPECT_EQ(json["pixel_aspect"], 1.0);
  EXPECT_EQ(json["view"], "");
  EXPECT_EQ(json["layout"], nlohmann::json::array({"channel Y (grey), 32-bit float"}));
  EXPECT_EQ(json["statistic_pixels"], 5);
  EXPECT_NEAR(json["lum_min"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(json["lum_max"].get<double>(), 16.0, 1e-12);
  EXPECT_NEAR(json["lum_mean"].get<double>(), (1 + 2 + 4 + 8 + 16) / 5.0, 1e-12);
  EXPECT_NEAR(json["lum_logmean"].get<double>(), std::pow(1.0 * 2 * 4 * 8 * 16, 1.0 / 5.0), 1e-12);
  EXPECT_NEAR(json["lum_median"].get<double>(), 4.0, 1e-12);
  EXPECT_EQ(json["warnings"], nlohmann::json::array());
  for (const char* key : {"format_title", "to_absolute", "colorcorr", "primaries", "view_type", "view_degrees",
                          "data_window", "software", "frames_per_second", "positive_pixels", "invalid_pixels"})
    EXPECT_TRUE(json.contains(key)) << key;

  auto absolute = run_wardtone({"info", "--json", "--units", "absolute", path.string()});
  ASSERT_EQ(absolute.exit_code, 0) << absolute.err;
  EXPECT_EQ(nlohmann::json::parse(absolute.out)["units"], "absolute");
}

// More than half the pixels black, as around a fisheye photograph's image
// circle: the median is 0, which `info` reports (it failed there, asking
// the mean-value mapping to divide by it), and a relative picture gets no
// advice to calibrate.
TEST(CliInfo, AMedianOfZeroIsDescribed) {
  TemporaryDirectory directory;
  const auto path = directory / "dark.pfm";
  write_file(path, grey_pfm({0.0f, 0.0f, 0.0f, 3.0f, 5.0f}));
  const nlohmann::json json = info_json(path);
  EXPECT_EQ(json["lum_median"].get<double>(), 0.0);
  EXPECT_NEAR(json["lum_mean"].get<double>(), 8.0 / 5.0, 1e-12);
  EXPECT_EQ(json["warnings"], nlohmann::json::array());
}

TEST(CliInfo, ARadianceHeadersFactsAndTheImageCircle) {
  TemporaryDirectory directory;
  testing::FloatImage image(8, 8);
  for (float& value : image.rgb) value = 0.5f;
  testing::RadianceFileOptions file;
  file.header_lines = {"FORMAT=32-bit_rle_rgbe", "EXPOSURE=2", "PIXASPECT=1.5", "VIEW= -vta -vh 180 -vv 180"};
  const auto path = directory / "fisheye.hdr";
  const std::vector<std::uint8_t> bytes = testing::radiance_file(image, file);
  write_file(path, std::string(bytes.begin(), bytes.end()));
  auto result = run_wardtone({"info", "--json", path.string(), path.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto array = nlohmann::json::parse(result.out);
  ASSERT_TRUE(array.is_array());
  ASSERT_EQ(array.size(), 2u);
  const auto& json = array[0];
  EXPECT_EQ(json["format"], "radiance-rgbe");
  EXPECT_EQ(json["units"], "absolute");
  EXPECT_EQ(json["exposure"], 2.0);
  EXPECT_EQ(json["to_absolute"], nlohmann::json::array({89.5, 89.5, 89.5}));
  EXPECT_EQ(json["pixel_aspect"], 1.5);
  EXPECT_EQ(json["view"], "-vta -vh 180 -vv 180");
  EXPECT_EQ(json["view_type"], "angular fisheye");
  // Pixel centres within the circle inscribed in the 8 x 8 frame.
  std::int64_t circle = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) circle += (x + 0.5 - 4) * (x + 0.5 - 4) + (y + 0.5 - 4) * (y + 0.5 - 4) <= 16 ? 1 : 0;
  EXPECT_EQ(json["statistic_pixels"], circle);
  // 0.5 is mantissa 128, exponent 128 (128 x 2^-8), which Radiance decodes
  // as (128 + 0.5) x 2^-8; times 179 / EXPOSURE, whatever the weights: R = G = B.
  EXPECT_NEAR(json["lum_mean"].get<double>(), testing::reference_decode(128, 128) * 179.0 / 2.0, 1e-9);

  // --crop on the undeclared copy: the fisheye cannot be cropped, but a
  // declared view is the cropped picture's.
  auto refused = run_wardtone({"info", "--crop", "0,0,4,4", path.string()});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("wardtone: error: --crop: "), std::string::npos) << refused.err;
  auto cropped = run_wardtone({"info", "--crop", "0,0,4,4", "--view", "-vtv -vh 30 -vv 30", path.string()});
  ASSERT_EQ(cropped.exit_code, 0) << cropped.err;
  EXPECT_NE(cropped.out.find("  size: 4 x 4\n"), std::string::npos) << cropped.out;
  EXPECT_NE(cropped.out.find("  view: -vtv -vh 30 -vv 30 (perspective view, 30 x 30 degrees)\n"), std::string::npos)
      << cropped.out;
}

TEST(CliInfo, AnOpenExrFilesPartsAndChannelsAreListed) {
  // Two parts, listed as exrheader would: the second is the first with
  // colour, so it is the one read.
  testing::ExrPart depth;
  depth.name = "depth";
  depth.channels = {{"Z", Imf::FLOAT}};
  testing::ExrPart beauty;
  beauty.name = "beauty";
  beauty.data = Imath::Box2i(Imath::V2i(1, 1), Imath::V2i(6, 4));
  TemporaryDirectory directory;
  const auto path = directory / "parts.exr";
  const std::vector<std::uint8_t> bytes = testing::exr_file({depth, beauty});
  write_file(path, std::string(bytes.begin(), bytes.end()));
  auto result = run_wardtone({"info", "--json", path.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["format"], "openexr");
  EXPECT_EQ(json["width"], 8);
  EXPECT_EQ(json["height"], 6);
  EXPECT_EQ(json["data_window"], nlohmann::json::array({1, 1, 6, 4}));
  EXPECT_EQ(json["layout"], nlohmann::json::array({"part 0 \"depth\" (scanlineimage), data window (0,0)-(7,5): Z float",
                                                   "part 1 \"beauty\" (scanlineimage), data window (1,1)-(6,4): B half "
                                                   "(read) G half (read) R half (read); the part read"}));
  EXPECT_EQ(json["statistic_pixels"], 6 * 4);

  auto text = run_wardtone({"info", path.string()});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("  data window: 1,1 6 x 4\n  layout: part 0 \"depth\" (scanlineimage), data window "
                          "(0,0)-(7,5): Z float\n  layout: part 1 \"beauty\""),
            std::string::npos)
      << text.out;
  // A part without colour is named with what it holds.
  auto depth_only = run_wardtone({"info", "--part", "depth", path.string()});
  EXPECT_EQ(depth_only.exit_code, 1);
  EXPECT_EQ(depth_only.err, "wardtone: error: --part: part 0 \"depth\" of " + path.string() +
                                " has no colour channels (R, G, B, Y or RY/BY); its channels are Z\n");
}

TEST(CliInfo, AFileThatCannotBeReadIsAnErrorLineAndTheRestAreDescribed) {
  TemporaryDirectory directory;
  const auto good = directory / "grey.pfm";
  write_file(good, grey_pfm({1.0f, 2.0f}));
  const auto missing = (directory / "missing.hdr").string();
  auto result = run_wardtone({"info", missing, good.string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err.rfind("wardtone: error: " + missing + ": ", 0), 0u) << result.err;
  EXPECT_NE(result.out.find(good.string() + ":\n  format: pfm"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("  luminance max: 2 (relative)\n"), std::string::npos) << result.out;
  EXPECT_EQ(run_wardtone({"info"}).exit_code, 2);
  EXPECT_EQ(run_wardtone({"info", "--downsample", "2", "--resize", "1x1", good.string()}).exit_code, 2);
}

}  // namespace
}  // namespace wardtone
