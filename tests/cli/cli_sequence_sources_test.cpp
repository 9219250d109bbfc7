// SPDX-License-Identifier: MIT
// Where a sequence takes its time and its gaze from: OpenEXR's
// framesPerSecond when --fps is not given, and a gaze track
// (--fixation-file) that moves each frame's adaptation to where the viewer
// looks, checked against single runs with --fixation.
#include <OpenEXR/ImfStandardAttributes.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "support/command.hpp"
#include "support/png_decode.hpp"
#include "support/exr_fixture.hpp"

namespace wardtone {
namespace {

using testing::read_file;
using testing::run_wardtone;
using testing::TemporaryDirectory;
using testing::write_file;

// Frame 0 at 5000 cd/m², the rest at 5, with framesPerSecond 25.
void write_exr_step(const TemporaryDirectory& directory) {
  for (int k = 0; k < 4; ++k) {
    testing::ExrPart part;
    const float luminance = k == 0 ? 5000.0f : 5.0f;
    part.value = [luminance](int, int, std::size_t, int) { return luminance; };
    part.edit_header = [](Imf::Header& header) {
      Imf::addWhiteLuminance(header, 1.0f);
      Imf::addFramesPerSecond(header, Imf::Rational(25, 1));
    };
    const auto bytes = testing::exr_file({part});
    write_file(directory / fmt::format("f_{:04d}.exr", k), std::string(bytes.begin(), bytes.end()));
  }
}

double frame_lwa(const nlohmann::json& reports, std::size_t k) { return reports.at(k).at("Lwa").get<double>(); }

TEST(CliSequenceSources, TheFramesOwnRateIsTheDefault) {
  TemporaryDirectory in, out;
  write_exr_step(in);
  const std::string pattern = (in / "f_%04d.exr").string();
  const auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> arguments{"--sequence", pattern, "-o", (out / "f_%04d.png").string(), "--temporal",
                                       "rate", "--report", (out / "frames.json").string()};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    const auto result = run_wardtone(arguments);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return nlohmann::json::parse(read_file(out / "frames.json"));
  };
  // Down one stop a second (the rate model's default): 1/25 stop a frame at
  // the file's 25 frames a second, 1/10 with --fps 10.
  const auto own = run({});
  const double outside = frame_lwa(own, 0);
  EXPECT_NEAR(outside, 5000.0, 1e-9);
  EXPECT_NEAR(frame_lwa(own, 1), outside * std::exp2(-1.0 / 25.0), 1e-9 * outside);
  EXPECT_NEAR(frame_lwa(own, 3), outside * std::exp2(-3.0 / 25.0), 1e-9 * outside);
  const auto given = run({"--fps", "10"});
  EXPECT_NEAR(frame_lwa(given, 1), outside * std::exp2(-0.1), 1e-9 * outside);

  // `wardtone info` shows it.
  const auto info = run_wardtone({"info", "--json", (in / "f_0000.exr").string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out).at("frames_per_second").get<double>(), 25.0);
  const auto lines = run_wardtone({"info", (in / "f_0000.exr").string()});
  EXPECT_NE(lines.out.find("frames a second: 25\n"), std::string::npos) << lines.out;

  // The split carries the rate in each frame's statistics to the plan.
  auto stats = run_wardtone({"stats", (in / "f_0000.exr").string(), (in / "f_0001.exr").string(), "-o",
                             (out / "stats.jsonl").string()});
  ASSERT_EQ(stats.exit_code, 0) << stats.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(out / "stats.jsonl").substr(0, read_file(out / "stats.jsonl").find('\n')))
                .at("fps")
                .get<double>(),
            25.0);
  auto plan = run_wardtone({"plan", (out / "stats.jsonl").string(), "-o", (out / "plan.json").string(), "--temporal",
                            "rate"});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const auto planned = nlohmann::json::parse(read_file(out / "plan.json"));
  EXPECT_EQ(planned.at("fps").get<double>(), 25.0);
  EXPECT_NEAR(planned.at("frames").at(1).at("cones").at("adaptation").get<double>(), frame_lwa(own, 1),
              1e-9 * outside);
}

// 64×48: the left half about 5750 cd/m², the right about 5.6.
std::string two_halves() {
  std::string bytes = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 48 +X 64\n";
  const std::string bright{'\x80', '\x80', '\x80', '\x86'}, dim{'\x80', '\x80', '\x80', '\x7c'};
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) bytes += x < 32 ? bright : dim;
  return bytes;
}

double single_run_lwa(const std::string& picture, const std::string& fixation, const TemporaryDirectory& out) {
  const auto result = run_wardtone({picture, "-o", (out / "single.png").string(), "--fixation", fixation,
                                    "--report", "-"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return nlohmann::json::parse(result.out).at("Lwa").get<double>();
}

TEST(CliSequenceSources, EachFrameAdaptsWhereTheGazeTrackLooks) {
  TemporaryDirectory in, out;
  for (int k = 0; k < 3; ++k) write_file(in / fmt::format("g_{}.hdr", k), two_halves());
  write_file(in / "gaze.txt", "# frame x y\n0 8 24\n2 56 24\n");
  const auto result = run_wardtone({"--sequence", (in / "g_%d.hdr").string(), "-o", (out / "g_%d.png").string(),
                                    "--temporal", "none", "--fixation-file", (in / "gaze.txt").string(), "--report",
                                    (out / "frames.json").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto reports = nlohmann::json::parse(read_file(out / "frames.json"));
  const std::string picture = (in / "g_0.hdr").string();
  const double left = single_run_lwa(picture, "8,24", out);
  const double right = single_run_lwa(picture, "56,24", out);
  EXPECT_GT(left, 100.0 * right);
  EXPECT_DOUBLE_EQ(frame_lwa(reports, 0), left);
  EXPECT_DOUBLE_EQ(frame_lwa(reports, 1), left);  // no line: the gaze holds
  EXPECT_DOUBLE_EQ(frame_lwa(reports, 2), right);
  EXPECT_EQ(test::picture_difference(test::decode_png(out / "g_2.png"), test::decode_png(out / "single.png")), "");
}

TEST(CliSequenceSources, GazeTrackMistakes) {
  TemporaryDirectory in, out;
  write_file(in / "g_0.hdr", two_halves());
  write_file(in / "gaze.txt", "0 8\n");
  const std::vector<std::string> base{"--sequence", (in / "g_%d.hdr").string(), "-o", (out / "g_%d.png").string()};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> arguments = base;
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return run_wardtone(arguments);
  };
  auto broken = with({"--fixation-file", (in / "gaze.txt").string()});
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_EQ(broken.err, fmt::format("wardtone: error: {}: line 1: not three fields (expected FRAME X Y, X and Y in "
                                    "pixels)\n",
                                    (in / "gaze.txt").string()));
  auto both = with({"--fixation-file", (in / "gaze.txt").string(), "--fixation", "1,1"});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("--fixation and --fixation-file"), std::string::npos);
  auto missing = with({"--fixation-file", (in / "none.txt").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.txt: cannot open for reading"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out / "g_0.png"));
}

}  // namespace
}  // namespace wardtone
