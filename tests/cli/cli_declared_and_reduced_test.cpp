// SPDX-License-Identifier: MIT
// --view, --units, --crop, --downsample and --resize from the command line.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/picture_info.hpp"
#include "support/shared_data.hpp"

namespace wardtone {
namespace {

using testing::run_wardtone;
using testing::TemporaryDirectory;

const std::string sample = std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr";

nlohmann::json report_of(const std::vector<std::string>& options, const TemporaryDirectory& directory) {
  std::vector<std::string> arguments{sample, "-o", (directory / "out.png").string(), "--report", "-"};
  arguments.insert(arguments.end(), options.begin(), options.end());
  auto result = run_wardtone(arguments);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return result.exit_code == 0 ? nlohmann::json::parse(result.out) : nlohmann::json{};
}

TEST(CliReduction, TheReportGivesTheReducedSize) {
  TemporaryDirectory directory;
  const nlohmann::json whole = report_of({}, directory);
  const auto width = whole["width"].get<std::int64_t>(), height = whole["height"].get<std::int64_t>();
  const nlohmann::json third = report_of({"--downsample", "3"}, directory);
  // pfilt's round(side / 3).
  EXPECT_EQ(third["width"], (2 * width + 3) / 6);
  EXPECT_EQ(third["height"], (2 * height + 3) / 6);
  EXPECT_EQ(third["exposure"], whole["exposure"]);
  const nlohmann::json squeezed = report_of({"--resize", std::to_string(width / 2) + "x" + std::to_string(height)}, directory);
  EXPECT_EQ(squeezed["width"], width / 2);
  EXPECT_DOUBLE_EQ(squeezed["pixel_aspect"].get<double>(),
                   whole["pixel_aspect"].get<double>() * (static_cast<double>(width / 2) / static_cast<double>(width)));
  const nlohmann::json cropped = report_of({"--crop", "10,20,30,40"}, directory);
  EXPECT_EQ(cropped["width"], 30);
  EXPECT_EQ(cropped["height"], 40);
}

TEST(CliReduction, BadReductionsAreOneLineErrors) {
  TemporaryDirectory directory;
  const std::string out = (directory / "out.png").string();
  auto outside = run_wardtone({sample, "-o", out, "--crop", "0,0,100000,10"});
  EXPECT_EQ(outside.exit_code, 1);
  EXPECT_EQ(outside.err.rfind("wardtone: error: --crop: 0,0,100000,10 does not lie inside the", 0), 0u) << outside.err;
  auto both = run_wardtone({sample, "-o", out, "--downsample", "2", "--resize", "10x10"});
  EXPECT_EQ(both.exit_code, 2);
  auto malformed = run_wardtone({sample, "-o", out, "--resize", "10by10"});
  EXPECT_EQ(malformed.exit_code, 2);
  EXPECT_NE(malformed.err.find("--resize: expected WxH"), std::string::npos) << malformed.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliDeclared, ViewAndUnitsReachTheReport) {
  TemporaryDirectory directory;
  const nlohmann::json fisheye = report_of({"--view", "-vta -vh 180 -vv 180"}, directory);
  EXPECT_EQ(fisheye["view"], "-vta -vh 180 -vv 180");
  EXPECT_EQ(fisheye["view_type"], "angular fisheye");
  const nlohmann::json whole = report_of({}, directory);
  EXPECT_LT(fisheye["statistic_pixels"].get<std::int64_t>(), whole["statistic_pixels"].get<std::int64_t>());

  auto relative = run_wardtone({sample, "-o", (directory / "r.png").string(), "--units", "relative", "--report", "-"});
  ASSERT_EQ(relative.exit_code, 0) << relative.err;
  EXPECT_EQ(nlohmann::json::parse(relative.out)["units"], "relative");
  EXPECT_NE(relative.err.find("values are relative"), std::string::npos) << relative.err;
  // An explicit scale answers the warning, as for any relative file.
  auto scaled = run_wardtone({sample, "-o", (directory / "s.png").string(), "--units", "relative", "--scale", "1"});
  EXPECT_EQ(scaled.err.find("values are relative"), std::string::npos) << scaled.err;

  auto bad = run_wardtone({sample, "-o", (directory / "b.png").string(), "--view", "-vta -vh abc"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err, "wardtone: error: --view: -vh abc: not a number (within double range)\n");
  EXPECT_EQ(run_wardtone({sample, "-o", (directory / "u.png").string(), "--units", "metres"}).exit_code, 2);
}

// ku_sample230lx.hdr (SOURCES.md): a 1296 x 864 camera HDR without a VIEW
// line, black around its fisheye circle. The warning's own suggestion, taken
// as written, makes Lwa the circle's mean: all the light lies inside, so that
// mean is the whole frame's luminance over the circle's pixels alone.
TEST(CliDeclared, TheWarningsSuggestionMakesKuSamplesLwaTheCirclesMean) {
  const auto folder = testing::shared_data_dir();
  if (!folder) GTEST_SKIP() << "shared/data is not available";
  const std::string path = (*folder / "radiance_absolute" / "ku_sample230lx.hdr").string();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing";
  TemporaryDirectory directory;
  const std::string out = (directory / "out.png").string();

  auto undeclared = run_wardtone({path, "-o", out, "--report", "-"});
  ASSERT_EQ(undeclared.exit_code, 0) << undeclared.err;
  const nlohmann::json frame = nlohmann::json::parse(undeclared.out);
  ASSERT_EQ(frame["statistic_pixels"], 1296 * 864);
  std::smatch suggestion;
  const std::regex suggested(R"re(--crop (\d+),(\d+),(\d+),(\d+) --view "(-vta -vh 180 -vv 180)")re");
  ASSERT_TRUE(std::regex_search(undeclared.err, suggestion, suggested)) << undeclared.err;
  const std::int64_t side = std::stoll(suggestion[3]);
  ASSERT_EQ(std::stoll(suggestion[4]), side);

  auto declared = run_wardtone({path, "-o", out, "--report", "-", "--crop",
                                suggestion[1].str() + "," + suggestion[2].str() + "," + suggestion[3].str() + "," +
                                    suggestion[4].str(),
                                "--view", suggestion[5].str()});
  ASSERT_EQ(declared.exit_code, 0) << declared.err;
  EXPECT_EQ(declared.err.find("--view"), std::string::npos) << declared.err;
  const nlohmann::json circle = nlohmann::json::parse(declared.out);
  EXPECT_EQ(circle["width"], side);
  EXPECT_EQ(circle["view_type"], "angular fisheye");
  const std::int64_t inside = testing::inscribed_circle_pixels(side);
  EXPECT_EQ(circle["statistic_pixels"], inside);
  const double circle_mean = frame["Lwa"].get<double>() * (1296.0 * 864.0) / static_cast<double>(inside);
  EXPECT_NEAR(circle["Lwa"].get<double>(), circle_mean, 1e-4 * circle_mean);
  EXPECT_GT(circle["Lwa"].get<double>(), 2.5 * frame["Lwa"].get<double>());
}

}  // namespace
}  // namespace wardtone
