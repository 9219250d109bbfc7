// SPDX-License-Identifier: MIT
// Where the viewer looks and what the display keeps, from the command line.
#include <fmt/format.h>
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

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

const std::string sample = std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr";

TEST(Perception, FixationAdaptsToTheFoveaAroundThePoint) {
  TemporaryDirectory directory;
  // The sample's VIEW is a 60 x 40 degree perspective: a 1 degree fovea at
  // the centre spans 192 / tan(30°) * tan(0.5°) = 2.9 px, about 27 pixels.
  // The chart's 10^4 cd/m² patch lies at x 158..185, y 44..103; its centre
  // target (10^4 + 2 dL) sits at 166..177 x 68..79.
  auto result = run_wardtone({sample, "-o", (directory / "a.png").string(), "--fixation", "162,56", "--report", "-"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["view_type"], "perspective");
  EXPECT_NEAR(report["Lwa"].get<double>(), 1e4, 1e4 * 0.005);  // RGBE keeps about 0.4 %
  EXPECT_GE(report["fovea_pixels"].get<int>(), 21);
  EXPECT_LE(report["fovea_pixels"].get<int>(), 37);
  EXPECT_EQ(report["statistic_pixels"], report["fovea_pixels"]);

  // Two points: each alone, and their union for the output.
  auto two = run_wardtone({sample, "-o", (directory / "b.png").string(), "--fixation", "162,56;60,56", "--report", "-"});
  ASSERT_EQ(two.exit_code, 0) << two.err;
  auto both = nlohmann::json::parse(two.out);
  ASSERT_EQ(both["fixation_Lwa"].size(), 2u);
  EXPECT_NEAR(both["fixation_Lwa"][0].get<double>(), 1e4, 1e4 * 0.005);
  EXPECT_NEAR(both["fixation_Lwa"][1].get<double>(), 1.0, 0.01);  // the 1 cd/m² patch
  double lwa = both["Lwa"].get<double>();
  EXPECT_GT(lwa, 1.0);
  EXPECT_LT(lwa, 1e4);

  auto wide = run_wardtone({sample, "-o", (directory / "c.png").string(), "--fixation", "162,56", "--fovea", "10",
                            "--report", "-"});
  ASSERT_EQ(wide.exit_code, 0);
  EXPECT_GT(nlohmann::json::parse(wide.out)["fovea_pixels"].get<int>(), 50 * 27);

  auto outside = run_wardtone({sample, "-o", (directory / "d.png").string(), "--fixation", "500,10"});
  EXPECT_EQ(outside.exit_code, 1);
  EXPECT_NE(outside.err.find("fixation point outside the picture"), std::string::npos) << outside.err;
  EXPECT_EQ(run_wardtone({sample, "-o", (directory / "e.png").string(), "--fixation", "1,2", "--region", "0,0,5,5"})
                .exit_code,
            2);
}

TEST(Perception, FieldOfViewOverridesAndDefaultsToPconds) {
  TemporaryDirectory directory;
  auto narrow = run_wardtone(
      {sample, "-o", (directory / "a.png").string(), "--fixation", "192,128", "--fov", "20", "--report", "-"});
  ASSERT_EQ(narrow.exit_code, 0) << narrow.err;
  auto report = nlohmann::json::parse(narrow.out);
  EXPECT_EQ(report["view_degrees"][0], 20.0);
  // 20 degrees over 384 px: f = 192 / tan(10°) = 1089 px, so a 1 degree
  // fovea is 2 f tan(0.5°) = 19 px across: pi 9.5² = 283 pixels.
  EXPECT_NEAR(report["fovea_pixels"].get<double>(), 283.0, 15.0);
}

TEST(Perception, FisheyeCornersTakeNoPartInTheStatistics) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << "../shared/data is absent";
  TemporaryDirectory directory;
  // evalglare's test picture: -vta 182, black outside the circle.
  auto result = run_wardtone({(*data / "radiance_absolute/evalglare_testimage.hdr").string(), "-o",
                              (directory / "a.png").string(), "--report", "-"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["view_type"], "angular fisheye");
  // 786² pixels, of which the inscribed circle holds about pi/4.
  double inside = report["statistic_pixels"].get<double>();
  EXPECT_NEAR(inside / (786.0 * 786.0), 3.14159265 / 4.0, 0.005);
  // The corners are black, so they add nothing to the sum: the mean over the
  // circle is the whole picture's mean scaled by the pixel counts. --fov
  // overrules the fisheye view, and with it the circle.
  auto whole = run_wardtone({(*data / "radiance_absolute/evalglare_testimage.hdr").string(), "-o",
                             (directory / "b.png").string(), "--fov", "90", "--report", "-"});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  auto whole_report = nlohmann::json::parse(whole.out);
  EXPECT_EQ(whole_report["statistic_pixels"], 786 * 786);
  EXPECT_NEAR(report["Lwa"].get<double>() * inside,
              whole_report["Lwa"].get<double>() * whole_report["statistic_pixels"].get<double>(),
              1e-3 * whole_report["Lwa"].get<double>() * 786.0 * 786.0);  // a few rim pixels outside are lit
  EXPECT_GT(report["Lwa"].get<double>(), 1.2 * whole_report["Lwa"].get<double>());
}

TEST(Perception, ExtraOutputsAreWrittenAndReported) {
  TemporaryDirectory directory;
  auto result = run_wardtone({sample, "-o", (directory / "room.png").string(), "--visibility",
                              (directory / "vis.png").string(), "--falsecolor", (directory / "fc.png").string(),
                              "--contours", "3", "--html", (directory / "room.html").string(), "--report", "-"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto report = nlohmann::json::parse(result.out);
  double sum = 0.0;
  for (const char* key : {"visib_visible_both", "visib_lost_clipped_high", "visib_lost_crushed_low",
                          "visib_lost_quantisation", "visib_shown_not_in_world", "visib_invisible_both"})
    sum += report[key].get<double>();
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // The sun patch and the window clip: some visible contrast is lost high.
  EXPECT_GT(report["visib_lost_clipped_high"].get<double>(), 0.001);
  auto map = test::decode_png(directory / "vis.png");
  EXPECT_EQ(map.width, 384u);
  EXPECT_GT(map.height, 256u);  // its colour legend below
  auto falsecolor = test::decode_png(directory / "fc.png");
  EXPECT_EQ(falsecolor.width, 384u);
  EXPECT_GT(falsecolor.height, 256u);  // the legend band below
  std::string page = read_file(directory / "room.html");
  EXPECT_NE(page.find("<svg"), std::string::npos);
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(page.find("logmean, Lwa = "), std::string::npos);
  EXPECT_EQ(directory.entries(), (std::vector<std::string>{"fc.png", "room.html", "room.png", "vis.png"}));
}

TEST(Perception, EveryFeatureRunsOnThePublicAbsolutePictures) {
  auto data = testing::shared_data_dir();
  if (!data) GTEST_SKIP() << "../shared/data is absent";
  for (const auto& entry : std::filesystem::directory_iterator(*data / "radiance_absolute")) {
    SCOPED_TRACE(entry.path().filename().string());
    TemporaryDirectory directory;
    auto result = run_wardtone({entry.path().string(), "-o", (directory / "out.png").string(), "--visibility",
                                (directory / "vis.png").string(), "--falsecolor", (directory / "fc.png").string(),
                                "--html", (directory / "page.html").string(), "--method", "ferwerda", "--report",
                                "-"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(directory.entries().size(), 4u);
    auto report = nlohmann::json::parse(result.out);
    EXPECT_GT(report["visib_pixels"].get<double>(), 0.0);
  }
}

TEST(Perception, MethodsAreNamedInTheReport) {
  TemporaryDirectory directory;
  for (const std::string method : {"ward", "mean", "ferwerda"}) {
    auto result = run_wardtone(
        {sample, "-o", (directory / (method + ".png")).string(), "--method", method, "--report", "-"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    auto report = nlohmann::json::parse(result.out);
    EXPECT_EQ(report["method"], method);
    if (method == "mean") {
      EXPECT_NEAR(report["n"].get<double>(), 1.0 / (2.0 * report["Lwa"].get<double>()), 1e-12);
    }
  }
  EXPECT_EQ(run_wardtone({sample, "-o", (directory / "x.png").string(), "--method", "reinhard"}).exit_code, 2);
}

}  // namespace
}  // namespace wardtone
