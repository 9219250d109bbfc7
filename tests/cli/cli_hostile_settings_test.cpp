// SPDX-License-Identifier: MIT
// Hostile settings from the command line (issue #18, class 6): each gives
// the normal error with its exit status, or converts with finite numbers in
// the report, never exit 0 with a meaningless picture.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "support/command.hpp"
#include "support/picture_bytes.hpp"

namespace wardtone {
namespace {

using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

class HostileSettings : public ::testing::Test {
 protected:
  TemporaryDirectory directory;
  std::string path(const std::string& name) const { return (directory / name).string(); }
  std::string picture(const std::string& name, const std::string& bytes) {
    write_file(directory / name, bytes);
    return path(name);
  }
  // A 6 x 4 Radiance picture of 0.5 x 179 cd/m².
  std::string radiance() { return picture("grey.hdr", testing::grey_radiance(6, 4, 128, 128)); }
  testing::CommandResult run(const std::string& input, std::vector<std::string> extra) {
    std::vector<std::string> arguments{input, "-o", path("out.png")};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return run_wardtone(arguments);
  }
};

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// --- 1. region and calibration arithmetic ---

TEST_F(HostileSettings, RegionsNearInt64MaxAreOutsideThePicture) {
  const std::string input = radiance();
  for (const std::string region :
       {"9223372036854775807,0,1,1", "0,9223372036854775807,1,1", "1,0,9223372036854775807,1",
        "0,1,1,9223372036854775807"}) {
    auto result = run(input, {"--region", region});
    EXPECT_EQ(result.exit_code, 1) << region << ": " << result.err;
    EXPECT_TRUE(contains(result.err, "does not lie inside the 6x4 picture")) << result.err;
    auto calibrated = run(input, {"--calibrate", region + "=100"});
    EXPECT_EQ(calibrated.exit_code, 1) << region << ": " << calibrated.err;
    EXPECT_TRUE(contains(calibrated.err, "--calibrate " + region)) << calibrated.err;
    EXPECT_TRUE(contains(calibrated.err, "does not lie inside the 6x4 picture")) << calibrated.err;
  }
}

// --- 2. sums and factors out of range ---

TEST_F(HostileSettings, AScaleThatOverflowsIsRefusedNamingScale) {
  // Finite 1e38 pixels times 4e269: the mean was infinite, the PNG black, exit 0.
  const std::string input = picture("huge.pfm", testing::grey_pfm(std::vector<float>(16, 1e38f), 4, 4));
  auto result = run(input, {"--scale", "4e269"});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(contains(result.err, "wardtone: error: --scale: ")) << result.err;
  EXPECT_FALSE(std::filesystem::exists(directory / "out.png"));
  for (const std::string adapt : {"median", "logmean"}) {
    auto other = run(input, {"--scale", "4e269", "--adapt", adapt});
    EXPECT_EQ(other.exit_code, 1) << adapt << ": " << other.err;
    EXPECT_TRUE(contains(other.err, "--scale")) << other.err;
  }
}

TEST_F(HostileSettings, TheMedianOfLuminancesBeyondFloatRangeIsTheirs) {
  // (150 + 0.5) 2^119 x 179 = 1.79e40 cd/m² a pixel; the median said FLT_MAX.
  const std::string input = picture("bright.hdr", testing::grey_radiance(3, 3, 150, 255));
  auto result = run(input, {"--adapt", "median", "--report", "-"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto report = nlohmann::json::parse(result.out);
  ASSERT_TRUE(report["lum_median"].is_number()) << report.dump();
  const double mean = report["lum_mean"].get<double>();
  EXPECT_GT(mean, 1e40);
  EXPECT_NEAR(report["lum_median"].get<double>() / mean, 1.0, 1.0 / 16000.0);
  EXPECT_NEAR(report["Lwa"].get<double>() / mean, 1.0, 1.0 / 16000.0);
  EXPECT_TRUE(report["n"].is_number() && report["n"].get<double>() > 0.0);
}

TEST_F(HostileSettings, OptionsThatWouldMakeTheMappingMeaninglessAreUsageErrors) {
  const std::string input = radiance();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--ldmax", "1e-320"}, "--ldmax"},  // a denormal: n = inf
      {{"--ldmax", "1e-7"}, "--ldmax"},
      {{"--ldmax", "2e9"}, "--ldmax"},
      {{"--lda", "1e-320"}, "--lda"},
      {{"--lda", "1e10"}, "--lda"},
      {{"--scale", "1e-320"}, "--scale"},
      {{"--calibrate", "0,0,1,1=1e308"}, "--calibrate"},  // was a black picture, exit 0
      {{"--calibrate", "0,0,1,1=1e-320"}, "--calibrate"},
      {{"--adapt", "1e300"}, "--adapt"},
      {{"--fovea", "720"}, "--fovea"},
      {{"--fovea", "180.01"}, "--fovea"},
      {{"--exclude-above", "4.9e-324"}, "--exclude-above"},
  };
  for (const auto& [options, option] : cases) {
    auto result = run(input, options);
    EXPECT_EQ(result.exit_code, 2) << options.front() << " " << options.back() << ": " << result.err;
    EXPECT_TRUE(contains(result.err, "wardtone: error: " + option + ": ")) << result.err;
  }
  // The ends of the ranges convert.
  const std::vector<std::vector<std::string>> edges{{"--ldmax", "1e-6", "--lda", "1e9"},
                                                    {"--ldmax", "1e9"},
                                                    {"--fovea", "180", "--fixation", "2,2"},
                                                    {"--adapt", "1e288"}};
  for (const std::vector<std::string>& options : edges) {
    auto result = run(input, options);
    EXPECT_EQ(result.exit_code, 0) << options.front() << " " << options.back() << ": " << result.err;
  }
}

TEST_F(HostileSettings, CalibrationToAHugeLuminanceWithTheHtmlPageIsRefused) {
  auto result = run(radiance(), {"--calibrate", "0,0,1,1=1e308", "--html", path("page.html")});
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_TRUE(contains(result.err, "--calibrate")) << result.err;
  EXPECT_FALSE(contains(result.err, "--range")) << result.err;
}

// --- 3. VIEW values ---

TEST_F(HostileSettings, UnusableViewValuesAreWarnedAboutAndNeverNull) {
  for (const std::string view : {"-vtv -vh nan -vv 30", "-vtv -vh 1e308 -vv 30", "-vtv -vh 30 -vv 30 -vs 1e300",
                                 "-vtv -vh -20 -vv inf"}) {
    const std::string input =
        picture("view.hdr", testing::flat_radiance(6, 4, std::string(4, '\x80'), "VIEW= " + view + "\n"));
    auto result = run(input, {"--fixation", "2,2", "--report", "-"});
    ASSERT_EQ(result.exit_code, 0) << view << ": " << result.err;
    EXPECT_TRUE(contains(result.err, "wardtone: warning: ")) << result.err;
    EXPECT_TRUE(contains(result.err, "VIEW -v")) << result.err;
    const auto report = nlohmann::json::parse(result.out);
    ASSERT_EQ(report["view_degrees"].size(), 2u);
    EXPECT_TRUE(report["view_degrees"][0].is_number()) << view << ": " << report["view_degrees"].dump();
    EXPECT_TRUE(report["view_degrees"][1].is_number()) << view << ": " << report["view_degrees"].dump();
    EXPECT_TRUE(report["Lwa"].is_number());
    bool warned = false;
    for (const auto& warning : report["warnings"]) warned = warned || contains(warning.get<std::string>(), "VIEW -v");
    EXPECT_TRUE(warned) << report["warnings"].dump();
  }
}

// --- 4. fixation points ---

TEST_F(HostileSettings, FixationPointsAreCheckedAgainstThePicture) {
  const std::string input = radiance();
  // The top-left corner of pixel 0,0 is on the picture (was "no pixel").
  auto corner = run(input, {"--fixation", "-0.5,-0.5", "--report", "-"});
  ASSERT_EQ(corner.exit_code, 0) << corner.err;
  EXPECT_GT(nlohmann::json::parse(corner.out)["fovea_pixels"].get<int>(), 0);
  // Off the left or top edge: known without the picture.
  for (const std::string point : {"-0.51,0", "0,-1", "-1e300,2"}) {
    auto result = run(input, {"--fixation", "1,1;" + point});
    EXPECT_EQ(result.exit_code, 2) << point << ": " << result.err;
    EXPECT_TRUE(contains(result.err, "--fixation: " + point + " lies off the picture")) << result.err;
  }
  // Off the right or bottom edge: known once the picture is open.
  for (const std::string point : {"5.5,0", "0,3.5", "1e300,1"}) {
    auto result = run(input, {"--fixation", point});
    EXPECT_EQ(result.exit_code, 1) << point << ": " << result.err;
    EXPECT_TRUE(contains(result.err, "fixation point outside the picture")) << result.err;
    EXPECT_TRUE(contains(result.err, "6x4 picture lies in [-0.5, 5.5) x [-0.5, 3.5)")) << result.err;
  }
}

TEST_F(HostileSettings, AtMostSixtyFourFixationPoints) {
  const std::string input = radiance();
  std::string points;
  for (int i = 0; i < 64; ++i) points += fmt::format("{}{},{}", i == 0 ? "" : ";", i % 6, (i / 6) % 4);
  auto many = run(input, {"--fixation", points});
  EXPECT_EQ(many.exit_code, 0) << many.err;
  auto too_many = run(input, {"--fixation", points + ";1,1"});
  EXPECT_EQ(too_many.exit_code, 2) << too_many.err;
  EXPECT_TRUE(contains(too_many.err, "--fixation: 65 points; at most 64")) << too_many.err;
}

// --- 6. an explicit --scale 1 ---

// Needs ToneMapSettings::scale to say whether --scale was given
// (std::optional<double>); until then an explicit --scale 1 looks like none.
TEST_F(HostileSettings, AnExplicitScaleOfOneSilencesTheRelativeUnitsWarning) {
  const std::string input = picture("relative.pfm", testing::grey_pfm(std::vector<float>(4, 0.5f), 2, 2));
  auto unscaled = run(input, {});
  ASSERT_EQ(unscaled.exit_code, 0) << unscaled.err;
  EXPECT_TRUE(contains(unscaled.err, "give --scale K")) << unscaled.err;
  auto scaled = run(input, {"--scale", "1"});
  ASSERT_EQ(scaled.exit_code, 0) << scaled.err;
  EXPECT_FALSE(contains(scaled.err, "give --scale K")) << scaled.err;
}

}  // namespace
}  // namespace wardtone
