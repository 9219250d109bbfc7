// SPDX-License-Identifier: MIT
// The command line as a user meets it: exit codes, messages, files left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "wardtone/core/ward.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

std::string pixel(int r, int g, int b, int e) {
  return {static_cast<char>(r), static_cast<char>(g), static_cast<char>(b), static_cast<char>(e)};
}

// A 3x2 flat RGBE picture (RLE needs a width of 8 or more) of grey pixels
// whose values are exact: (m + 0.5) * 2^(e - 136).
const std::vector<double> golden_values{128.5 / 128.0, 64.5 / 128.0, 200.5 / 64.0, 0.0, 128.5 / 2.0, 255.5 / 65536.0};
std::string golden_picture() {
  return "#?RADIANCE\nSOFTWARE=hand-written test\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n" + pixel(128, 128, 128, 129) +
         pixel(64, 64, 64, 129) + pixel(200, 200, 200, 130) + pixel(0, 0, 0, 0) + pixel(128, 128, 128, 135) +
         pixel(255, 255, 255, 120);
}

class CommandLine : public ::testing::Test {
 protected:
  TemporaryDirectory directory;
  std::string path(const std::string& name) const { return (directory / name).string(); }
  std::string write_picture(const std::string& name, const std::string& bytes) const {
    write_file(directory / name, bytes);
    return path(name);
  }
};

TEST_F(CommandLine, GoldenRunReportsExactStatistics) {
  std::string input = write_picture("golden.hdr", golden_picture());
  auto result = run_wardtone({input, "-o", path("golden.png"), "--report", path("golden.json")});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  auto report = nlohmann::json::parse(read_file(directory / "golden.json"));

  // Neutral pixels: L = 179 * value, since the luminance weights sum to 1.
  std::vector<double> luminance;
  for (double value : golden_values) luminance.push_back(179.0 * value);
  double mean = std::accumulate(luminance.begin(), luminance.end(), 0.0) / 6.0;
  double log_sum = 0.0;
  for (double l : luminance)
    if (l > 0.0) log_sum += std::log(l);
  double logmean = std::exp(log_sum / 5.0);

  EXPECT_EQ(report["input"], input);
  EXPECT_EQ(report["width"], 3);
  EXPECT_EQ(report["height"], 2);
  EXPECT_EQ(report["format"], "radiance-rgbe");
  EXPECT_EQ(report["units"], "absolute");
  EXPECT_EQ(report["exposure"], 1.0);
  EXPECT_EQ(report["adapt"], "mean");
  EXPECT_NEAR(report["lum_mean"].get<double>(), mean, 1e-9 * mean);
  EXPECT_NEAR(report["lum_logmean"].get<double>(), logmean, 1e-9 * logmean);
  EXPECT_EQ(report["lum_min"], 0.0);
  EXPECT_NEAR(report["lum_max"].get<double>(), 179.0 * 64.25, 1e-9);
  EXPECT_NEAR(report["Lwa"].get<double>(), mean, 1e-9 * mean);
  EXPECT_EQ(report["Ldmax"], 100.0);
  EXPECT_EQ(report["Lda"], 50.0);
  EXPECT_NEAR(report["m"].get<double>(), ward_multiplier(mean, 50.0), 1e-12);
  EXPECT_NEAR(report["n"].get<double>(), ward_multiplier(mean, 50.0) / 100.0, 1e-14);
  // n * L > 1 only for the 11,500 cd/m² pixel.
  EXPECT_NEAR(report["clipped_fraction"].get<double>(), 1.0 / 6.0, 1e-15);
  EXPECT_EQ(report["excluded_pixels"], 0);
  EXPECT_TRUE(report["warnings"].empty());
  EXPECT_GE(report["seconds"].get<double>(), 0.0);
  EXPECT_EQ(read_file(directory / "golden.png").substr(0, 8), "\x89PNG\r\n\x1a\n");
}

TEST_F(CommandLine, ExclusionAndRegionShowInTheReport) {
  std::string input = write_picture("golden.hdr", golden_picture());
  auto result = run_wardtone({input, "-o", path("out.png"), "--exclude-above", "10000", "--adapt", "median",
                              "--region", "0,0,3,2", "--report", "-"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["excluded_pixels"], 1);
  EXPECT_EQ(report["statistic_pixels"], 5);
  EXPECT_EQ(report["adapt"], "median");
  // Five pixels left: 0, 0.698, 90.2, 179.7, 560.8; the median is 90.2 (float-rounded).
  EXPECT_NEAR(report["Lwa"].get<double>(), 179.0 * 64.5 / 128.0, 1e-4);
  EXPECT_EQ(report["region"], nlohmann::json::array({0, 0, 3, 2}));
}

TEST_F(CommandLine, ReadsStandardInputAndWritesStandardOutput) {
  std::string input = write_picture("golden.hdr", golden_picture());
  auto result = run_wardtone({"-", "-o", "-"}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  ASSERT_GT(result.out.size(), 33u);
  EXPECT_EQ(result.out.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(result.out.substr(12, 4), "IHDR");
  EXPECT_EQ(result.out.substr(16, 8), std::string("\0\0\0\3\0\0\0\2", 8));
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"golden.hdr"});
}

TEST_F(CommandLine, HelpAndVersion) {
  auto help = run_wardtone({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Examples:"), std::string::npos);
  EXPECT_NE(help.out.find("--exclude-above"), std::string::npos);
  auto version = run_wardtone({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out, "wardtone 1.0.0\n");
}

TEST_F(CommandLine, UsageErrorsExitWithTwo) {
  std::string input = write_picture("golden.hdr", golden_picture());
  const std::vector<std::vector<std::string>> cases{
      {input},
      {input, "-o", path("x.png"), "--bits", "12"},
      {input, "-o", path("x.png"), "--adapt", "brightest"},
      {input, "-o", path("x.png"), "--adapt", "-3"},
      {input, "-o", path("x.png"), "--region", "1,2,3"},
      {input, "-o", path("x.png"), "--encode", "gamma=0"},
      {input, "-o", path("x.png"), "--ldmax", "0"},
      {input, "-o", path("x.png"), "--clip", "soft"},
      {input, "-o", path("x.png"), "--no-such-option"},
      {input, "-o", "-", "--report", "-"},
  };
  for (const auto& arguments : cases) {
    auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments.back() << ": " << result.err;
    EXPECT_EQ(result.err.rfind("wardtone: error: ", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  }
  EXPECT_EQ(directory.entries(), std::vector<std::string>{"golden.hdr"});
}

TEST_F(CommandLine, RefusesToOverwriteTheInputByAnyName) {
  std::string input = write_picture("golden.hdr", golden_picture());
  std::filesystem::create_hard_link(input, directory / "hard.hdr");
  std::filesystem::create_symlink(input, directory / "soft.hdr");
  for (const std::string& output : {input, path("hard.hdr"), path("soft.hdr")}) {
    auto result = run_wardtone({input, "-o", output});
    EXPECT_EQ(result.exit_code, 2) << output;
    EXPECT_NE(result.err.find("is the input picture"), std::string::npos) << result.err;
  }
  EXPECT_EQ(read_file(input), golden_picture());
}

struct BadInput {
  std::string name;
  std::string bytes;
  std::string message;  // part of the one-line error
};

std::string new_rle_header(int width) { return "#?RADIANCE\n\n-Y 1 +X " + std::to_string(width) + "\n"; }

TEST_F(CommandLine, BadInputsFailCleanlyWithOneLine) {
  const std::string header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n";
  const std::vector<BadInput> cases{
      {"truncated_header.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n", "truncated"},
      {"truncated_pixels.hdr", golden_picture().substr(0, golden_picture().size() - 5), "truncated"},
      {"bad_signature.hdr", "#?PNGISH\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 1\n" + pixel(1, 2, 3, 128), "signature"},
      {"unknown_format.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_cmyk\n\n-Y 1 +X 1\n" + pixel(1, 2, 3, 128), "FORMAT"},
      {"bad_resolution.hdr", header + "-Y 2 *X 3\n" + std::string(24, '\x01'), "resolution"},
      {"negative_resolution.hdr", header + "-Y -2 +X 3\n" + std::string(24, '\x01'), "resolution"},
      {"too_many_pixels.hdr", header + "-Y 40000 +X 40000\n" + pixel(1, 1, 1, 128), "40000"},
      {"run_past_line.hdr", new_rle_header(8) + "\x02\x02" + std::string("\x00\x08", 2) + "\x85\x10\x85\x10", "run"},
  };
  for (const auto& bad : cases) {
    SCOPED_TRACE(bad.name);
    std::string input = write_picture(bad.name, bad.bytes);
    write_file(directory / "existing.png", "previous output");
    auto result = run_wardtone({input, "-o", path("existing.png"), "--report", path("report.json")});
    EXPECT_EQ(result.exit_code, 1);
    EXPECT_EQ(result.err.rfind("wardtone: error: " + input + ": ", 0), 0u) << result.err;
    EXPECT_NE(result.err.find(bad.message), std::string::npos) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
    EXPECT_EQ(read_file(directory / "existing.png"), "previous output");
    EXPECT_EQ(read_file(input), bad.bytes);
    std::filesystem::remove(input);
    auto left = directory.entries();
    EXPECT_EQ(left, std::vector<std::string>{"existing.png"});
  }
}

TEST_F(CommandLine, UnreadablePathsFail) {
  for (const std::string& input : {path("missing.hdr"), directory.path().string()}) {
    auto result = run_wardtone({input, "-o", path("out.png")});
    EXPECT_EQ(result.exit_code, 1);
    EXPECT_EQ(result.err.rfind("wardtone: error: " + input + ": ", 0), 0u) << result.err;
  }
  EXPECT_TRUE(directory.entries().empty());
}

TEST_F(CommandLine, WarningsNameTheFile) {
  // Ten thousand dim pixels and one sun: the mean is the sun's.
  std::string bytes = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100 +X 100\n";
  for (int i = 0; i < 10000; ++i) bytes += i == 4321 ? pixel(128, 128, 128, 160) : pixel(128, 128, 128, 129);
  std::string input = write_picture("sun.hdr", bytes);
  auto result = run_wardtone({input, "-o", path("sun.png")});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err.rfind("wardtone: warning: " + input + ": ", 0), 0u) << result.err;
  EXPECT_NE(result.err.find("--adapt logmean"), std::string::npos);
}

TEST_F(CommandLine, TheShippedSampleSpansItsDocumentedRange) {
  auto result = run_wardtone({std::string(WARDTONE_SOURCE_DIR) + "/sample/daylit_room.hdr", "-o", path("room.png"),
                              "--report", "-"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto report = nlohmann::json::parse(result.out);
  EXPECT_EQ(report["width"], 384);
  EXPECT_EQ(report["height"], 256);
  EXPECT_NEAR(report["lum_min"].get<double>(), 0.1, 0.01);
  EXPECT_NEAR(report["lum_max"].get<double>(), 1e5, 1e3);
  EXPECT_GT(report["Lwa"].get<double>(), 100.0);
  EXPECT_LT(report["Lwa"].get<double>(), 2000.0);
}

}  // namespace
}  // namespace wardtone
