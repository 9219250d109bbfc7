// SPDX-License-Identifier: MIT
// The histogram operator, glare and fixation weighting from the command line
// (METHOD.md §10), and what they do to the shared daylit pictures.
#include <gtest/gtest.h>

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

// The shared daylit pictures (docs/METHOD.md §10.6 gives the figures): Ward's
// factor burns their windows out, the histogram keeps them.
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
    EXPECT_LT(histogram["clipped_fraction"].get<double>(), 0.02) << file;
    EXPECT_LT(histogram["clipped_fraction"].get<double>(), ward["clipped_fraction"].get<double>()) << file;
    EXPECT_LT(histogram["visib_shown_not_in_world"].get<double>(), 0.01) << file;
  }
}

}  // namespace
}  // namespace wardtone
