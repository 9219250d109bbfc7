// SPDX-License-Identifier: MIT
// The histogram operator, glare and fixation weighting from the command line
// (METHOD.md §10), and what they do to the shared daylit pictures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/png_decode.hpp"
#include "support/shared_data.hpp"

namespace wardtone {
namespace {

using testing::run_wardtone;
using testing::TemporaryDirectory;

const std::string sample = std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr";

nlohmann::json report_of(const std::vector<std::string>& arguments) {
  auto result = run_wardtone(arguments);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return nlohmann::json::parse(result.out);
}

TEST(CliHistogram, TheMethodItsCeilingAndDisplayRange) {
  TemporaryDirectory directory;
  const auto out = (directory / "h.png").string();
  auto report =
      report_of({sample, "-o", out, "--method", "histogram", "--ceiling", "linear", "--ldmin", "2", "--report", "-"});
  EXPECT_EQ(report["method"], "histogram");
  EXPECT_EQ(report["ceiling"], "linear");
  EXPECT_EQ(report["Ldmin"], 2.0);
  ASSERT_EQ(report["tone_curve"].size(), 101u);
  EXPECT_NEAR(report["tone_curve"][0][1].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(report["tone_curve"][100][1].get<double>(), 100.0, 1e-9);
  // The sample's VIEW is 60 x 40 degrees: 60 x 40 foveal cells.
  EXPECT_EQ(report["foveal_samples"], (nlohmann::json{60, 40}));
  auto human = report_of({sample, "-o", out, "--method", "histogram", "--report", "-"});
  EXPECT_EQ(human["ceiling"], "human");
  EXPECT_EQ(human["Ldmin"], 1.0);  // Ldmax / 100
  EXPECT_LT(human["clipped_fraction"].get<double>(),
            report_of({sample, "-o", out, "--report", "-"})["clipped_fraction"].get<double>());
}

TEST(CliHistogram, MistakesAreOneLineErrors) {
  TemporaryDirectory directory;
  const auto out = (directory / "h.png").string();
  auto expect_error = [&](const std::vector<std::string>& extra, int code, const std::string& text) {
    std::vector<std::string> arguments{sample, "-o", out};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, code) << result.err;
    EXPECT_NE(result.err.find("wardtone: error: " + text), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
  };
  expect_error({"--ceiling", "linear"}, 2, "--ceiling: applies to --method histogram only");
  expect_error({"--ldmin", "3"}, 2, "--ldmin: applies to --method histogram only");
  expect_error({"--method", "histogram", "--ldmin", "100"}, 1, "--ldmin: must lie below Ldmax");
  expect_error({"--fixation-weight", "0.5"}, 2, "--fixation-weight: weights the --fixation discs");
  expect_error({"--fixation", "10,10", "--fixation-weight", "1.5"}, 2, "--fixation-weight: a share must lie in 0 .. 1");
  expect_error({"--method", "histogram", "--glare", "--viewer", (directory / "v.html").string()}, 2,
               "--viewer: the page maps no veil");
  expect_error({"--acuity", "--viewer", (directory / "v.html").string()}, 2,
               "--viewer: the page maps no veil, no mesopic colour, no fixation weight and no loss of acuity; it "
               "cannot show --acuity");
  // A parallel view has no visual angles: the option that needs them is named.
  for (const char* option : {"--acuity", "--glare"})
    expect_error({option, "--view", "-vtl -vh 10 -vv 10"}, 1,
                 std::string(option) + ": a parallel view (-vtl) has no visual angles");
  expect_error({"--method", "histogram", "--view", "-vtl -vh 10 -vv 10"}, 1,
               "--method: a parallel view (-vtl) has no visual angles");
  expect_error({"--human", "--method", "ward"}, 2, "--human: is the histogram method's human mode");
  expect_error({"--human", "--ceiling", "linear"}, 2, "--human: uses the human ceiling");
}

TEST(CliHistogram, GlareReportsTheVeilAtTheFixationPoints) {
  TemporaryDirectory directory;
  auto report = report_of(
      {sample, "-o", (directory / "g.png").string(), "--glare", "--fixation", "60,56;162,56", "--report", "-"});
  EXPECT_EQ(report["method"], "ward");
  ASSERT_EQ(report["veil_fixation"].size(), 2u);
  EXPECT_GT(report["veil_fixation"][0].get<double>(), 0.0);
  EXPECT_GE(report["veil_max"].get<double>(), report["veil_fixation"][1].get<double>());
  auto plain = report_of({sample, "-o", (directory / "p.png").string(), "--fixation", "60,56;162,56", "--report", "-"});
  EXPECT_FALSE(plain.contains("veil_max"));
  // Looking at the 1 cd/m² patch beside the chart's bright ones, the veil
  // lifts the adaptation (0.92 of the patch plus its veil); on the
  // 10^4 cd/m² patch it lowers it, the patch giving more than it gets.
  ASSERT_EQ(report["fixation_Lwa"].size(), 2u);
  EXPECT_GT(report["fixation_Lwa"][0].get<double>(), plain["fixation_Lwa"][0].get<double>());
  EXPECT_LT(report["fixation_Lwa"][1].get<double>(), plain["fixation_Lwa"][1].get<double>());
}

TEST(CliHistogram, HumanIsTheHistogramWithGlareColourAndAcuityLoss) {
  TemporaryDirectory directory;
  const auto out = (directory / "h.png").string();
  auto human = report_of({sample, "-o", out, "--human", "--report", "-"});
  auto spelled = report_of({sample, "-o", (directory / "s.png").string(), "--method", "histogram", "--glare",
                            "--mesopic-colour", "--acuity", "--report", "-"});
  EXPECT_EQ(human["method"], "histogram");
  EXPECT_EQ(human["ceiling"], "human");
  EXPECT_TRUE(human.contains("veil_max"));
  // The sample's 60 x 40 degrees over 384 x 256 pixels.
  EXPECT_NEAR(human["acuity_pixels_per_degree"].get<double>(), 6.4, 1e-9);
  EXPECT_FALSE(report_of({sample, "-o", (directory / "p.png").string(), "--method", "histogram", "--report", "-"})
                   .contains("acuity_pixels_per_degree"));
  EXPECT_EQ(human["tone_curve"], spelled["tone_curve"]);
  EXPECT_EQ(test::picture_difference(test::decode_png(out), test::decode_png(directory / "s.png")), "");
}

// A flat-RGBE pixel of (r, g, b), as Radiance's setcolr stores it.
std::string rgbe(double r, double g, double b) {
  const double largest = std::max({r, g, b});
  int exponent = 0;
  const double scale = std::frexp(largest, &exponent) * 256.0 / largest;
  auto byte = [](double value) { return static_cast<char>(static_cast<unsigned char>(value)); };
  return {byte(r * scale), byte(g * scale), byte(b * scale), byte(exponent + 128)};
}

// 64 x 32 pixels over 64 x 32 degrees, one foveal cell each: luminance from
// 0.1 to 10^4 cd/m² left to right, even rows grey, odd rows a saturated
// red of the same luminance up to half of that. sRGB's primaries and white,
// so that the display's luminance is the file's (0.2126 R + 0.7152 G +
// 0.0722 B, to four places).
std::string grey_and_red_ramp() {
  std::string bytes =
      "#?RADIANCE\nVIEW= -vtv -vh 64 -vv 32\nPRIMARIES= 0.640 0.330 0.300 0.600 0.150 0.060 0.3127 0.3290\n"
      "FORMAT=32-bit_rle_rgbe\n\n-Y 32 +X 64\n";
  const double red = 0.212639 + 0.1 * 0.715169 + 0.05 * 0.072192;  // the red's luminance per unit of R
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const double luminance = 0.1 * std::pow(1e5, x / 63.0) / 179.0;
      const double reds = std::min(luminance, 5e3 / 179.0) / red;
      bytes += y % 2 == 0 ? rgbe(luminance, luminance, luminance) : rgbe(reds, 0.1 * reds, 0.05 * reds);
    }
  return bytes;
}

// Displayed luminance of pixel (x, y) of an 8-bit sRGB PNG, 0..1 of the peak.
double shown_luminance(const test::DecodedPng& png, int x, int y) {
  auto linear = [](double code) {
    const double v = code / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(png.width) + static_cast<std::size_t>(x)) * 3;
  return 0.2126 * linear(png.samples[i]) + 0.7152 * linear(png.samples[i + 1]) + 0.0722 * linear(png.samples[i + 2]);
}

// The curve keeps every luminance within the display; its default clip
// keeps it for saturated colours too, where the channel clip darkened them.
TEST(CliHistogram, SaturatedColoursKeepTheirLuminanceAndHue) {
  TemporaryDirectory directory;
  const auto input = directory / "ramp.hdr";
  testing::write_file(input, grey_and_red_ramp());
  const auto desaturated = (directory / "d.png").string(), channel = (directory / "c.png").string();
  auto report = report_of({input.string(), "-o", desaturated, "--method", "histogram", "--report", "-"});
  auto clamped =
      report_of({input.string(), "-o", channel, "--method", "histogram", "--clip", "channel", "--report", "-"});
  EXPECT_EQ(report["clip"], "desaturate");
  EXPECT_EQ(report["method_factors"]["compressed"], 1.0);
  // The bright reds push their red channel past 1 under the curve; every
  // one of them is desaturated instead, and none is clipped, for none has
  // a luminance above the peak. Only the brightest greys, at the curve's
  // top, may round a hair above it in either clip.
  EXPECT_GT(clamped["clipped_pixels"].get<int>(), 200);
  EXPECT_LE(report["clipped_pixels"].get<int>(), 16);
  EXPECT_EQ(report["desaturated_pixels"].get<int>(),
            clamped["clipped_pixels"].get<int>() - report["clipped_pixels"].get<int>());
  EXPECT_FALSE(clamped.contains("desaturated_fraction"));
  // Ward's method keeps its own clip.
  EXPECT_EQ(report_of({input.string(), "-o", (directory / "w.png").string(), "--report", "-"})["clip"], "channel");

  const test::DecodedPng shown = test::decode_png(desaturated), dark = test::decode_png(channel);
  int brighter_red = 0;
  for (int x = 0; x < 64; ++x) {
    // Grey and red of one world luminance: one display luminance, within
    // the codes' steps and RGBE's 8-bit mantissas (about 1 %).
    // (From column 60 on the red stays at 5000 cd/m².)
    const double grey = shown_luminance(shown, x, 0), red = shown_luminance(shown, x, 1);
    if (x < 60) {
      EXPECT_NEAR(red, grey, 0.012 * grey + 0.002) << "column " << x;
    }
    const std::size_t i = (static_cast<std::size_t>(64) + static_cast<std::size_t>(x)) * 3;
    EXPECT_GE(shown.samples[i], shown.samples[i + 1]) << "column " << x;  // still red: R >= G >= B
    EXPECT_GE(shown.samples[i + 1], shown.samples[i + 2]) << "column " << x;
    if (red > shown_luminance(dark, x, 1) + 0.01) ++brighter_red;
  }
  // Where the channel clip cut the red, the desaturated red is brighter.
  EXPECT_GT(brighter_red, 5);
}

// The shared daylit pictures (docs/METHOD.md §10.6 gives the figures): Ward's
// factor burns their windows out, the histogram keeps them.
TEST(CliHistogram, AnHdrOutputCountsClippingAsTheDisplayWould) {
  // The float writer's own count and the display mapper's (which the
  // visibility map makes the pass use) agree under desaturate.
  TemporaryDirectory out;
  const std::vector<std::string> plain{sample, "-o", (out / "a.exr").string(), "--method", "histogram", "--report", "-"};
  std::vector<std::string> with_map = plain;
  with_map.insert(with_map.end(), {"--visibility", (out / "v.png").string()});
  const auto alone = report_of(plain), mapped = report_of(with_map);
  EXPECT_EQ(alone.at("clip"), "desaturate");
  EXPECT_EQ(alone.at("clipped_pixels"), mapped.at("clipped_pixels"));
  EXPECT_LT(alone.at("clipped_pixels").get<double>(), alone.at("desaturated_pixels").get<double>());
}

TEST(CliHistogram, SharedDaylitPicturesKeepTheirWindows) {
  const auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << "no shared test data";
  TemporaryDirectory directory;
  for (const char* file : {"radiance_absolute/evalglare_testimage.hdr", "radiance_absolute/ku_sample230lx.hdr"}) {
    const auto path = (*data / file).string();
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path;
    const auto out = (directory / "o.png").string();
    auto ward = report_of({path, "-o", out, "--report", "-", "--visibility", (directory / "v.png").string()});
    auto histogram = report_of(
        {path, "-o", out, "--method", "histogram", "--report", "-", "--visibility", (directory / "v.png").string()});
    EXPECT_LT(histogram["clipped_fraction"].get<double>(), ward["clipped_fraction"].get<double>()) << file;
  }
}

// The measure: under 2 % clipped and no more than 1 % shown though
// invisible in the world, with the human ceiling, plain and with --human.
// Tree.exr's plain run showed 1.77 % with pcond's ceiling alone (dark
// shadows inside sunlit cells, docs/METHOD.md §10.6); the ceiling at the
// cells the pixels lie in brings it to 0.38 %.
TEST(CliHistogram, SharedDaylitPicturesClipUnderTwoPercent) {
  const auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << "no shared test data";
  TemporaryDirectory directory;
  for (const char* file :
       {"radiance_absolute/evalglare_testimage.hdr", "logluv_tiff/off_luv32.tif", "exr/Tree.exr",
        "radiance_absolute/render_trans2_win.hdr", "radiance_absolute/ku_sample230lx.hdr",
        "radiance_absolute/hdrgen_d700_sunset_fisheye.hdr"}) {
    const auto path = (*data / file).string();
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path;
    for (const bool human : {false, true}) {
      std::vector<std::string> arguments{path, "-o", (directory / "o.png").string(), "--method", "histogram",
                                         "--report", "-", "--visibility", (directory / "v.png").string()};
      if (human) arguments.emplace_back("--human");
      auto report = report_of(arguments);
      SCOPED_TRACE(std::string(file) + (human ? " --human" : ""));
      EXPECT_EQ(report["ceiling"], "human");
      EXPECT_LT(report["clipped_fraction"].get<double>(), 0.02);
      EXPECT_LT(report["visib_shown_not_in_world"].get<double>(), 0.01);
    }
  }
}

}  // namespace
}  // namespace wardtone
